// SPDX-License-Identifier: MIT
// Contact detection (stage 2) at scale: from kTwoThreadDetectionPairs candidate pairs up,
// contact_detect tests half of the pairs, and builds half of the contacts' kinematics, on a
// second thread. The contacts, and their order, must be those of testing every pair in order
// on one thread, and every contact must have its own kinematics.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "dda/biaxial.h"
#include "broad_phase.h"
#include "contact_detect.h"
#include "dda/specimen.h"
#include "step_context.h"
#include "dda/world.h"
#include "world_access.h"

namespace dda {
namespace {

TEST(ContactDetect, TwoThreadsFindTheOneThreadContactsInOrder) {
  BiaxialConfig c;
  c.layout = layout_filling(0.100, 0.193, 0.003, c.layout.order);  // about 2,000 grains
  BiaxialTest test{c};
  World& world = test.world();
  StepContext ctx;
  broad_phase(world, ctx);
  ASSERT_GE(ctx.pairs.size(), kTwoThreadDetectionPairs) << "too few pairs for the second thread";
  // One thread, every pair in order: the definition.
  std::vector<DetectedContact> one;
  const double h1 = deg_to_rad(world.settings().angle_tolerance_deg);
  for (auto [i, j] : ctx.pairs)
    detect_pair_contacts(world.blocks(), i, j, world.search_distance(), world.penetration_limit(), h1, one);
  contact_detect(world, WorldAccess::state(world).contacts, ctx);
  const std::vector<Contact>& found = world.contacts();
  std::printf("[measured] %zu candidate pairs, %zu contacts (two threads), %zu (one)\n", ctx.pairs.size(), found.size(),
              one.size());
  ASSERT_EQ(found.size(), one.size());
  ASSERT_GT(found.size(), kTwoThreadDetectionPairs);
  for (size_t k = 0; k < one.size(); ++k) {
    const Contact& f = found[k];
    const DetectedContact& d = one[k];
    ASSERT_TRUE(f.kind == d.kind && f.a == d.a && f.va == d.va && f.b == d.b && f.vb == d.vb) << "contact " << k;
    ASSERT_EQ(f.gap, d.gap) << "contact " << k;
    ASSERT_EQ(f.normal, d.normal) << "contact " << k;
    ASSERT_EQ(f.length, d.length) << "contact " << k;
    // Each contact's kinematics, built on either thread, belong to it.
    ASSERT_TRUE(ctx.kin[k].a == f.a && ctx.kin[k].b == f.b) << "contact " << k;
    ASSERT_GT(ctx.kin[k].normal_a.norm(), 0) << "contact " << k;
    ASSERT_GT(ctx.kin[k].tangent_b.norm(), 0) << "contact " << k;
  }
  ASSERT_EQ(ctx.kin.size(), found.size());
}

}  // namespace
}  // namespace dda
