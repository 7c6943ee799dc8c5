// SPDX-License-Identifier: MIT
/// @file
/// Basic types shared by the whole engine. SI units throughout; angles in radians inside
/// the engine (degrees only at the user interface: scene fields named *_deg).
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace dda {

using Vec2 = Eigen::Vector2d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
/// T(x, y): the 2 x 6 displacement matrix of Shi's first-order block kinematics.
using Mat26 = Eigen::Matrix<double, 2, 6>;

/// Index of each of Shi's six block unknowns D = [u0, v0, r0, eps_x, eps_y, gamma_xy].
enum Dof : int { kU0 = 0, kV0 = 1, kR0 = 2, kEpsX = 3, kEpsY = 4, kGammaXY = 5 };

/// Which of the six unknowns a block solves for.
///  Deformable: all six (Shi's first-order kinematics).
///  Rigid:      u0, v0, r0 only (strain held at zero; 3 x 3 matrix blocks).
///  Fixed:      none: the block never moves and stays out of the matrix.
enum class BlockModel : std::uint8_t { Deformable, Rigid, Fixed };

enum class AnalysisMode : std::uint8_t {
  Dynamic,  ///< velocities carried from step to step (Newmark beta=1/2, gamma=1)
  Static,   ///< velocities zeroed each step; inertia term kept as a regulariser
  PureStatic  // no inertia term at all: a block without support makes K singular
};

enum class ElasticModel : std::uint8_t { PlaneStress, PlaneStrain };

enum class ContactState : std::uint8_t { Open = 0, Sliding = 1, Locked = 2 };

enum class ContactKind : std::uint8_t {
  VertexEdge = 0,   ///< vertex of block a against an edge of block b
  VertexVertex = 1  // vertex of block a against a vertex of block b
};

const char* to_string(ContactState s);
const char* to_string(ContactKind k);
const char* to_string(BlockModel m);

constexpr double kPi = 3.14159265358979323846;
inline double deg_to_rad(double deg) { return deg * kPi / 180.0; }
inline double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

/// The free-DOF mask of a block model: bit k set when unknown k is solved for.
inline std::uint8_t model_dof_mask(BlockModel m) {
  switch (m) {
    case BlockModel::Deformable: return 0b111111;
    case BlockModel::Rigid: return 0b000111;
    case BlockModel::Fixed: return 0;
  }
  return 0;
}

}  // namespace dda
