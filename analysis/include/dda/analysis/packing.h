// SPDX-License-Identifier: MIT
// Contact network and packing: branch vectors, their orientation histogram, the fabric
// tensor, coordination numbers (with and without rattlers) and the packing angle with a
// per-particle triangular / square classification.
//
// Angles are radians (SI) in and out, named *_rad; orientations of undirected centre lines lie in
// [0, pi), measured counter-clockwise from the +x axis (horizontal); the loading axis of
// the biaxial test is y (vertical).
//
// What "packing angle" means here, and how it maps to the paper
// -------------------------------------------------------------
// For each particle the branch vectors to its touching neighbours are sorted by
// direction (in [0, 2 pi)) and the *gaps* g_k between consecutive directions (the last
// one wrapping round, so sum_k g_k = 2 pi) are measured. These gaps are independent of
// how the lattice is oriented:
//   - triangular (hexagonal) packing: 6 neighbours, every gap 60 deg;
//   - square packing: 4 neighbours, every gap 90 deg.
// The paper (sections 4.2, 4.4; Figure 6) says "the angle of the centre lines is 60 deg"
// (triangular, after consolidation) and "45 deg" (square, residual). These are two
// different measures that coincide with the gaps only for the triangular case:
//   - triangular with horizontal rows: centre lines at 0, 60, 120 deg to the horizontal;
//     adjacent lines 60 deg apart (gap 60); the inclined lines make alpha = 30 deg with the
//     vertical loading axis;
//   - square at 45 deg to the loading axis (the diamond of Figure 6(c)): centre lines at
//     45 and 135 deg to the horizontal, i.e. alpha = 45 deg to the loading axis; adjacent
//     lines are 90 deg apart (gap 90).
// So "60 deg triangular" = gap 60 = inclination of the centre lines to the horizontal,
// and "45 deg square" = alpha = half the 90 deg gap = inclination to the loading axis. The
// force balance (force_balance.h) uses alpha, the angle between the centre line 1-3 and
// the loading axis; for a particle whose two upper neighbours are symmetric about the
// axis, alpha = (gap that contains the +y direction) / 2, reported per particle as
// `axis_half_angle_rad` (30 deg triangular, 45 deg square-diamond).
#pragma once

#include <cstddef>
#include <numbers>
#include <span>
#include <vector>

#include "dda/analysis/snapshot.h"

