// SPDX-License-Identifier: MIT
#include "contact_detect.h"

#include <algorithm>
#include <cmath>
#include <array>
#include <utility>
#include <vector>

#include "broad_phase.h"
#include "dda/geometry.h"
#include "task.h"

namespace dda {

namespace {

double wrap_angle(double a) {  // to [-pi, pi)
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

Vec2 outward_normal(const Vec2& from, const Vec2& to) {
  const Vec2 d = (to - from).normalized();
  return Vec2(d.y(), -d.x());  // right of the edge: outside of a counter-clockwise block
}

// The vertex wedge lies on the outer side of a line with outward normal n (within tol).
bool wedge_outside(const Vec2& prev, const Vec2& p, const Vec2& next, const Vec2& n,
                   double sin_tol) {
  return (prev - p).normalized().dot(n) >= -sin_tol && (next - p).normalized().dot(n) >= -sin_tol;
}

struct Arc {  // angles [start, start + width], width >= 0
  double start, width;
};

// Outward normal cone of a counter-clockwise polygon at a vertex: from the normal of the
// incoming edge to that of the outgoing edge. Empty (width < 0) at a reflex vertex.
Arc normal_cone(const Vec2& prev, const Vec2& p, const Vec2& next) {
  const Vec2 n_in = outward_normal(prev, p), n_out = outward_normal(p, next);
  const double a0 = std::atan2(n_in.y(), n_in.x());
  const double w = wrap_angle(std::atan2(n_out.y(), n_out.x()) - a0);
  return {a0, w};
}

// Intersection of two arcs (each narrower than pi + tolerance); false when empty.
bool intersect(const Arc& a, const Arc& b, Arc& out) {
  bool found = false;
  for (int k = -1; k <= 1; ++k) {
    const double s = wrap_angle(b.start - a.start) + 2 * kPi * k;
    const double lo = std::max(0.0, s), hi = std::min(a.width, s + b.width);
    if (lo <= hi && (!found || hi - lo > out.width)) {
      out = {a.start + lo, hi - lo};
      found = true;
    }
  }
  return found;
}

}  // namespace

void detection_geometry(const Blocks& blocks, double d0, double d9, DetectionGeometry& out) {
  // Every rule below needs a vertex within d0 (vertex-vertex: closer than r <= d0) or within
  // max(d0, d9) of an edge (vertex-edge: gap in [-d9, d0] with the projection inside the edge)
  // of the other block, so only vertices inside the other block's box widened by that reach
  // and edges crossing it can take part. The widening has a relative margin of 1e-9 so that
  // round-off never drops a pair at exactly d0.
  const double reach = std::max(d0, d9) * (1 + 1e-9) + 1e-12;
  out.reach_box.resize(static_cast<size_t>(blocks.count()));
  out.edge_length.resize(blocks.xy.size() / 2);
  for (int i = 0; i < blocks.count(); ++i) {
    out.reach_box[i] = block_bounds(blocks, i, reach);
    const int n = blocks.vertex_count(i);
    for (int k = 0; k < n; ++k)
      out.edge_length[blocks.vertex_begin[i] + k] = (blocks.vertex(i, k + 1 < n ? k + 1 : 0) - blocks.vertex(i, k)).norm();
  }
}

void detect_pair_contacts(const Blocks& blocks, int i, int j, double d0, double d9, double angle_tolerance_rad,
                          std::vector<DetectedContact>& out) {
  DetectionGeometry g;
  detection_geometry(blocks, d0, d9, g);
  detect_pair_contacts(blocks, g, i, j, d0, d9, angle_tolerance_rad, std::sin(angle_tolerance_rad), out);
}

void detect_pair_contacts(const Blocks& blocks, const DetectionGeometry& g, int i, int j, double d0, double d9,
                          double angle_tolerance_rad, double sin_tol, std::vector<DetectedContact>& out) {
  auto wrap = [&](int blk, int k) {  // k in [-1, n]
    const int n = blocks.vertex_count(blk);
    return k < 0 ? k + n : k >= n ? k - n : k;
  };
  auto V = [&](int blk, int k) { return blocks.vertex(blk, wrap(blk, k)); };
  // |V(k + 1) - V(k)|, the length of edge k (k in [-1, n]).
  auto edge_length = [&](int blk, int k) { return g.edge_length[blocks.vertex_begin[blk] + wrap(blk, k)]; };
  // Filtering on the boxes widened by the reach (detection_geometry) first skips most of the
  // ni x nj vertex pairs of two neighbouring grains; the loops keep their order, so the contacts
  // found, and their order, are the same as without the filter.
  const Aabb& box_i = g.reach_box[i];
  const Aabb& box_j = g.reach_box[j];
  thread_local std::vector<int> cand_i, cand_j;
  thread_local std::vector<std::pair<int, int>> near;  // vertex-vertex pairs (p of i, q of j)
  cand_i.clear();
  cand_j.clear();
  near.clear();
  for (int p = 0; p < blocks.vertex_count(i); ++p)
    if (box_j.contains(blocks.vertex(i, p))) cand_i.push_back(p);
  for (int q = 0; q < blocks.vertex_count(j); ++q)
    if (box_i.contains(blocks.vertex(j, q))) cand_j.push_back(q);
  if (cand_i.empty() && cand_j.empty()) return;
  // Vertex-vertex pairs: closer than d0 and than a tenth of the shortest edge at either
  // vertex, so that a vertex sliding along an edge stays a vertex-edge contact until it is
  // really at the corner.
  for (int p : cand_i) {
    const Vec2 P = V(i, p);
    const Vec2 Pp = V(i, p - 1), Pn = V(i, p + 1);
    const double lp_in = edge_length(i, p - 1), lp_out = edge_length(i, p);  // |P - Pp|, |Pn - P|
    const double lp = std::min(lp_in, lp_out);
    for (int q : cand_j) {
      const Vec2 Q = V(j, q);
      const Vec2 Qp = V(j, q - 1), Qn = V(j, q + 1);
      const double lq_in = edge_length(j, q - 1), lq_out = edge_length(j, q);
      const double radius = std::min({d0, 0.1 * lp, 0.1 * lq_in, 0.1 * lq_out});
      if ((P - Q).squaredNorm() >= radius * radius) continue;
      near.emplace_back(p, q);
      // Normal from j toward i: outward cone of j at q intersected with minus the cone of i at p.
      Arc cone_q = normal_cone(Qp, Q, Qn), cone_p = normal_cone(Pp, P, Pn);
      DetectedContact c{ContactKind::VertexVertex, i, p, j, q, P, Vec2::Zero(), 0};
      c.length = 0.5 * std::min({lp_in, lp_out, lq_in, lq_out});
      bool have = false;
      if (cone_q.width >= 0 && cone_p.width >= 0) {
        Arc wq{cone_q.start - angle_tolerance_rad / 2, cone_q.width + angle_tolerance_rad};
        Arc wp{cone_p.start + kPi - angle_tolerance_rad / 2, cone_p.width + angle_tolerance_rad};
        Arc common{0, 0};
        if (intersect(wq, wp, common)) {
          const double a = common.start + common.width / 2;
          c.normal = Vec2(std::cos(a), std::sin(a));
          have = true;
        }
      }
      if (!have) {
        // Shi's rule: the candidate (vertex, edge) with the largest signed distance.
        double best = -INFINITY;
        auto consider = [&](const Vec2& vertex, const Vec2& vprev, const Vec2& vnext,
                            const Vec2& e0, const Vec2& e1, double sign) {
          const Vec2 n = outward_normal(e0, e1);
          if (!wedge_outside(vprev, vertex, vnext, n, sin_tol)) return;
          const double dist = (vertex - e0).dot(n);
          if (dist > best) {
            best = dist;
            c.normal = sign * n;  // normal from j toward i
            have = true;
          }
        };
        consider(P, Pp, Pn, Qp, Q, 1.0);
        consider(P, Pp, Pn, Q, Qn, 1.0);
        consider(Q, Qp, Qn, Pp, P, -1.0);
        consider(Q, Qp, Qn, P, Pn, -1.0);
      }
      if (!have) continue;
      c.gap = (P - Q).dot(c.normal);
      if (c.gap < -d9 || c.gap > d0) continue;
      out.push_back(c);
    }
  }
  auto is_near = [&](int p, int q) {
    for (auto [np, nq] : near)
      if (np == p && nq == q) return true;
    return false;
  };
  // Vertex-edge: vertices of `a` against the edges of `b` that cross a's widened box.
  auto vertex_edge = [&](int a, int b, bool a_is_i, const std::vector<int>& cand, const Aabb& box_a) {
    const int nb = blocks.vertex_count(b);
    thread_local std::vector<int> edges;
    edges.clear();
    for (int e = 0; e < nb; ++e)
      if (box_a.overlaps_segment(blocks.vertex(b, e), blocks.vertex(b, (e + 1) % nb))) edges.push_back(e);
    for (int p : cand) {
      const Vec2 P = V(a, p);
      for (int e : edges) {
        const int e1 = e + 1 < nb ? e + 1 : 0;
        if (a_is_i ? is_near(p, e) || is_near(p, e1) : is_near(e, p) || is_near(e1, p)) continue;  // vertex-vertex
        const Vec2 Q0 = V(b, e), Q1 = V(b, e1);
        const Vec2 edge = Q1 - Q0;
        const double l2 = edge.squaredNorm();
        const double w = (P - Q0).dot(edge) / l2;
        if (w <= 0 || w >= 1) continue;
        const double l = edge_length(b, e);  // sqrt(l2)
        const double gap = cross(P - Q0, edge) / l;  // [S88] Eq. 4.18 with l = |P2P3|
        if (gap < -d9 || gap > d0) continue;
        const Vec2 n(edge.y() / l, -edge.x() / l);
        if (!wedge_outside(V(a, p - 1), P, V(a, p + 1), n, sin_tol)) continue;
        DetectedContact c{ContactKind::VertexEdge, a, p, b, e, P, n, gap};
        c.edge_ratio = w;
        c.length = 0.5 * l;
        out.push_back(c);
      }
    }
  };
  vertex_edge(i, j, true, cand_i, box_i);
  vertex_edge(j, i, false, cand_j, box_j);
}

double initial_closed_gap(const World& world) {
  // f0 w0 is the gap up to which a closed contact stays closed (open_close.cpp), so a contact
  // this close is one the open-close rules would keep closed: starting it so adds no state they
  // would not hold. It is far below the penetration a loaded contact settles at (g3 w0 = 4e-4
  // w0 under the adaptive penalty), so the closed spring's pull over it is negligible beside
  // the load. s0 w0 when larger: [N]'s setInitialLocks closes every contact within its
  // open-to-close tolerance (s0 = 2e-4 there), which an open contact must penetrate to close.
  const Settings& s = world.settings();
  return std::max(s.open_to_close_tolerance, s.close_to_open_tolerance) * world.w0();
}

namespace {

// The step's contact for a found one, `c` (with the state, shear and forces of `prev`, the
// earlier contact it continues, or none), and its kinematics linearised over the step, `k`.
void continue_contact(const World& world, const DetectedContact& d, const Contact* prev, Contact& c,
                      ContactKinematics& k) {
  const Blocks& blocks = world.blocks();
  c.kind = d.kind;
  c.a = d.a;
  c.va = d.va;
  c.b = d.b;
  c.vb = d.vb;
  c.point = d.point;
  c.normal = d.normal;
  c.length = d.length;
  c.gap = d.gap;
  const JointProperties& joint = world.joint(d.a, d.b);
  if (prev) {
    const Contact& o = *prev;
    c.state = o.state;
    c.slip_sign = o.slip_sign;
    c.shear_elastic = o.shear_elastic;
    c.normal_force = o.normal_force;
    c.shear_force = o.shear_force;
    c.bonded = o.bonded;
  } else {
    // A new contact already penetrating starts closed (locked, checked by open-close). So does
    // one found at the start of a run touching within the open-close tolerance, as Shi's initial
    // locks ([N] setInitialLocks) have it: a block placed on a surface at zero gap (or 1e-12 m
    // off it) would otherwise fall freely for the whole first step, no spring holding it, and
    // land with a bounce (an error of first order in dt on an incline). It starts locked, and
    // the open-close loop makes it slide where friction cannot hold it.
    const bool touching = world.step_count() == 0 && d.gap <= initial_closed_gap(world);
    c.state = d.gap < 0 || touching ? ContactState::Locked : ContactState::Open;
    c.bonded = world.step_count() == 0 && (joint.cohesion > 0 || joint.tensile_strength > 0);
  }
  // Linearised kinematics over the step.
  k.a = d.a;
  k.b = d.b;
  const Vec2 ca = blocks.centroid[d.a], cb = blocks.centroid[d.b];
  auto T = [](const Vec2& x, const Vec2& c0) { return displacement_matrix(x.x() - c0.x(), x.y() - c0.y()); };
  const Vec2 t(-d.normal.y(), d.normal.x());
  if (d.kind == ContactKind::VertexEdge) {
    const int nb = blocks.vertex_count(d.b);
    const Vec2 P = d.point, Q0 = blocks.vertex(d.b, d.vb), Q1 = blocks.vertex(d.b, (d.vb + 1) % nb);
    const double l = (Q1 - Q0).norm();
    // Gradients of A = cross(P - Q0, Q1 - Q0), the doubled signed triangle area.
    const Vec2 dA_dP(Q1.y() - Q0.y(), -(Q1.x() - Q0.x()));
    const Vec2 dA_dQ0(P.y() - Q1.y(), Q1.x() - P.x());
    const Vec2 dA_dQ1(Q0.y() - P.y(), P.x() - Q0.x());
    k.normal_a = (dA_dP.transpose() * T(P, ca)).transpose() / l;
    k.normal_b = (dA_dQ0.transpose() * T(Q0, cb) + dA_dQ1.transpose() * T(Q1, cb)).transpose() / l;
    const double w = d.edge_ratio;
    k.tangent_a = (t.transpose() * T(P, ca)).transpose();
    k.tangent_b = -(t.transpose() * ((1 - w) * T(Q0, cb) + w * T(Q1, cb))).transpose();
    c.point = (1 - w) * Q0 + w * Q1;
  } else {
    const Vec2 P = d.point, Q = blocks.vertex(d.b, d.vb);
    k.normal_a = (d.normal.transpose() * T(P, ca)).transpose();
    k.normal_b = -(d.normal.transpose() * T(Q, cb)).transpose();
    k.tangent_a = (t.transpose() * T(P, ca)).transpose();
    k.tangent_b = -(t.transpose() * T(Q, cb)).transpose();
    c.point = 0.5 * (P + Q);
  }
  k.gap0 = d.gap;
  k.shear0 = c.state == ContactState::Open ? 0.0 : c.shear_elastic;
  k.friction_tan = std::tan(deg_to_rad(joint.friction_deg));
  k.cohesion_force = c.bonded ? joint.cohesion * c.length : 0.0;
  k.tensile_force = c.bonded ? joint.tensile_strength * c.length : 0.0;
  k.gap = d.gap;
  k.normal_force_prev = c.state == ContactState::Open ? 0.0 : c.normal_force;
}

// body(from, to, half) over [0, n) in two halves, half 0 then half 1; with `two`, half 1 is a
// task of `tasks` meanwhile (the halves must not share what they write).
template <class Body>
void in_two_halves(TaskSystem& tasks, size_t n, bool two, Body body) {
  if (!two) {
    body(size_t{0}, n, 0);
    return;
  }
  const size_t mid = n / 2;
  Task<void> rest = Task<void>::start(tasks, [&] { body(mid, n, 1); });
  body(size_t{0}, mid, 0);
  rest.get();
}

std::array<int, 5> contact_key(ContactKind kind, int a, int va, int b, int vb) {
  return {static_cast<int>(kind), a, va, b, vb};
}

}  // namespace

void contact_detect(const World& world, std::vector<Contact>& contacts, StepContext& ctx) {
  const Blocks& blocks = world.blocks();
  const Settings& s = world.settings();
  const double h1 = deg_to_rad(s.angle_tolerance_deg);
  DetectionScratch& m = ctx.detection;
  detection_geometry(blocks, world.search_distance(), world.penetration_limit(), m.geometry);
  const double sin_h1 = std::sin(h1);
  std::vector<DetectedContact>& found = m.found;
  found.clear();
  auto detect_range = [&](size_t from, size_t to, std::vector<DetectedContact>& out) {
    for (size_t q = from; q < to; ++q) {
      const auto [i, j] = ctx.pairs[q];
      detect_pair_contacts(blocks, m.geometry, i, j, world.search_distance(), world.penetration_limit(), h1, sin_h1, out);
    }
  };
  // Each half of the pairs into its own list, the second appended after the first: the pairs'
  // contacts in the same order as on one thread.
  const bool two_threads = ctx.pairs.size() >= kTwoThreadDetectionPairs && world.tasks().threads() > 1;
  std::vector<DetectedContact>& second = m.second;
  second.clear();
  in_two_halves(world.tasks(), ctx.pairs.size(), two_threads,
                [&](size_t from, size_t to, int half) { detect_range(from, to, half == 0 ? found : second); });
  found.insert(found.end(), second.begin(), second.end());
  // Memory lookups: exact key, then the same vertex against the same block (a vertex that
  // slid onto the next edge, or a vertex-vertex contact that became vertex-edge). Each is a list
  // of (key, contact) sorted by key and then contact, so that the first entry of a key is its
  // earliest contact, the one that answers for the key: two flat lists, where hash maps cost an
  // allocation per entry at every step.
  const std::vector<Contact>& old = contacts;
  using KeyedContact = DetectionScratch::KeyedContact;
  std::vector<KeyedContact>& by_key = m.by_key;
  std::vector<KeyedContact>& by_vertex = m.by_vertex;
  by_key.clear();
  by_vertex.clear();
  for (int k = 0; k < static_cast<int>(old.size()); ++k) {
    const Contact& c = old[k];
    by_key.emplace_back(contact_key(c.kind, c.a, c.va, c.b, c.vb), k);
    by_vertex.emplace_back(contact_key(ContactKind::VertexEdge, c.a, c.va, c.b, -1), k);
    if (c.kind == ContactKind::VertexVertex)
      by_vertex.emplace_back(contact_key(ContactKind::VertexEdge, c.b, c.vb, c.a, -1), k);
  }
  std::sort(by_key.begin(), by_key.end());
  std::sort(by_vertex.begin(), by_vertex.end());
  // The contact that answers for `key` in `list`, or -1.
  auto earliest = [](const std::vector<KeyedContact>& list, const std::array<int, 5>& key) {
    const auto it = std::lower_bound(list.begin(), list.end(), key,
                                     [](const KeyedContact& e, const std::array<int, 5>& k) { return e.first < k; });
    return it != list.end() && it->first == key ? it->second : -1;
  };
  // Which remembered contact each found one continues: in found order, first come first served.
  std::vector<char>& used = m.used;
  used.assign(old.size(), 0);
  std::vector<int>& previous = m.previous;
  previous.assign(found.size(), -1);
  for (size_t q = 0; q < found.size(); ++q) {
    const DetectedContact& d = found[q];
    int prev = earliest(by_key, contact_key(d.kind, d.a, d.va, d.b, d.vb));
    if (prev < 0 || used[prev]) prev = earliest(by_vertex, contact_key(ContactKind::VertexEdge, d.a, d.va, d.b, -1));
    if (prev >= 0 && used[prev]) prev = -1;
    if (prev >= 0) used[prev] = 1;
    previous[q] = prev;
  }
  std::vector<Contact>& next = m.next;
  next.assign(found.size(), Contact{});
  ctx.kin.assign(found.size(), ContactKinematics{});
  in_two_halves(world.tasks(), found.size(), two_threads, [&](size_t from, size_t to, int) {
    for (size_t q = from; q < to; ++q)
      continue_contact(world, found[q], previous[q] >= 0 ? &old[previous[q]] : nullptr, next[q], ctx.kin[q]);
  });
  contacts.swap(next);  // (the last step's contacts' memory serves the next step's)
  ctx.start_state.resize(contacts.size());
  ctx.start_slip.resize(contacts.size());
  ctx.flips.assign(contacts.size(), 0);
  for (size_t k = 0; k < contacts.size(); ++k) {
    ctx.start_state[k] = contacts[k].state;
    ctx.start_slip[k] = contacts[k].slip_sign;
  }
}

}  // namespace dda
