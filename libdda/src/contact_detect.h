// SPDX-License-Identifier: MIT
// Stage 2: vertex-edge and vertex-vertex contacts of the candidate pairs, matched against the
// previous step's contacts so that state and shear memory carry over, and their linearised
// kinematics (gap and shear as linear functions of D) for this step.
//
// Rules (all distances in m; d0 = search distance, d9 = accepted penetration):
//  - Vertex-edge: vertex p of block a whose projection falls inside edge E of block b, not a
//    vertex-vertex pair with either end of E, with signed gap in [-d9, d0], and whose wedge (its two
//    incident edges) lies on the outer side of E within the angle tolerance h1 (p is the point
//    of a that meets E first). Reflex vertices never pass.
//  - Vertex-vertex: vertices p of a and q of b closer than r = min(d0, a tenth of the shortest
//    edge at p or q). The contact normal is the middle
//    of the common normal cone: the outward normals of b at q that are also inward normals of
//    a at p, each cone widened by h1/2 on each side. A symmetric corner-on-corner contact thus
//    gets the symmetric normal and never picks one side. When the cones do not meet (interlocked
//    corners), Shi's rule applies: of p against q's edges and q against p's edges, those whose
//    wedge test passes, the one with the largest signed distance (the shortest exit).
//  The normal is frozen for the step, so a contact never flips during open-close iteration.
#pragma once
#include "step_context.h"

namespace dda {

// What the detection of every pair reads of each block, made once a step: the block's box
// widened by the detection's reach max(d0, d9) (m) and each edge's length (m; edge k from vertex
// k to k + 1, flat as Blocks::xy).
void detection_geometry(const Blocks& blocks, double d0, double d9, DetectionGeometry& out);
// All contacts between blocks i and j (i < j) in the current geometry, appended to `out`: d0
// the search distance and d9 the penetration limit (m), angle_tolerance_rad the edge-to-edge
// angle tolerance and sin_tol its sine; `g` from detection_geometry with the same d0, d9.
void detect_pair_contacts(const Blocks& blocks, const DetectionGeometry& g, int i, int j, double d0, double d9,
                          double angle_tolerance_rad, double sin_tol, std::vector<DetectedContact>& out);
// The same, making the geometry of every block for this one pair (for tests and one-off calls).
void detect_pair_contacts(const Blocks& blocks, int i, int j, double d0, double d9,
                          double angle_tolerance_rad, std::vector<DetectedContact>& out);

// Detects contacts for ctx.pairs in `world`'s blocks, replaces `contacts` (the last step's:
// World::step hands over its state's) keeping the memory of contacts found again (same key, or
// same vertex against the same block), and fills ctx.kin and the start states. A new contact
// starts locked when it penetrates, or at the run's first step when its gap is at most
// initial_closed_gap (Shi's initial locks); otherwise open.
void contact_detect(const World& world, std::vector<Contact>& contacts, StepContext& ctx);
double initial_closed_gap(const World& world);  // (m) max(s0, f0) w0, see contact_detect.cpp
// From this many candidate pairs up, contact_detect tests the second half of the pairs, and
// builds the second half of the contacts' kinematics, on another thread: the same contacts,
// in the same order, with the same bits. Detection is the largest stage of a loose packing's
// step (bench_scaling at 20,034 grains: 0.134 -> 0.085 s, the step 0.206 -> 0.157 s).
// The contacts' memory (which earlier contact each continues) stays on one thread, in order.
constexpr size_t kTwoThreadDetectionPairs = 2000;

}  // namespace dda
