// SPDX-License-Identifier: MIT
// Per-step working data shared by the pipeline stages (one StepContext per step).
#pragma once
#include <algorithm>
#include <array>
#include <utility>
#include <vector>

#include "bounding_boxes.h"
#include "dda/world.h"

namespace dda {

// Linearised kinematics of one contact, frozen at the start of the step:
//   gap(D)   = gap0   + normal_a . D_a + normal_b . D_b     (m; < 0 penetration)
//   shear(D) = shear0 + tangent_a . D_a + tangent_b . D_b   (m; elastic shear of the spring)
// For vertex-edge contacts normal_a/b are Shi's e and g rows ([S88] Eqs. 4.36-4.46): the
// derivative of the signed triangle area (P1, P2, P3) divided by the edge length.
struct ContactKinematics {
  int a = 0, b = 0;
  Vec6 normal_a = Vec6::Zero(), normal_b = Vec6::Zero();
  Vec6 tangent_a = Vec6::Zero(), tangent_b = Vec6::Zero();
  double gap0 = 0;
  double shear0 = 0;
  double friction_tan = 0;  // tan(phi)
  double cohesion_force = 0, tensile_force = 0;  // c L_c, t L_c (N/m), bonded contacts only
  int pair_slot = -1;       // off-diagonal block slot in the global matrix (-1: pair not in it)
  // Trial values from the last solve of the open-close iteration.
  double gap = 0, shear = 0;
  double normal_force_prev = 0;  // pn * penetration of the previous iterate (friction lags one)
  double normal_force_used = 0;  // the normal_force_prev that the last solve's friction was made with
};

// One spring that a contact puts into K (assemble_contact.h says which, per state): the
// energy stiffness/2 m(D)^2 of the scalar measure m(D) = r0 + r_a . D_a + r_b . D_b (the gap, or
// the elastic shear), so K += stiffness r r^T and F -= stiffness r0 r with r = [r_a; r_b]. Its
// own copy of the measure's rows, so that a copy of it (a factor's record of its K) stands alone.
struct ContactSpring {
  int a = 0, b = 0;
  Vec6 ra = Vec6::Zero(), rb = Vec6::Zero();
  double r0 = 0;
  double stiffness = 0;  // N/m
  bool operator==(const ContactSpring& o) const {
    return a == o.a && b == o.b && ra == o.ra && rb == o.rb && r0 == o.r0 && stiffness == o.stiffness;
  }
};
// A contact's springs, in the order the assembly adds them (the normal spring first).
struct ContactSprings {
  std::array<ContactSpring, 2> spring;
  int count = 0;
  const ContactSpring* begin() const { return spring.data(); }
  const ContactSpring* end() const { return spring.data() + count; }
  bool operator==(const ContactSprings& o) const { return std::equal(begin(), end(), o.begin(), o.end()); }
  bool operator!=(const ContactSprings& o) const { return !(*this == o); }
};

// The change of K between two sets of one contact's springs, as springs: those of `now` not in
// `was` with their stiffness (+k, an update), then those of `was` not in `now` with -k (a
// downdate), each in its set's order; appended to `out`.
inline void append_spring_change(const ContactSprings& was, const ContactSprings& now, std::vector<ContactSpring>& out) {
  for (const ContactSpring& s : now)
    if (std::find(was.begin(), was.end(), s) == was.end()) out.push_back(s);
  for (const ContactSpring& s : was)
    if (std::find(now.begin(), now.end(), s) == now.end()) {
      out.push_back(s);
      out.back().stiffness = -s.stiffness;
    }
}

// A contact candidate found in the current geometry (before matching with memory).
struct DetectedContact {
  ContactKind kind;
  int a, va, b, vb;
  Vec2 point;   // on block a (the vertex) (m)
  Vec2 normal;  // unit, from b toward a
  double gap;   // signed normal gap (m)
  double edge_ratio = 0;  // vertex-edge: projection parameter w on edge vb of b
  double length = 0;      // L_c (m)
};

// Per block, what the detection of each of its pairs reads (contact_detect.h).
struct DetectionGeometry {
  std::vector<Aabb> reach_box;     // the block's box widened by the detection's reach (m)
  std::vector<double> edge_length; // per vertex k (flat as Blocks::xy): |V(k + 1) - V(k)| (m)
};

// Contact detection's lists (contact_detect.cpp), kept between steps like BroadPhaseScratch.
struct DetectionScratch {
  DetectionGeometry geometry;
  using KeyedContact = std::pair<std::array<int, 5>, int>;
  std::vector<DetectedContact> found, second;  // the pairs' contacts (second: the other thread's half)
  std::vector<KeyedContact> by_key, by_vertex;  // the last step's contacts by key
  std::vector<char> used;                       // per last step's contact
  std::vector<int> previous;                    // per found contact: the one it continues, or -1
  std::vector<Contact> next;                    // the new contacts, swapped with the world's
};

// The working data of one step. World keeps one across steps and begins each step with
// begin_step, which empties every list but keeps its memory: a warm step allocates nothing.
struct StepContext {
  double dt = 0;
  double penalty = 0;       // pn
  double shear_penalty = 0; // ks
  std::vector<std::pair<int, int>> pairs;  // broad-phase candidates, i < j, sorted
  std::vector<ContactKinematics> kin;      // parallel to World::contacts()
  // The springs of each contact that the last contact assembly put into K (parallel to kin).
  std::vector<ContactSprings> springs;
  std::vector<ContactState> start_state;   // contact states at the start of the step
  std::vector<int> start_slip;
  std::vector<int> flips;  // state changes of each contact in this attempt's open-close loop
  // Written by open_close: the largest |N - N_prev| of a contact that slid in the last solve and
  // still slides the same way, and the largest N of a closed contact (N/m).
  double sliding_normal_change = 0;
  double largest_normal_force = 0;
  // Contacts whose block pair the matrix pattern must hold (empty: every contact); see
  // build_system_pattern. Grows within a step when a contact outside the pattern closes.
  std::vector<char> in_pattern;
  // Block terms (assemble_block): K_ii and F_i over all six unknowns, and the prescribed
  // part of D (rate * dt on prescribed unknowns, 0 on unknowns outside the block model).
  std::vector<Mat6> block_k;
  std::vector<Vec6> block_f;
  std::vector<Vec6> prescribed_d;
  // Solution: D per block over all six unknowns (prescribed ones filled in).
  std::vector<Vec6> d;
  StepReport report;
  // Working memory of the stages, with no meaning between them.
  BroadPhaseScratch broad;
  DetectionScratch detection;
  std::vector<double> moves;                     // largest vertex move per block (m)
  std::vector<Aabb> moved_boxes;                 // pair_reached_unseen: boxes of the moved blocks
  std::vector<std::pair<int, int>> moved_pairs;  // and their candidate pairs
};

// `ctx` as a new StepContext would be, its lists' memory kept.
void begin_step(StepContext& ctx);

}  // namespace dda
