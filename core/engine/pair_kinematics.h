// Relative geometry and motion of two balls at their contact point.
//
// The pair laws (this file, contact_linear.h, parallel_bond.h) are templates over the
// 3-vector type, written branch-free: instantiated on Vec3 they evaluate one pair; on
// Triple, inside a loop over the pairs of a batch, the compiler runs one pair per SIMD
// lane (Simulation's bonded-pair kernel). One law, two drivers.
#pragma once

#include <cmath>
#include <type_traits>

#include "core/engine/vec.h"

namespace rockcut {

template <class V>
struct PairKinematicsOf {
  V normal;        // unit, from ball i to ball j
  double overlap;  // Ri + Rj - distance; positive when the balls interpenetrate
  double arm_i;    // distance from centre i to the contact point along +normal
  double arm_j;    // distance from centre j to the contact point along -normal
  V velocity;      // velocity of j relative to i at the contact point
  V spin;          // angular velocity of j relative to i
  V mean_spin_dt;  // rotation of the pair as a whole during the step (for objectivity)
};
using PairKinematics = PairKinematicsOf<Vec3>;

template <class V>
[[gnu::always_inline]] inline PairKinematicsOf<V> pair_kinematics_of(const V& xi, const V& xj,
                                                                     double ri, double rj,
                                                                     const V& vi, const V& vj,
                                                                     const V& wi, const V& wj,
                                                                     double dt) {
  PairKinematicsOf<V> k;
  const V d = xj - xi;
  const double dist = std::sqrt(dot(d, d));
  k.normal = d / dist;
  k.overlap = ri + rj - dist;
  k.arm_i = ri - 0.5 * k.overlap;
  k.arm_j = rj - 0.5 * k.overlap;
  // Contact point c: c - xi = arm_i n, c - xj = -arm_j n.
  k.velocity = (vj - k.arm_j * cross(wj, k.normal)) - (vi + k.arm_i * cross(wi, k.normal));
  k.spin = wj - wi;
  k.mean_spin_dt = (0.5 * dt) * (wi + wj);
  return k;
}

[[gnu::always_inline]] inline PairKinematics pair_kinematics(const Vec3& xi, const Vec3& xj,
                                                             double ri, double rj, const Vec3& vi,
                                                             const Vec3& vj, const Vec3& wi,
                                                             const Vec3& wj, double dt) {
  return pair_kinematics_of<Vec3>(xi, xj, ri, rj, vi, vj, wi, wj, dt);
}

// Keeps a stored shear vector in the current contact plane as the pair rolls and
// spins: drops the out-of-plane part (restoring the magnitude when that part is not
// negligible) and turns it with the pair's mean spin about the normal.
template <class V>
[[gnu::always_inline]] inline void rotate_into_plane(V& v, const std::type_identity_t<V>& n,
                                                     const std::type_identity_t<V>& mean_spin_dt) {
  const double mag2 = dot(v, v);
  const double vn = dot(v, n);
  const double rest = mag2 - vn * vn;
  // The normal turns by ~1e-8 rad a step in quasi-static runs: the magnitude lost by
  // the projection is then far below rounding over a whole run, and is not restored.
  // A history that has turned onto the normal (rounding-level leftovers of a purely
  // normal motion) has no in-plane direction left to keep: it is dropped.
  const bool restore = vn * vn > 1e-12 * mag2;
  const double scale =
      restore ? (rest > 0.0 ? std::sqrt(mag2 / (rest > 0.0 ? rest : 1.0)) : 0.0) : 1.0;
  const V in_plane = scale * (v - vn * n);
  v = in_plane + dot(mean_spin_dt, n) * cross(n, in_plane);
}

}  // namespace rockcut
