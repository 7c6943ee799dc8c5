// SPDX-License-Identifier: MIT
// The body shared by the protocol fuzz target (protocol_fuzz.cpp) and its regression replay
// (tests/cpp/reader_fuzz_regressions_test.cpp): any text must be read as a protocol or be
// refused with an InputError. Anything else (a crash, a sanitizer report) is a bug.
#pragma once
#include <string>

#include "dda/biaxial.h"
#include "dda/errors.h"

inline void fuzz_protocol_input(const std::string& text) {
  try {
    (void)dda::parse_protocol(text);
  } catch (const dda::InputError&) {
  }
}
