// SPDX-License-Identifier: MIT
// Small seeded perturbations of a specimen, for ensembles: a perfect lattice of identical
// grains is a bifurcation problem, so one run is one branch; N runs of the same specimen, each
// moved by its own tiny perturbation, sample the branches.
#pragma once
#include <cstdint>

#include "dda/specimen.h"

namespace dda {

struct SpecimenPerturbation {
  // Each grain is moved rigidly by (position * a, position * b) (m) and turned about its
  // centroid by rotation_rad * c (rad), with a, b, c uniform in [-1, 1) from a SplitMix64 stream
  // seeded by `seed`, drawn grain by grain in the specimen's order. Both zero: no perturbation.
  double position = 0;   // (m), in [0, 1e-3]
  double rotation_rad = 0;  // (rad), in [0, 0.1]
  std::uint64_t seed = 0;
  bool active() const { return position > 0 || rotation_rad > 0; }
};

// Throws InputError naming the field when position or rotation_rad is negative, not finite or
// above its range (the ranges keep a perturbation small against any grain of a DDA specimen).
void validate_perturbation(const SpecimenPerturbation& perturbation);

// The specimen with every grain moved by `perturbation` (the box, width and height, unchanged).
// Grains that touch or nearly touch can overlap after it: the scene's overlap check refuses
// such a specimen, naming the pair.
Specimen perturb_specimen(const Specimen& specimen, const SpecimenPerturbation& perturbation);

}  // namespace dda
