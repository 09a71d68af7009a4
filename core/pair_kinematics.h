// Relative geometry and motion of two balls at their contact point.
#pragma once

#include <cmath>

#include "core/vec.h"

namespace rockcut {

struct PairKinematics {
  Vec3 normal;         // unit, from ball i to ball j
  double overlap;      // Ri + Rj - distance; positive when the balls interpenetrate
  double arm_i;        // distance from centre i to the contact point along +normal
  double arm_j;        // distance from centre j to the contact point along -normal
  Vec3 velocity;       // velocity of j relative to i at the contact point
  Vec3 spin;           // angular velocity of j relative to i
  Vec3 mean_spin_dt;   // rotation of the pair as a whole during the step (for objectivity)
};

[[gnu::always_inline]] inline PairKinematics pair_kinematics(const Vec3& xi, const Vec3& xj, double ri, double rj,
                                      const Vec3& vi, const Vec3& vj, const Vec3& wi,
                                      const Vec3& wj, double dt) {
  PairKinematics k;
  const Vec3 d = xj - xi;
  const double dist = d.norm();
  k.normal = d / dist;
  k.overlap = ri + rj - dist;
  k.arm_i = ri - 0.5 * k.overlap;
  k.arm_j = rj - 0.5 * k.overlap;
  // Contact point c: c - xi = arm_i n, c - xj = -arm_j n.
  k.velocity = (vj - wj.cross(k.normal) * k.arm_j) - (vi + wi.cross(k.normal) * k.arm_i);
  k.spin = wj - wi;
  k.mean_spin_dt = 0.5 * (wi + wj) * dt;
  return k;
}

// Keeps a stored shear vector in the current contact plane as the pair rolls and
// spins: drops the out-of-plane part (restoring the magnitude when that part is not
// negligible) and turns it with the pair's mean spin about the normal.
[[gnu::always_inline]] inline void rotate_into_plane(Vec3& v, const Vec3& n,
                                                     const Vec3& mean_spin_dt) {
  const double mag2 = v.squaredNorm();
  if (mag2 == 0.0) return;
  const double vn = v.dot(n);
  v -= vn * n;
  // The normal turns by ~1e-8 rad a step in quasi-static runs: the magnitude lost by
  // the projection is then far below rounding over a whole run, and the sqrt is skipped.
  if (vn * vn > 1e-12 * mag2) {
    // A history that has turned onto the normal (rounding-level leftovers of a purely
    // normal motion) has no in-plane direction left to keep.
    const double rest = mag2 - vn * vn;
    if (!(rest > 0.0)) {
      v.setZero();
      return;
    }
    v *= std::sqrt(mag2 / rest);
  }
  v += mean_spin_dt.dot(n) * n.cross(v);
}

}  // namespace rockcut
