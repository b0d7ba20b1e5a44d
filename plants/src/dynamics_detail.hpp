// Private to the plants library: the small base-frame vector and symmetric-matrix helpers and the
// argument checks that the dynamics (dynamics.cpp) and the kinematics (kinematics.cpp) share
// (method.md §1.4–§1.9).
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>

#include "armtune/plants/dynamics.hpp"

namespace armtune::dynamics_detail {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

inline void check_size(const ArmData& data, Eigen::Index size, const char* what) {
  if (size != data.n) {
    throw std::invalid_argument(std::string("armtune dynamics: ") + what + " has size " + std::to_string(size) +
                                ", expected " + std::to_string(data.n));
  }
}

inline void check_model(const ArmModel& model, const ArmData& data) {
  if (model.dof() != data.n || static_cast<int>(model.links.size()) != data.n) {
    throw std::invalid_argument("armtune dynamics: model has " + std::to_string(model.dof()) + " joints and " +
                                std::to_string(model.links.size()) + " links, ArmData was sized for " +
                                std::to_string(data.n));
  }
  if (model.armature.size() != 0 && model.armature.size() != data.n) {
    throw std::invalid_argument("armtune dynamics: model.armature must have 0 or n entries");
  }
}

inline double armature_of(const ArmModel& model, int k) { return model.armature.size() == 0 ? 0.0 : model.armature[k]; }

// The hot loops work on three plain doubles per vector rather than Eigen::Vector3d: GCC splits
// a Vector3d into a 2-lane and a 1-lane part and spills them through the stack, and the mixed-
// width reloads defeat store-to-load forwarding (measured: a quarter of Newton–Euler's time).
struct V3 {
  double x, y, z;
};
inline V3 operator+(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3& operator+=(V3& a, const V3& b) { return a = a + b; }
inline V3 operator*(double s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 load(const Vector3d& v) { return {v[0], v[1], v[2]}; }
inline void store(Vector3d& out, const V3& v) {
  out[0] = v.x;
  out[1] = v.y;
  out[2] = v.z;
}

// A symmetric 3×3 matrix (inertia), upper triangle.
struct Sym3 {
  double xx, xy, xz, yy, yz, zz;
};
inline Sym3 load_sym(const Matrix3d& m) { return {m(0, 0), m(0, 1), m(0, 2), m(1, 1), m(1, 2), m(2, 2)}; }
inline V3 operator*(const Sym3& I, const V3& v) {
  return {I.xx * v.x + I.xy * v.y + I.xz * v.z, I.xy * v.x + I.yy * v.y + I.yz * v.z,
          I.xz * v.x + I.yz * v.y + I.zz * v.z};
}

// A frame in base coordinates: its axes and origin.
struct Frame {
  V3 x, y, z, o;
};
inline V3 load_col(const Matrix3d& m, int j) { return {m(0, j), m(1, j), m(2, j)}; }

}  // namespace armtune::dynamics_detail
