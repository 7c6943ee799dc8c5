// SPDX-License-Identifier: MIT
// perturb_specimen: seeded, bounded, rigid moves of each grain.
#include <gtest/gtest.h>

#include <cmath>

#include "dda/errors.h"
#include "dda/geometry.h"
#include "dda/specimen_perturbation.h"

using namespace dda;

TEST(SpecimenPerturbation, MovesEachGrainRigidlyWithinItsBounds) {
  const Specimen s = paper_specimen();
  const SpecimenPerturbation p{1e-7, 1e-5, 7};
  const Specimen q = perturb_specimen(s, p);
  ASSERT_EQ(q.count(), s.count());
  EXPECT_EQ(q.width, s.width);
  EXPECT_EQ(q.height, s.height);
  int moved = 0;
  for (int i = 0; i < s.count(); ++i) {
    const PolygonMoments a = polygon_moments(s.particles[i]), b = polygon_moments(q.particles[i]);
    const Vec2 shift = b.centroid - a.centroid;
    EXPECT_LE(std::abs(shift.x()), 1e-7 * (1 + 1e-9));
    EXPECT_LE(std::abs(shift.y()), 1e-7 * (1 + 1e-9));
    EXPECT_NEAR(b.area, a.area, 1e-12 * a.area);  // rigid: the area is kept
    // the turn: the first vertex's angle about the centroid changes by at most 1e-5 rad
    const Vec2 r0 = s.particles[i][0] - a.centroid, r1 = q.particles[i][0] - b.centroid;
    EXPECT_LE(std::abs(std::atan2(r0.x() * r1.y() - r0.y() * r1.x(), r0.dot(r1))), 1e-5 * (1 + 1e-9));
    if (shift.norm() > 0) ++moved;
  }
  EXPECT_EQ(moved, s.count());
}

TEST(SpecimenPerturbation, TheSameSeedGivesTheSameBitsAnotherSeedOthers) {
  const Specimen s = paper_specimen();
  const Specimen a = perturb_specimen(s, {1e-7, 1e-5, 3}), b = perturb_specimen(s, {1e-7, 1e-5, 3}),
                 c = perturb_specimen(s, {1e-7, 1e-5, 4});
  EXPECT_EQ(a.particles, b.particles);
  EXPECT_NE(a.particles, c.particles);
  EXPECT_EQ(perturb_specimen(s, {}).particles, s.particles);  // none: unchanged, bit for bit
}

TEST(SpecimenPerturbation, OutOfRangeIsRefusedByName) {
  const Specimen s = paper_specimen();
  for (const SpecimenPerturbation& p : {SpecimenPerturbation{-1e-7, 0, 1}, SpecimenPerturbation{2e-3, 0, 1},
                                        SpecimenPerturbation{NAN, 0, 1}, SpecimenPerturbation{0, 0.2, 1},
                                        SpecimenPerturbation{0, INFINITY, 1}}) {
    try {
      perturb_specimen(s, p);
      FAIL() << "accepted position " << p.position << ", rotation " << p.rotation_rad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("perturbation"), std::string::npos) << e.what();
    }
  }
}
