// A block sliding down a 30 deg incline (friction 20 deg) in dynamic mode, printed beside the
// analytic answer d(t) = g (sin a - cos a tan phi) t^2 / 2.
//   incline_slide [slope_deg=30] [friction_deg=20] [duration_s=1]
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "dda/dda.h"
#include "dda/verification_scenes.h"

int main(int argc, char** argv) {
  const double slope = argc > 1 ? std::atof(argv[1]) : 30.0;
  const double friction = argc > 2 ? std::atof(argv[2]) : 20.0;
  const double duration = argc > 3 ? std::atof(argv[3]) : 1.0;
  try {
    dda::World world(dda::scenes::incline(slope, friction, dda::AnalysisMode::Dynamic));
    const double a = dda::deg_to_rad(slope);
    const double acc = std::max(0.0, 9.81 * (std::sin(a) - std::cos(a) * std::tan(dda::deg_to_rad(friction))));
    std::printf("# block on a %.1f deg incline, friction %.1f deg, dynamic mode\n", slope, friction);
    std::printf("%8s %14s %14s %12s\n", "t (s)", "DDA d (m)", "analytic (m)", "rel. error");
    double next_print = 0.1;
    while (world.time() < duration - 1e-12) {
      world.step();
      if (world.time() >= next_print - 1e-9) {
        const double t = world.time();
        const double d = dda::scenes::incline_displacement(world, slope);
        const double exact = 0.5 * acc * t * t;
        std::printf("%8.3f %14.8f %14.8f %12.2e\n", t, d, exact, exact > 0 ? (d - exact) / exact : d);
        next_print += 0.1;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "incline_slide: %s\n", e.what());
    return 1;
  }
  return 0;
}
