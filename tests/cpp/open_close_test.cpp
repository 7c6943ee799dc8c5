// SPDX-License-Identifier: MIT
// Stage 6 on its own (open_close.h): the state rules for one hand-made contact between a block and
// a fixed base, driven by a chosen trial displacement of the block.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dda/dda.h"
#include "open_close.h"
#include "world_access.h"

using namespace dda;

namespace {

struct OneContact {
  World world;
  StepContext ctx;
  explicit OneContact(ContactState state, int slip_sign) : world(scene()) {
    Contact c;
    c.kind = ContactKind::VertexEdge;
    c.a = 1;
    c.b = 0;
    c.state = state;
    c.slip_sign = slip_sign;
    WorldAccess::state(world).contacts = {c};
    ContactKinematics k;
    k.a = 1;
    k.b = 0;
    k.normal_a << 0, 1, 0, 0, 0, 0;  // gap grows as block 1 moves up
    k.tangent_a << 1, 0, 0, 0, 0, 0;  // shear grows as it moves right
    k.gap0 = 0;                       // touching: closed, carrying no force until it penetrates
    k.friction_tan = std::tan(deg_to_rad(25.0));
    ctx.kin = {k};
    ctx.penalty = 1e9;
    ctx.shear_penalty = 1e9;
    ctx.flips = {0};
  }
  static Scene scene() {
    Scene s;
    BlockSpec base{{{0, -1}, {2, -1}, {2, 0}, {0, 0}}};
    base.model = BlockModel::Fixed;
    s.add_block(base);
    s.add_block(BlockSpec{{{0.5, 0}, {1.5, 0}, {1.5, 1}, {0.5, 1}}});
    return s;
  }
  // Trial move of block 1 (m): dx along the tangent, dy along the normal.
  int step(double dx, double dy) {
    Vec6 da = Vec6::Zero();
    da << dx, dy, 0, 0, 0, 0;
    ctx.d = {Vec6::Zero(), da};
    return open_close(world.settings(), world.w0(), WorldAccess::state(world).contacts, ctx);
  }
  const Contact& contact() const { return world.contacts()[0]; }
};

}  // namespace

TEST(OpenClose, SlipReversalUnderLoadSticks) {
  // Shi's rule: a sliding contact whose slip reverses sticks (and the next iteration checks it).
  OneContact oc(ContactState::Sliding, 1);
  EXPECT_EQ(oc.step(-1e-9, -1e-6), 1);
  EXPECT_EQ(oc.contact().state, ContactState::Locked);
  EXPECT_EQ(oc.contact().slip_sign, 0);
}

TEST(OpenClose, SlipReversalWithoutStrengthSlidesOn) {
  // A closed contact at zero gap has no normal force and (no cohesion) no strength: it cannot
  // stick, so a reversal of its slip leaves it sliding, in the direction of its shear. (Locked,
  // it would carry ks |shear| against a strength of 0, and the next iteration would free it.)
  OneContact oc(ContactState::Sliding, 1);
  EXPECT_EQ(oc.step(-1e-9, 0), 1);  // the slip direction changed
  EXPECT_EQ(oc.contact().state, ContactState::Sliding);
  EXPECT_EQ(oc.contact().slip_sign, -1);
  // Slipping on in the same direction: no change.
  OneContact same(ContactState::Sliding, -1);
  EXPECT_EQ(same.step(-1e-9, 0), 0);
  EXPECT_EQ(same.contact().state, ContactState::Sliding);
  EXPECT_EQ(same.contact().slip_sign, -1);
}

TEST(OpenClose, LockedContactPastTheCoulombLimitSlides) {
  // ks |shear| = 1e9 * 1e-6 = 1e3 N/m against strength pn * 1e-7 * tan 25 = 46.6 N/m.
  OneContact oc(ContactState::Locked, 0);
  EXPECT_EQ(oc.step(1e-6, -1e-7), 1);
  EXPECT_EQ(oc.contact().state, ContactState::Sliding);
  EXPECT_EQ(oc.contact().slip_sign, 1);
}
