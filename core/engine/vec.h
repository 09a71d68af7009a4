#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <type_traits>

namespace rockcut {

using Vec3 = Eigen::Vector3d;

// The pair laws are written once for any 3-vector type with these free functions:
// Eigen's Vec3 for single pairs, and Triple, a plain aggregate of three doubles that
// the compiler keeps in registers and vectorises across pairs in a batch loop
// (an Eigen vector there blocks the loop vectoriser: aggregate copies).
struct Triple {
  double x, y, z;
};

[[gnu::always_inline]] inline Triple operator+(const Triple& a, const Triple& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
[[gnu::always_inline]] inline Triple operator-(const Triple& a, const Triple& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
[[gnu::always_inline]] inline Triple operator*(double s, const Triple& a) {
  return {s * a.x, s * a.y, s * a.z};
}
[[gnu::always_inline]] inline Triple operator/(const Triple& a, double s) {
  return {a.x / s, a.y / s, a.z / s};
}
[[gnu::always_inline]] inline double dot(const Triple& a, const Triple& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
[[gnu::always_inline]] inline Triple cross(const Triple& a, const Triple& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
[[gnu::always_inline]] inline Triple select(bool c, const Triple& a, const Triple& b) {
  return {c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z};
}

[[gnu::always_inline]] inline double dot(const Vec3& a, const Vec3& b) { return a.dot(b); }
[[gnu::always_inline]] inline Vec3 cross(const Vec3& a, const Vec3& b) { return a.cross(b); }
[[gnu::always_inline]] inline Vec3 select(bool c, const Vec3& a, const Vec3& b) {
  return c ? a : b;
}

template <class V>
V zero_vector() {
  if constexpr (std::is_same_v<V, Vec3>)
    return Vec3::Zero();
  else
    return V{0.0, 0.0, 0.0};
}

}  // namespace rockcut
