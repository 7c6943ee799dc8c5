// SPDX-License-Identifier: MIT
/// @file
/// Checkpoint and restart: the complete state of a World (geometry, moments, stresses,
/// velocities, contacts with their memory, load points and anchors, penalty, time step, step
/// count, and the scene with its current loads) in one binary blob. A world resumed from a
/// checkpoint continues bit-identically to the one that wrote it (tested by state hash).
///
/// Format (version 5): the line "libdda-checkpoint 5\n", the payload's length (u64), the payload
/// (length-prefixed sections: little-endian 64-bit sizes, raw IEEE doubles, the scene as its JSON
/// file text first) and a 64-bit FNV-1a checksum of everything before it. Doubles are stored as
/// their bytes, never printed, so nothing is rounded. A load verifies the length and the
/// checksum before it reads a field, then checks every field (indices in range, sizes within the
/// bytes left, the restored blocks consistent with the scene). Versions 1 to 4 (no length, no
/// checksum) still read, with the same field checks.
#pragma once
#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "dda/world.h"

namespace dda {

void save_checkpoint(const World& world, std::ostream& out);
/// Reads a World checkpoint from `in`'s current position (the whole rest of the stream is read
/// into memory, so that every size is checked against the bytes there are); leaves `in` just
/// after the World's part where the stream can seek. Throws InputError naming the field on a
/// malformed, corrupted or foreign blob.
World load_checkpoint(std::istream& in);

/// The 64-bit FNV-1a hash of `bytes` (the checkpoints' checksum).
std::uint64_t fnv1a64(std::string_view bytes);

/// Byte-level writer / reader shared by the World and BiaxialTest checkpoints.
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

/// Reads from bytes in memory, so that a size is checked against the bytes left before anything
/// is allocated for it. Every failure is an InputError "checkpoint: ...".
class BinaryReader {
 public:
  explicit BinaryReader(std::string_view data) : data_(data) {}
  std::uint64_t u64();
  double f64();
  void bytes(void* p, std::size_t n);
  std::string text();
  /// A count of items of `item_bytes` bytes each that are to follow: fails (naming `what`)
  /// when they cannot fit in the bytes left.
  std::uint64_t count(std::size_t item_bytes, const std::string& what);
  template <class T>
  std::vector<T> pod_vector(const std::string& what = "array") {
    const std::uint64_t n = count(sizeof(T), what);
    std::vector<T> v(n);
    if (n) bytes(v.data(), n * sizeof(T));
    return v;
  }
  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return data_.size() - pos_; }
  std::string_view data() const { return data_; }
  /// The framed section that starts at `head_start` (its head, read up to position()): its
  /// payload length, the payload and the checksum of head, length and payload. Verifies the
  /// length against the bytes left and the checksum, moves past the section and returns a
  /// reader over the payload. `what` names the section in the errors.
  BinaryReader framed(std::size_t head_start, const std::string& what);
  [[noreturn]] void fail(const std::string& what);
 private:
  std::string_view data_;
  std::size_t pos_ = 0;
};

/// Writes a framed section: `head` (already encoded), the payload's length, the payload and the
/// FNV-1a checksum of the three (BinaryReader::framed reads it).
void write_framed(std::ostream& out, const std::string& head, const std::string& payload);

/// The World part of a checkpoint read from `in` (load_checkpoint, and the World that starts a
/// BiaxialTest checkpoint).
World load_checkpoint(BinaryReader& in);

}  // namespace dda
