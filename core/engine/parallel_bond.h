// Parallel bond (Potyondy & Cundall 2004), brief section 2: an elastic cement beam
// in parallel with the linear contact, carrying force and moment until its
// peripheral stress exceeds the drawn tensile or shear strength.
#pragma once

#include <cmath>

#include "core/engine/dimension.h"
#include "core/engine/pair_kinematics.h"

namespace rockcut {

enum class BondMode : unsigned char { Intact = 0, Tension = 1, Shear = 2 };

// Mutable state of one bond; forces and moments act on ball j (i gets the opposite).
template <class V>
struct BondStateOf {
  double normal_force = 0.0;         // Fn_b, compression positive
  V shear_force = zero_vector<V>();  // Fs_b
  double twist = 0.0;                // Mn_b about the normal
  V bending = zero_vector<V>();      // Ms_b, perpendicular to the normal
};
using BondState = BondStateOf<Vec3>;

struct ParallelBond {
  double kn_area;              // kn_b A, N/m
  double ks_area;              // ks_b A, N/m
  double kn_inertia;           // kn_b I, N m/rad (bending)
  double ks_polar;             // ks_b J, N m/rad (twist; 0 in 2D)
  double area;                 // A
  double radius_over_inertia;  // Rb / I
  double radius_over_polar;    // Rb / J (0 in 2D)

  template <class Dim>
  [[gnu::always_inline]] static ParallelBond make(double bond_modulus, double kn_ks, double rb,
                                                  double ri, double rj) {
    const BondSection s = Dim::bond_section(rb);
    const double kn = bond_modulus / (ri + rj);  // per unit area
    const double ks = kn / kn_ks;
    ParallelBond b;
    b.kn_area = kn * s.area;
    b.ks_area = ks * s.area;
    b.kn_inertia = kn * s.inertia;
    b.ks_polar = s.has_twist ? ks * s.polar : 0.0;
    b.area = s.area;
    b.radius_over_inertia = rb / s.inertia;
    b.radius_over_polar = s.has_twist ? rb / s.polar : 0.0;
    return b;
  }

  // Incremental update; returns the force on j and sets the pure moment on j.
  template <class V>
  [[gnu::always_inline]] V evaluate(const PairKinematicsOf<V>& k, double dt, BondStateOf<V>& st,
                                    V& moment_on_j) const {
    const V& n = k.normal;
    rotate_into_plane(st.shear_force, n, k.mean_spin_dt);
    rotate_into_plane(st.bending, n, k.mean_spin_dt);
    const double vn = dot(k.velocity, n);
    const V vs = k.velocity - vn * n;
    st.normal_force -= kn_area * vn * dt;  // approach (vn < 0) compresses the bond
    st.shear_force = st.shear_force - (ks_area * dt) * vs;
    const V dtheta = dt * k.spin;
    const double dtwist = dot(dtheta, n);
    st.twist -= ks_polar * dtwist;
    st.bending = st.bending - kn_inertia * V(dtheta - dtwist * n);
    moment_on_j = st.twist * n + st.bending;
    return st.normal_force * n + st.shear_force;
  }

  // Largest tensile and shear stresses on the bond periphery.
  double max_tensile_stress(const BondState& st) const {
    return -st.normal_force / area + st.bending.norm() * radius_over_inertia;
  }
  double max_shear_stress(const BondState& st) const {
    return st.shear_force.norm() / area + std::abs(st.twist) * radius_over_polar;
  }

  // Compares squares where it can: two square roots a bond a step add up.
  template <class V>
  [[gnu::always_inline]] bool breaks_in_tension(const BondStateOf<V>& st,
                                                double tensile_strength) const {
    const double tension_left = tensile_strength + st.normal_force / area;
    return tension_left <= 0.0 ||
           dot(st.bending, st.bending) * radius_over_inertia * radius_over_inertia >=
               tension_left * tension_left;
  }
  template <class V>
  [[gnu::always_inline]] bool breaks_in_shear(const BondStateOf<V>& st,
                                              double shear_strength) const {
    const double shear_left = shear_strength - std::abs(st.twist) * radius_over_polar;
    return shear_left <= 0.0 ||
           dot(st.shear_force, st.shear_force) >= shear_left * shear_left * area * area;
  }
  // Tension is tested first: a bond over both limits breaks in tension.
  template <class V>
  BondMode failure(const BondStateOf<V>& st, double tensile_strength, double shear_strength) const {
    if (breaks_in_tension(st, tensile_strength)) return BondMode::Tension;
    if (breaks_in_shear(st, shear_strength)) return BondMode::Shear;
    return BondMode::Intact;
  }

  double strain_energy(const BondState& st) const {
    double e = 0.5 * st.normal_force * st.normal_force / kn_area +
               0.5 * st.shear_force.squaredNorm() / ks_area +
               0.5 * st.bending.squaredNorm() / kn_inertia;
    if (ks_polar > 0.0) e += 0.5 * st.twist * st.twist / ks_polar;
    return e;
  }
};

}  // namespace rockcut