namespace dda::analysis {

// One touching pair of particles (all its closed contacts merged; an edge-to-edge contact
// of two polygons is two vertex-edge contacts but one branch vector).
struct BranchVector {
  int a = 0, b = 0;        // particle indices, a < b
  double x = 0, y = 0;     // centroid(b) - centroid(a) (m)
  double length = 0;       // |(x, y)| (m)
  double orientation_rad = 0;  // direction of the centre line in [0, pi) (rad) from +x
  double normal_force = 0; // sum of the pair's closed-contact normal forces (N per unit thickness)
  int contacts = 0;        // number of closed contacts merged
};

// Branch vectors of all particle pairs with at least one closed contact (is_closed:
// state != 0 and normal_force > 0), sorted by (a, b). Wall contacts are ignored.
// Validates the snapshot (std::invalid_argument).
std::vector<BranchVector> branch_vectors(const Snapshot& snapshot);

// Histogram of centre-line orientations over [0, pi) with `bins` equal bins (gsl_histogram).
struct OrientationHistogram {
  std::vector<double> edges_rad;  // bins+1 bin edges (rad), edges_rad[0] = 0, edges_rad[bins] = pi
  std::vector<double> counts;     // bins weights (count, or summed normal force)
  double total = 0;               // sum of counts
};
// weight_by_force = false counts pairs; true sums normal_force per bin.
// Throws std::invalid_argument if bins < 1.
OrientationHistogram orientation_histogram(std::span<const BranchVector> branches, int bins,
                                           bool weight_by_force = false);

// Fabric tensor F = (1/Nc) sum_c n_c (x) n_c over the Nc branch vectors, n_c the unit
// centre-line direction; trace F = 1. Its eigenvalues F1 >= F2 and the anisotropy
//   a = 2 (F1 - F2) / (F1 + F2) = 2 (F1 - F2)
// (Rothenburg & Bathurst: the orientation density E(theta) = (1/pi)(1 + a cos 2(theta - theta_a))
// gives exactly this F). a = 0 isotropic (triangular or square lattice with all contacts),
// a = 2 all contacts parallel. With no branch vector every field is 0 and count = 0.
struct FabricTensor {
  double xx = 0, xy = 0, yy = 0;
  double major = 0, minor = 0;    // eigenvalues F1 >= F2
  double major_direction_rad = 0; // direction of the F1 eigenvector in [0, pi) (rad)
  double anisotropy = 0;          // a = 2 (F1 - F2) / (F1 + F2)
  std::size_t count = 0;          // Nc
};
FabricTensor fabric_tensor(std::span<const BranchVector> branches);

struct CoordinationOptions {
  // A particle with fewer than this many distinct touching partners is a rattler.
  // Removal is iterative: removing a rattler lowers its neighbours' counts.
  int min_contacts = 2;
  // Count a (particle, wall) touching pair as a partner when testing for rattlers (a
  // grain pressed between a plate and one neighbour is load bearing).
  bool walls_count = true;
};

struct Coordination {
  std::vector<int> partners;      // #particles distinct closed partners (walls included if walls_count)
  std::vector<char> rattler;      // #particles 1 = removed as rattler
  std::size_t particle_pairs = 0; // Cpp: distinct closed particle-particle pairs
  std::size_t wall_pairs = 0;     // Cpw: distinct closed (particle, wall) pairs
  std::size_t rattlers = 0;
  double z = 0;                   // 2 Cpp / N (all particles)
  double z_with_walls = 0;        // (2 Cpp + Cpw) / N
  double z_no_rattlers = 0;       // 2 C'pp / N' over the N' non-rattlers and their C'pp pairs
  double z_no_rattlers_with_walls = 0;  // (2 C'pp + C'pw) / N'
};
// Coordination numbers from the closed contacts. Throws std::invalid_argument for an
// invalid snapshot or min_contacts < 0. With no particles (or all rattlers) the ratios are 0.
Coordination coordination(const Snapshot& snapshot, const CoordinationOptions& options = {});

enum class PackingClass { unclassified = 0, triangular = 1, square = 2, other = 3 };

struct PackingAngleOptions {
  // A gap g is "60" if |g - 60 deg| <= tolerance_rad and "90" if |g - 90 deg| <= tolerance_rad
  // (rad), default 7.5 deg = 0.1309 rad. Must lie in (0, 15 deg) = (0, 0.2618 rad) so that the
  // two classes cannot overlap.
  double tolerance_rad = 7.5 * std::numbers::pi / 180.0;
  // Particles with fewer branch directions are `unclassified` (rattlers, boundary grains).
  int min_contacts = 3;
  // Add the direction to a touching wall (-n of the wall contact) to a particle's
  // directions. Off by default: at a plate the wall direction leaves gaps that are
  // neither 60 nor 90 deg in an otherwise perfect lattice.
  bool include_walls = false;
};

// Per-particle packing angles. Classification of a particle with k >= min_contacts
// directions and gaps g_1..g_k, n60 = #gaps "60", n90 = #gaps "90":
//   triangular if n60 >= max(2, k - 1), square if n90 >= max(2, k - 1), else other.
// One gap may thus be open (a missing neighbour: 120 deg in a triangular lattice,
// 180 deg in a square one).
struct PackingAngles {
  std::vector<int> gap_begin{0};          // #particles+1 CSR offsets into gaps_rad
  std::vector<double> gaps_rad;           // gaps (rad) in direction order starting from the
                                          // smallest direction angle in [0, 2 pi)
  std::vector<double> directions_rad;     // the sorted directions (rad, [0, 2 pi)), same CSR layout
  std::vector<double> median_gap_rad;     // #particles median of the particle's gaps (rad); NaN if k < 2
  std::vector<double> axis_half_angle_rad;// #particles alpha = (gap containing +y) / 2 (rad); NaN if k < 2
  std::vector<PackingClass> classes;      // #particles
};
// Throws std::invalid_argument for an invalid snapshot or options out of range.
PackingAngles packing_angles(const Snapshot& snapshot, const PackingAngleOptions& options = {});

struct PackingSummary {
  std::size_t triangular = 0, square = 0, other = 0, unclassified = 0;
  // Shares among the classified particles (triangular + square + other); 0 if none.
  double fraction_triangular = 0, fraction_square = 0, fraction_other = 0;
  // Means over the classified particles (rad): of median_gap_rad (60 deg triangular, 90 deg
  // square) and of axis_half_angle_rad (30 deg triangular, 45 deg square-diamond). NaN if none.
  double mean_median_gap_rad = 0;
  double mean_axis_half_angle_rad = 0;
};
PackingSummary summarize(const PackingAngles& angles);

}  // namespace dda::analysis
