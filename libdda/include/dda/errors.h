// SPDX-License-Identifier: MIT
/// @file
/// Error types. Bad input is refused at the boundary with an InputError that names the
/// culprit (block, vertex, parameter); numerical failure during a run is a SolverError
/// that carries the step and the offending block or contact.
#pragma once
#include <stdexcept>
#include <string>

namespace dda {

/// Bad input: a scene, setting or argument that does not make sense.
/// Derives from std::invalid_argument so that bindings map it to ValueError.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Numerical failure in a step: singular system, non-finite values, an open-close loop
/// that does not settle after every allowed time-step cut, penetration past the bound.
class SolverError : public std::runtime_error {
 public:
  SolverError(const std::string& what, long step, int block = -1, int contact = -1)
      : std::runtime_error(what), step_(step), block_(block), contact_(contact) {}
  long step() const { return step_; }       // step index where it happened
  int block() const { return block_; }      // offending block, -1 if none
  int contact() const { return contact_; }  // offending contact slot, -1 if none
 private:
  long step_;
  int block_;
  int contact_;
};

}  // namespace dda
