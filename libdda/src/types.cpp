// SPDX-License-Identifier: MIT
#include "dda/types.h"

namespace dda {

const char* to_string(ContactState s) {
  switch (s) {
    case ContactState::Open: return "open";
    case ContactState::Sliding: return "sliding";
    case ContactState::Locked: return "locked";
  }
  return "?";
}
const char* to_string(ContactKind k) {
  return k == ContactKind::VertexEdge ? "vertex-edge" : "vertex-vertex";
}
const char* to_string(BlockModel m) {
  switch (m) {
    case BlockModel::Deformable: return "deformable";
    case BlockModel::Rigid: return "rigid";
    case BlockModel::Fixed: return "fixed";
  }
  return "?";
}

}  // namespace dda
