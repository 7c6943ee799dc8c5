// SPDX-License-Identifier: MIT
/// @file
/// Scene files: one documented, versioned JSON format for everything a Scene holds (blocks,
/// materials, joints, loads, anchors, solver settings), read and written by C++ and Python.
///
///   {"format": "libdda-scene", "version": 1,
///    "materials": [{"name", "youngs_modulus" (Pa), "poisson_ratio", "density" (kg/m^3)}],
///    "default_joint": {"friction_deg", "cohesion" (Pa), "tensile_strength" (Pa), "contact_enabled"},
///    "joints": [{"group_a", "group_b", "joint": {...}}],
///    "blocks": [{"vertices": [[x, y], ...] (m, counter-clockwise), "material", "joint_group",
///                "model": "deformable" | "rigid" | "fixed",
///                "prescribed": ["u0", "v0", "r0", "eps_x", "eps_y", "gamma_xy"] (subset),
///                "prescribed_rate": [6 numbers], "initial_velocity": [6], "initial_stress": [3] (Pa)}],
///    "point_loads": [{"block", "point": [x, y], "force": [fx, fy] (N/m)}],
///    "anchored_points": [{"block", "point": [x, y], "velocity": [vx, vy] (m/s)}],
///    "settings": {every Settings field by its C++ name; enums as "static", "plane_strain", ...}}
///
/// Every field except "format", "version" and "blocks" may be left out (the defaults of
/// scene.h apply); unknown fields are refused. A file that does not fit is refused with an
/// InputError giving the path of the field (e.g. "blocks[3].vertices[2][1]"), the value and what
/// was expected. The physics checks (polygon validity, E > 0, ...) are World's, at construction.
#pragma once
#include <string>

#include "dda/scene.h"

namespace dda {

inline constexpr int kSceneFormatVersion = 1;

std::string scene_to_json(const Scene& scene);
Scene scene_from_json(const std::string& text);
void save_scene(const Scene& scene, const std::string& path);
Scene load_scene(const std::string& path);

}  // namespace dda
