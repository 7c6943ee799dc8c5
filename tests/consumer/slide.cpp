// SPDX-License-Identifier: MIT
// A block sliding down a 30 deg incline with friction 20 deg, from the installed headers: its
// slide after 1 s against g (sin a - cos a tan phi) t^2 / 2. Exit 0 when within 1e-4.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "dda/dda.h"
#include "dda/verification_scenes.h"

int main() {
  const double slope = 30, friction = 20, g = 9.81;
  dda::World world(dda::scenes::incline(slope, friction, dda::AnalysisMode::Dynamic, g));
  while (world.time() < 1 - 1e-12) world.step();
  const double a = slope * std::numbers::pi / 180, phi = friction * std::numbers::pi / 180;
  const double t = world.time(), exact = 0.5 * g * (std::sin(a) - std::cos(a) * std::tan(phi)) * t * t;
  const double slid = dda::scenes::incline_displacement(world, slope);
  std::printf("consumer: slid %.6f m in %.3f s, analytic %.6f m (%+.2e)\n", slid, t, exact, slid / exact - 1);
  return std::abs(slid / exact - 1) < 1e-4 ? 0 : 1;
}
