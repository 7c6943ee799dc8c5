// SPDX-License-Identifier: MIT
// A block sliding down an incline in dynamic mode, printed beside the analytic answer
// d(t) = g (sin a - cos a tan phi) t^2 / 2 (zero while tan phi >= tan a: the block holds).
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dda/dda.h"
#include "dda/verification_scenes.h"

namespace po = boost::program_options;

namespace {
void require_in(const char* name, double v, double lo, double hi, const char* unit) {
  if (!(v >= lo && v <= hi)) {
    std::ostringstream m;
    m << "--" << name << " = " << v << " " << unit << " is outside [" << lo << ", " << hi << "] " << unit;
    throw dda::InputError(m.str());
  }
}
}  // namespace

int main(int argc, char** argv) {
  double slope = 30.0, friction = 20.0, duration = 1.0, time_step = 1e-3;
  po::options_description opt(
      "incline_slide: a 0.5 m block sliding down a fixed plank in dynamic mode, against the analytic slide\n"
      "  incline_slide [--slope DEG] [--friction DEG] [--duration S] [--time-step S]");
  opt.add_options()("help,h", "show this help")
      ("slope", po::value(&slope)->default_value(slope), "the plank's inclination a (deg, 0 to 80)")
      ("friction", po::value(&friction)->default_value(friction), "the contact's friction angle phi (deg, 0 to 80)")
      ("duration", po::value(&duration)->default_value(duration), "simulated time (s, above 0, at most 10)")
      ("time-step", po::value(&time_step)->default_value(time_step), "time step dt (s, 1e-5 to 0.1)");
  po::positional_options_description positional;  // the older form: incline_slide SLOPE FRICTION DURATION
  positional.add("slope", 1).add("friction", 1).add("duration", 1);
  try {
    po::variables_map vm;
    po::store(po::command_line_parser(argc, argv).options(opt).positional(positional).run(), vm);
    if (vm.count("help")) {
      std::cout << opt << "\n";
      return 0;
    }
    po::notify(vm);
    require_in("slope", slope, 0, 80, "deg");
    require_in("friction", friction, 0, 80, "deg");
    require_in("duration", duration, 1e-12, 10, "s");
    require_in("time-step", time_step, 1e-5, 0.1, "s");

    dda::Scene scene = dda::scenes::incline(slope, friction, dda::AnalysisMode::Dynamic);
    scene.settings.time_step = scene.settings.max_time_step = time_step;
    dda::World world(scene);
    const double a = dda::deg_to_rad(slope);
    const double acc = std::max(0.0, 9.81 * (std::sin(a) - std::cos(a) * std::tan(dda::deg_to_rad(friction))));
    std::printf("# block on a %.1f deg incline, friction %.1f deg, dynamic mode, dt %g s\n", slope, friction, time_step);
    std::printf("%8s %14s %14s %12s\n", "t (s)", "DDA d (m)", "analytic (m)", "rel. error");
    double next_print = std::min(0.1, duration);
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
  } catch (const po::error& e) {
    std::fprintf(stderr, "incline_slide: %s (see --help)\n", e.what());
    return 2;
  } catch (const dda::InputError& e) {
    std::fprintf(stderr, "incline_slide: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "incline_slide: %s\n", e.what());
    return 1;
  }
  return 0;
}
