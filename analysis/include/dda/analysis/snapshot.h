// SPDX-License-Identifier: MIT
// Plain snapshot of a granular DDA state: the one input of every analysis function.
//
// The snapshot is engine independent: it can be filled from a live world, from a saved
// run or by hand (tests build synthetic ones). Units are SI (m, N per unit thickness);
// angles are radians and their names end in _rad. Nothing here depends on CGAL or GSL.
#pragma once

#include <cstddef>
#include <vector>

namespace dda::analysis {

// Wall identifiers used in Contact::b: the plates of the biaxial cell. In a snapshot of any
// other scene the walls are its fixed and prescribed blocks, wall k (from 0) coded -(k + 1).
inline constexpr int wall_bottom = -1;
inline constexpr int wall_top = -2;
inline constexpr int wall_left = -3;
inline constexpr int wall_right = -4;

// One contact between particle a and particle b (b >= 0) or a wall (b = -1..-4).
struct Contact {
  int a = 0;             // particle index, 0 <= a < particles
  int b = 0;             // particle index (!= a) or wall id in [-wall_count, -1]
  double px = 0, py = 0; // contact point (m)
  double nx = 0, ny = 1; // unit normal, pointing from b to a
  double normal_force = 0; // N per unit thickness, compression positive
  double shear_force = 0;  // N per unit thickness
  int state = 0;           // 0 open, 1 sliding, 2 locked
};

// Inner faces of the plates (m): the specimen is [xmin, xmax] x [ymin, ymax].
struct Box {
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
  double width() const { return xmax - xmin; }
  double height() const { return ymax - ymin; }
  double area() const { return width() * height(); }
};

struct Snapshot {
  // #V*2 flat vertex coordinates x0,y0,x1,y1,... (m), counter-clockwise per particle.
  std::vector<double> xy;
  // #particles+1 CSR offsets (in vertices, not doubles): vertex k of particle i is
  // (xy[2*(vertex_begin[i]+k)], xy[2*(vertex_begin[i]+k)+1]), k < vertex_begin[i+1]-vertex_begin[i].
  std::vector<int> vertex_begin{0};
  // #particles*2 centroids x0,y0,x1,y1,... (m).
  std::vector<double> centroid;
  // #particles cumulative rigid rotation (rad), unwrapped, counter-clockwise positive.
  std::vector<double> rotation_rad;
  // Particle-particle and particle-wall contacts (open ones included, state 0).
  std::vector<Contact> contacts;
  // Inner faces of the plates; in a snapshot of any other scene, the bounding box of the
  // particles' vertices.
  Box box;
  // The walls a contact's b may name, -wall_count .. -1 (the biaxial cell's four plates).
  int wall_count = 4;

  std::size_t particle_count() const {
    return vertex_begin.empty() ? 0 : vertex_begin.size() - 1;
  }
};

// Checks that a snapshot is consistent and throws std::invalid_argument naming the
// array, particle or contact and what is wrong:
//  - vertex_begin non-empty, starts at 0, non-decreasing, >= 3 vertices per particle,
//    last entry = xy.size()/2 (and xy.size() even);
//  - centroid.size() = 2*particles, rotation_rad.size() = particles;
//  - every coordinate, centroid, rotation, contact value and box face finite;
//  - every particle polygon counter-clockwise (shoelace signed area > 0);
//  - contacts: 0 <= a < particles, b != a with b a particle or a wall id in [-wall_count, -1],
//    |(nx, ny)| = 1 within 1e-6, state in {0, 1, 2};
//  - box: xmin < xmax and ymin < ymax.
void validate(const Snapshot& snapshot);

// Signed area (m^2) of particle i by the shoelace formula
//   A = (1/2) sum_k (x_k y_{k+1} - x_{k+1} y_k), positive for counter-clockwise vertices.
// No validation (call validate first); i must be a valid index.
double particle_area(const Snapshot& snapshot, std::size_t i);

// #particles areas (m^2), particle_area for each particle.
std::vector<double> particle_areas(const Snapshot& snapshot);

// #particles area-equivalent radii r_i = sqrt(A_i / pi) (m).
std::vector<double> area_equivalent_radii(const Snapshot& snapshot);

// True for a contact that transmits force: state != 0 (sliding or locked) and
// normal_force > 0 (compression positive).
inline bool is_closed(const Contact& c) { return c.state != 0 && c.normal_force > 0; }

// Regular n-gon helper used by tests, examples and bindings: appends the vertices of a
// regular polygon with `sides` vertices, circumradius `radius` (m), centred at (cx, cy),
// first vertex at angle `first_vertex_angle_rad` (rad, pi/2 = straight up, as the paper's
// 11-gons), counter-clockwise, to `snapshot` (xy, vertex_begin, centroid, rotation_rad = 0).
void append_regular_polygon(Snapshot& snapshot, double cx, double cy, double radius, int sides,
                            double first_vertex_angle_rad);

}  // namespace dda::analysis
