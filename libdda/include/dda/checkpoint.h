// Checkpoint and restart: the complete state of a World (geometry, moments, stresses,
// velocities, contacts with their memory, load points and anchors, penalty, time step, step
// count, and the scene with its current loads) in one binary blob. A world resumed from a
// checkpoint continues bit-identically to the one that wrote it (tested by state hash).
//
// Format: the line "libdda-checkpoint N\n" (N = 4), then length-prefixed sections (little-endian
// 64-bit sizes, raw IEEE doubles), the scene as its JSON file text first. Doubles are stored
// as their bytes, never printed, so nothing is rounded.
#pragma once
#include <iosfwd>
#include <string>

#include "dda/world.h"

namespace dda {

void save_checkpoint(const World& world, std::ostream& out);
World load_checkpoint(std::istream& in);  // throws InputError on a malformed or foreign blob

// Byte-level writer / reader shared by the World and BiaxialTest checkpoints.
class BinaryWriter {
 public:
  explicit BinaryWriter(std::ostream& out) : out_(out) {}
  void u64(std::uint64_t v);
  void f64(double v);
  void bytes(const void* p, std::size_t n);
  void text(const std::string& s);
  template <class T>
  void pod_vector(const std::vector<T>& v) {
    u64(v.size());
    if (!v.empty()) bytes(v.data(), v.size() * sizeof(T));
  }
 private:
  std::ostream& out_;
};

class BinaryReader {
 public:
  explicit BinaryReader(std::istream& in) : in_(in) {}
  std::uint64_t u64();
  double f64();
  void bytes(void* p, std::size_t n);
  std::string text();
  template <class T>
  std::vector<T> pod_vector() {
    const std::uint64_t n = u64();
    if (n > (std::uint64_t{1} << 34) / sizeof(T)) fail("array too large");
    std::vector<T> v(n);
    if (n) bytes(v.data(), n * sizeof(T));
    return v;
  }
  [[noreturn]] void fail(const std::string& what);
 private:
  std::istream& in_;
};

}  // namespace dda
