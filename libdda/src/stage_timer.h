// SPDX-License-Identifier: MIT
// The stage timer of the step pipeline: each stage's wall time goes to its own StageTimes field.
#pragma once
#include <chrono>
#include <utility>

namespace dda {

using StageClock = std::chrono::steady_clock;

/// Seconds since t0.
inline double seconds_since(StageClock::time_point t0) {
  return std::chrono::duration<double>(StageClock::now() - t0).count();
}

/// Runs stage() and adds its wall time (s) to seconds; returns what stage() returns.
template <class Stage>
decltype(auto) timed(double& seconds, Stage&& stage) {
  struct AddOnExit {
    double& seconds;
    StageClock::time_point t0 = StageClock::now();
    ~AddOnExit() { seconds += seconds_since(t0); }
  } add{seconds};
  return std::forward<Stage>(stage)();
}

}  // namespace dda
