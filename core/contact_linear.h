// Linear contact with Coulomb slip (PFC's linear model), brief section 2.
// A small value type in the style of HOOMD's evaluators: parameters in, one
// evaluate() that updates the shear history and returns the force on ball j.
#pragma once

#include <cmath>

#include "core/pair_kinematics.h"

namespace rockcut {

struct LinearContact {
  double kn;        // contact normal stiffness (balls in series), N/m
  double ks;        // contact shear stiffness, N/m
  double friction;  // mu

  // Series combination of two per-ball stiffnesses.
  static double series(double ka, double kb) { return ka * kb / (ka + kb); }

  // `shear` is the stored shear force on j (history). Returns the force on j, and
  // sets `normal_force` (compression positive). Out of contact, the history resets.
  [[gnu::always_inline]] Vec3 evaluate(const PairKinematics& k, double dt, Vec3& shear,
                                       double& normal_force) const {
    if (k.overlap <= 0.0) {
      shear.setZero();
      normal_force = 0.0;
      return Vec3::Zero();
    }
    normal_force = kn * k.overlap;
    rotate_into_plane(shear, k.normal, k.mean_spin_dt);
    const Vec3 vs = k.velocity - k.velocity.dot(k.normal) * k.normal;
    shear -= ks * dt * vs;
    const double limit = friction * normal_force;
    const double s2 = shear.squaredNorm();
    if (s2 > limit * limit) shear *= limit / std::sqrt(s2);
    return normal_force * k.normal + shear;
  }

  double strain_energy(double overlap, const Vec3& shear) const {
    if (overlap <= 0.0) return 0.0;
    return 0.5 * kn * overlap * overlap + 0.5 * shear.squaredNorm() / ks;
  }
};

}  // namespace rockcut
