// SPDX-License-Identifier: MIT
// Which layout of the paper's 11-gons does isotropic consolidation bring to its most compact
// state? Builds each candidate (centre spacing, row pitch, orientation pattern, row lengths) in
// the paper's 0.100 x 0.193 m box, consolidates it to 200 kPa with the default BiaxialConfig
// otherwise, and prints one row of packing figures (packing_state.h) per candidate.
//
// Most compact: every lattice bond closed (the grain pairs that were neighbours in the layout
// hold a sliding or locked contact), then the highest mean coordination of the interior grains,
// then the lowest box porosity. Candidates whose grains overlap, or whose box exceeds the
// paper's, are listed with the reason and not run.
//
// Then the robustness of the winner, of the lowest box porosity and of the paper's layout: the same consolidation from
// grains moved by a seeded uniform displacement of up to --jitter m in x and y.
//   layout_study [--jitter 1e-7] [--seeds 4] [--quick]
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "dda/biaxial.h"
#include "dda/errors.h"
#include "dda/packing_state.h"
#include "dda/specimen.h"

using namespace dda;
namespace po = boost::program_options;

namespace {
// The paper's box, 0.100 x 0.193 m: its 50 grains at spacing d fill 0.100 x 0.1932 m (the text
// rounds the height), so a candidate fits when its box is within the default specimen's.
const Specimen& paper_box() {
  static const Specimen s = paper_specimen();
  return s;
}
constexpr double kBoxSlack = 1e-12;  // (m) round-off of the boxes' sums

struct Candidate {
  std::string name;  // how the spacing was chosen
  SpecimenLayout layout;
};

struct Outcome {
  Candidate c;
  std::string refused;  // why it was not run ("" when it was)
  int steps = 0;
  double seconds = 0;
  PackingState p;
};

std::string rows_label(const SpecimenLayout& l) {
  return std::to_string(l.long_row) + "/" + std::to_string(l.odd_row > 0 ? l.odd_row : l.long_row - 1) +
         (l.row_shift > 0 ? "s" : "");  // s: odd rows off the hollows' middle
}
std::string orientation_label(const SpecimenLayout& l) {
  char b[64];
  std::snprintf(b, sizeof b, "%s@%.2f%s", to_string(l.orientation), l.first_vertex_deg,
                l.orientation_jitter_deg > 0 ? "+rnd" : "");
  return b;
}

// check_box: refuse a box larger than the paper's (off for perturbed copies of a chosen layout).
Outcome run(const Candidate& c, bool check_box = true) {
  Outcome o;
  o.c = c;
  std::optional<Specimen> sp;
  try {
    sp = paper_specimen(c.layout);
  } catch (const InputError& e) {
    o.refused = e.what();
    return o;
  }
  // A perturbed layout's box is 2 position_jitter larger (SpecimenLayout): that is allowed.
  const double slack = kBoxSlack + 2 * c.layout.position_jitter;
  if (check_box && (sp->width > paper_box().width + slack || sp->height > paper_box().height + slack)) {
    char b[160];
    std::snprintf(b, sizeof b, "box %.5f x %.5f m exceeds the paper's %.5f x %.5f m", sp->width, sp->height,
                  paper_box().width, paper_box().height);
    o.refused = b;
    return o;
  }
  BiaxialConfig cfg;
  cfg.layout = c.layout;
  try {
    BiaxialTest t(cfg);
    const auto t0 = std::chrono::steady_clock::now();
    o.steps = t.consolidate();
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    o.p = packing_state(t);
  } catch (const std::exception& e) {
    o.refused = std::string("consolidation failed: ") + e.what();
  }
  return o;
}

void header() {
  std::printf("%-3s %-16s %8s %8s %-24s %4s %3s %5s %5s %4s %4s %4s %5s %5s %7s %6s %6s %6s %8s %8s %6s\n", "#", "spacing from",
              "s/d", "p/d", "orientation", "rows", "N", "steps", "cont", "open", "slid", "lock", "gg_op", "gp_op", "bonds",
              "gap_um", "Z_all", "Z_int", "n_box", "n_latt", "t(s)");
}
void row(int k, const Outcome& o) {
  const SpecimenLayout& l = o.c.layout;
  const double d = l.diameter, s = l.spacing > 0 ? l.spacing : d;
  const double p = l.row_pitch > 0 ? l.row_pitch : s * std::sqrt(3.0) / 2;
  std::printf("%-3d %-16s %8.5f %8.5f %-24s %4s ", k, o.c.name.c_str(), s / d, p / d, orientation_label(l).c_str(),
              rows_label(l).c_str());
  if (!o.refused.empty()) {
    std::printf("refused: %s\n", o.refused.c_str());
    return;
  }
  const PackingState& q = o.p;
  char bonds[16];
  std::snprintf(bonds, sizeof bonds, "%d/%d", q.lattice_bonds_closed, q.lattice_bonds);
  std::printf("%3d %5d %5d %4d %4d %4d %5d %5d %7s %6.1f %6.3f %6.3f %8.4f %8.4f %6.2f\n", q.grains, o.steps, q.contacts,
              q.open, q.sliding, q.locked, q.gg_open, q.gp_open, bonds, q.open_bond_gap_max * 1e6, q.coordination_all,
              q.coordination_interior, q.box_porosity, q.lattice_porosity, o.seconds);
}

// The ranking of the file comment: all lattice bonds closed, then Z_interior, then box porosity.
bool more_compact(const Outcome& a, const Outcome& b) {
  const bool ca = a.p.lattice_bonds_closed == a.p.lattice_bonds, cb = b.p.lattice_bonds_closed == b.p.lattice_bonds;
  if (ca != cb) return ca;
  if (std::abs(a.p.coordination_interior - b.p.coordination_interior) > 1e-9)
    return a.p.coordination_interior > b.p.coordination_interior;
  return a.p.box_porosity < b.p.box_porosity;
}

std::vector<Candidate> candidates(bool quick) {
  std::vector<Candidate> out;
  const double d = 0.02;
  struct Pattern {
    OrientationPattern o;
    double first_vertex_deg, jitter_deg;
  };
  // The paper's vertex up; turned by pi/22 (8.18 deg), which puts a vertex against an edge
  // along the rows; the faced pair of row turns; a seeded random turn of up to 2 deg.
  const double half_step = 180.0 / 22;
  std::vector<Pattern> patterns = {{OrientationPattern::Uniform, 90, 0},
                                   {OrientationPattern::AlternateRows, 90, 0},
                                   {OrientationPattern::Uniform, 90 + half_step, 0},
                                   {OrientationPattern::AlternateRows, 90 + half_step, 0},
                                   {OrientationPattern::Faced, 90, 0},
                                   {OrientationPattern::Uniform, 90, 2}};
  if (quick) patterns.resize(2);
  const std::vector<double> grid = quick ? std::vector<double>{1.0, 0.99}
                                         : std::vector<double>{1.0, 0.99, 0.98, 0.9797, 0.97, 0.96};
  for (const Pattern& pt : patterns)
    for (int odd : {0, 5}) {
      if (odd == 5 && quick) continue;
      SpecimenLayout base;
      base.closed_lattice = false;  // each candidate's spacing and pitch as given (0: d and s sin 60)
      base.orientation = pt.o;
      base.first_vertex_deg = pt.first_vertex_deg;
      base.orientation_jitter_deg = pt.jitter_deg;
      base.odd_row = odd;
      auto add = [&](const std::string& name, double spacing, double pitch) {
        SpecimenLayout l = base;
        l.spacing = spacing == d ? 0 : spacing;
        l.row_pitch = pitch;
        out.push_back({name, l});
      };
      if (odd == 5) {  // 5/5 rows: only the tightest regular lattice, to show whether it fits the box
        add("uniform touch", lattice_touching(base).uniform_spacing, 0);
        continue;
      }
      for (double f : grid) {
        char b[16];
        std::snprintf(b, sizeof b, "grid %.4f", f);
        add(b, f * d, 0);
      }
      if (pt.jitter_deg > 0) continue;  // touching distances are for the unperturbed pattern
      const LatticeTouching t = lattice_touching(base);
      add("uniform touch", t.uniform_spacing, 0);           // 60 deg lattice, its tightest bond closed
      SpecimenLayout at_row = base;
      at_row.spacing = t.row_spacing;
      add("row+pitch touch", t.row_spacing, lattice_touching(at_row).pitch);  // every bond closed
      add("d, pitch touch", d, t.pitch);                     // the paper's spacing, rows lowered onto each other
      const LatticeTouching r = lattice_touching(at_row);
      if (std::abs(r.best_shift - t.row_spacing / 2) > 1e-9 * d) {  // uneven hollows: shifted rows close both bonds
        add("row+shift+pitch", t.row_spacing, r.shifted_pitch);
        out.back().layout.row_shift = r.best_shift;
      }
    }
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  double jitter = 1e-7;
  int seeds = 4;
  bool quick = false;
  po::options_description opt("layout_study: consolidated packing of candidate layouts of the paper's specimen");
  opt.add_options()("help,h", "this help")("jitter", po::value(&jitter)->default_value(jitter),
                                           "robustness: largest displacement of a grain's centre in x and y (m, 0 to 1e-3)")(
      "seeds", po::value(&seeds)->default_value(seeds), "robustness: perturbed copies per layout (0 to 1000)")(
      "quick", po::bool_switch(&quick), "two patterns and two spacings only (a smoke run)");
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, opt), vm);
    po::notify(vm);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "layout_study: %s\n", e.what());
    return 2;
  }
  if (vm.count("help")) {
    std::cout << opt << "\n";
    return 0;
  }
  if (!(jitter >= 0 && jitter <= 1e-3) || seeds < 0 || seeds > 1000) {
    std::fprintf(stderr, "layout_study: --jitter must be in [0, 1e-3] m (a twentieth of the grain) and --seeds in [0, 1000]\n");
    return 2;
  }
  std::printf("# d = 20 mm regular 11-gons in the paper's %.5f x %.5f m box, consolidated to 200 kPa (default BiaxialConfig)\n",
              paper_box().width, paper_box().height);
  std::printf("# s: spacing along a row, p: row pitch; cont/open/slid/lock: contact records (grain-grain and grain-plate);\n"
              "# gg_op / gp_op: open grain-grain / grain-plate records; bonds: lattice neighbour pairs closed / all;\n"
              "# gap_um: the widest open lattice bond's smallest contact gap (micrometres; inf: no record in reach);\n"
              "# Z_all / Z_int: mean closed neighbour grains over all / interior grains (touching no plate);\n"
              "# n_box: porosity between the plates; n_latt: 1 - polygon area / (s p)\n");
  header();
  std::vector<Outcome> all;
  for (const Candidate& c : candidates(quick)) {
    all.push_back(run(c));
    row(static_cast<int>(all.size()) - 1, all.back());
    std::fflush(stdout);
  }
  int best = -1;
  for (int k = 0; k < static_cast<int>(all.size()); ++k)
    if (all[k].refused.empty() && (best < 0 || more_compact(all[k], all[best]))) best = k;
  if (best < 0) {
    std::printf("# no candidate consolidated\n");
    return 1;
  }
  std::printf("\n# most compact (all lattice bonds closed, then highest Z_int, then lowest n_box): #%d\n", best);
  header();
  row(best, all[best]);
  int densest = best;  // the lowest box porosity, whatever its bonds: the other reading of "compact"
  for (int k = 0; k < static_cast<int>(all.size()); ++k)
    if (all[k].refused.empty() && all[k].p.box_porosity < all[densest].p.box_porosity) densest = k;
  std::printf("# lowest box porosity: #%d\n", densest);
  row(densest, all[densest]);

  // Robustness: the grains of the winner and of the paper's layout moved by up to `jitter`. A
  // touching layout is first opened by scaling its spacing, pitch and shift by 1 + 4 jitter / d,
  // which opens every bond (at least 0.8 d long) by more than the 2 sqrt(2) jitter by which two
  // moved grains can approach; that opened layout unperturbed is the reference row.
  std::printf("\n# robustness: grain centres moved by a seeded uniform displacement in [-%.1e, %.1e] m in x and y\n", jitter,
              jitter);
  header();
  std::vector<Candidate> refs = {all[best].c};
  if (densest != best) refs.push_back(all[densest].c);
  SpecimenLayout circles;
  circles.closed_lattice = false;
  refs.push_back({"circles", circles});
  refs.push_back({"default", resolved_layout(SpecimenLayout{})});
  for (const Candidate& ref : refs) {
    Candidate base = ref;
    SpecimenLayout& l = base.layout;
    if (jitter > 0 && (l.spacing > 0 || l.row_pitch > 0 || l.row_shift > 0)) {
      const double f = 1 + 4 * jitter / l.diameter;
      l.spacing = (l.spacing > 0 ? l.spacing : l.diameter) * f;
      l.row_pitch *= f;
      l.row_shift *= f;
      char b[32];
      std::snprintf(b, sizeof b, "opened x%.7f", f);
      base.name = b;
    }
    int k = 0;
    row(k++, run(base, false));
    for (int seed = 1; seed <= seeds; ++seed) {
      Candidate c = base;
      c.layout.position_jitter = jitter;
      c.layout.seed = static_cast<std::uint64_t>(seed);
      c.name = "seed " + std::to_string(seed);
      row(k++, run(c, false));
      std::fflush(stdout);
    }
  }
  return 0;
}
