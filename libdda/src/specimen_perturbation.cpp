// SPDX-License-Identifier: MIT
#include "dda/specimen_perturbation.h"

#include <cmath>
#include <string>

#include "dda/errors.h"
#include "dda/geometry.h"
#include "split_mix64.h"

namespace dda {

void validate_perturbation(const SpecimenPerturbation& p) {
  if (!(std::isfinite(p.position) && p.position >= 0 && p.position <= 1e-3))
    throw InputError("perturbation position must be in [0, 1e-3] m, got " + std::to_string(p.position));
  if (!(std::isfinite(p.rotation_rad) && p.rotation_rad >= 0 && p.rotation_rad <= 0.1))
    throw InputError("perturbation rotation_rad must be in [0, 0.1] rad, got " + std::to_string(p.rotation_rad));
}

Specimen perturb_specimen(const Specimen& specimen, const SpecimenPerturbation& p) {
  validate_perturbation(p);
  Specimen out = specimen;
  if (!p.active()) return out;
  SplitMix64 rng{p.seed};
  for (std::vector<Vec2>& grain : out.particles) {
    const Vec2 shift(p.position * rng.symmetric(), p.position * rng.symmetric());
    const double turn = p.rotation_rad * rng.symmetric();
    const Vec2 c = polygon_moments(grain).centroid;
    const double cs = std::cos(turn), sn = std::sin(turn);
    for (Vec2& v : grain) {
      const Vec2 r = v - c;
      v = c + shift + Vec2(cs * r.x() - sn * r.y(), sn * r.x() + cs * r.y());
    }
  }
  return out;
}

}  // namespace dda
