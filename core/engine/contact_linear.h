// Linear contact with Coulomb slip (PFC's linear model), brief section 2.
// A small value type in the style of HOOMD's evaluators: parameters in, one
// evaluate() that updates the shear history and returns the force on ball j.
#pragma once

#include <cmath>

#include "core/engine/pair_kinematics.h"

namespace rockcut {

struct LinearContact {
  double kn;        // contact normal stiffness (balls in series), N/m
  double ks;        // contact shear stiffness, N/m
  double friction;  // mu

  // Series combination of two per-ball stiffnesses.
  static double series(double ka, double kb) { return ka * kb / (ka + kb); }

  // `shear` is the stored shear force on j (history). Returns the force on j, and
  // sets `normal_force` (compression positive). Out of contact, the history resets.
  template <class V>
  [[gnu::always_inline]] V evaluate(const PairKinematicsOf<V>& k, double dt, V& shear,
                                    double& normal_force) const {
    const bool touching = k.overlap > 0.0;
    normal_force = touching ? kn * k.overlap : 0.0;
    V s = shear;
    rotate_into_plane(s, k.normal, k.mean_spin_dt);
    const V vs = k.velocity - dot(k.velocity, k.normal) * k.normal;
    s = s - (ks * dt) * vs;
    const double limit = friction * normal_force;
    const double s2 = dot(s, s);
    s = (s2 > limit * limit ? limit / std::sqrt(s2) : 1.0) * s;
    shear = select(touching, s, zero_vector<V>());
    return select(touching, V(normal_force * k.normal + shear), zero_vector<V>());
  }

  double strain_energy(double overlap, const Vec3& shear) const {
    if (overlap <= 0.0) return 0.0;
    return 0.5 * kn * overlap * overlap + 0.5 * shear.squaredNorm() / ks;
  }
};

}  // namespace rockcut
