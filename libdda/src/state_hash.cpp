// SPDX-License-Identifier: MIT
// World::state_hash: the determinism check's fingerprint of a World (vertices, stresses,
// velocities, rotations, contacts, penalty, time step and time), bit for bit.
#include "dda/world.h"
#include "fnv1a.h"

namespace dda {

std::uint64_t World::state_hash() const {
  // Not FNV's offset basis (a digit short of it): the start the recorded state hashes were made
  // with, kept so that they stay comparable.
  Fnv1a64 f{1469598103934665603ull};
  auto mix_bytes = [&](const void* p, size_t len) { f.add(p, len); };
  auto mix = [&](double v) { mix_bytes(&v, sizeof v); };
  for (double v : state_.blocks.xy) mix(v);
  for (const Vec3& v : state_.blocks.stress) mix_bytes(v.data(), sizeof(double) * 3);
  for (const Vec6& v : state_.blocks.velocity) mix_bytes(v.data(), sizeof(double) * 6);
  for (double v : state_.blocks.rotation_rad) mix(v);
  for (const Contact& c : state_.contacts) {
    const int ints[6] = {static_cast<int>(c.kind), c.a, c.va, c.b, c.vb, static_cast<int>(c.state)};
    mix_bytes(ints, sizeof ints);
    mix(c.shear_elastic);
    mix(c.normal_force);
  }
  mix(state_.penalty);
  mix(state_.dt);
  mix(set_dt_);
  mix(state_.time);
  return f.h;
}

}  // namespace dda
