// Parallel bond (brief section 2, Potyondy & Cundall 2004): failure at the exact
// tensile and shear loads, moment transfer in bending and twist, what is left after
// failure, the crack record, and the negative-draw rule of the strength draws.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "core/base/random.h"
#include "core/engine/contact_linear.h"
#include "core/engine/dimension.h"
#include "core/engine/parallel_bond.h"
#include "core/engine/simulation.h"
#include "core/rock/specimen_generation.h"
#include "tests/support.h"

namespace rockcut {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kEc = 4.0e9;   // contact modulus, Pa
constexpr double kEb = 16.0e9;  // bond modulus, Pa
constexpr double kBondKnKs = 4.0;
constexpr double kHuge = 1e30;  // a strength that never fails

SimulationParams clean_params() {
  SimulationParams p = testing_support::hand_check_params(kEc, 3.0, 0.5);
  p.bond_modulus = kEb;
  p.bond_kn_ks = kBondKnKs;
  return p;
}

using testing_support::prescribe;

// Bond cross-section area by hand: 3D pi Rb^2, 2D 2 Rb t (t = 1 m).
template <class Dim>
double area(double rb) {
  return Dim::kDim == 3 ? kPi * rb * rb : 2.0 * rb * 1.0;
}

// --- failure at the exact load ------------------------------------------------------

// Ball j (radius rj) is pulled away from ball i along n (mode Tension) or slid along a
// tangent (mode Shear) by u dt a step, u chosen so that the strength is reached half-way
// through step N + 1: kb * u dt (N + 0.5) = strength, with kb = kn_b (tension) or ks_b.
// The bond must hold for N steps with |F| = kb A u dt k and break at step N + 1.
template <class Dim>
void check_failure_at_exact_load(BondMode mode, const Vec3& n, const Vec3& t) {
  const double ri = 1.0e-3, rj = 1.5e-3, rb = 1.0e-3, gap = 1e-9;  // Rb = lambda min(Ri, Rj)
  const double sigma_c = 25e6, tau_c = 10e6;
  const int kN = 200;
  const double kn_b = kEb / (ri + rj);  // 6.4e12 Pa/m
  const double ks_b = kn_b / kBondKnKs;
  const double a = area<Dim>(rb);
  const bool tension = mode == BondMode::Tension;
  const Vec3 dir = tension ? n : t;
  const double kb = tension ? kn_b : ks_b;
  const double strength = tension ? sigma_c : tau_c;

  Simulation<Dim> sim(clean_params());
  const Vec3 xi(1e-3, 0, -2e-3);
  const Vec3 xj0 = xi + (ri + rj + gap) * n;
  sim.add_particle(xi, ri);
  sim.add_particle(xj0, rj);
  sim.add_bond(0, 1, rb, tension ? sigma_c : kHuge, tension ? kHuge : tau_c);
  sim.set_phase("pull");
  sim.step();  // at rest: sets dt, bond unloaded
  ASSERT_EQ(sim.bonds()[0].mode, BondMode::Intact);
  const double dt = sim.dt();
  const double u = strength / (kb * dt * (kN + 0.5));
  for (int k = 1; k <= kN + 1; ++k) {
    const double t_before = sim.time();
    const Vec3 xj = xj0 + u * dt * k * dir;
    prescribe(sim, 0, xi, Vec3::Zero());
    prescribe(sim, 1, xj, u * dir);
    sim.step();
    const BondedPair& b = sim.bonds()[0];
    if (k <= kN) {
      ASSERT_EQ(b.mode, BondMode::Intact) << "broke early, step " << k;
      // Force on j pulls it back: -kb A u dt k along dir.
      // (In shear the contact plane turns by s/d < 1.3e-3 rad and the bond stretches by
      // s^2 / 2d: second-order effects, hence the looser bound on the whole vector.)
      const Vec3 expected = -kb * a * u * dt * k * dir;
      const Vec3 f = sim.particles().force[1];
      ASSERT_NEAR(f.dot(dir), expected.dot(dir), 1e-5 * expected.norm()) << "step " << k;
      ASSERT_LT((f - expected).norm(), (tension ? 1e-9 : 1e-2) * expected.norm()) << "step " << k;
      ASSERT_TRUE(sim.cracks().empty());
      continue;
    }
    // Step N + 1: the stress kb u dt (N + 1) crossed the strength within this increment.
    EXPECT_LT(kb * u * dt * kN, strength);
    EXPECT_GE(kb * u * dt * (kN + 1), strength);
    EXPECT_EQ(b.mode, mode);
    // Broken in this step: the bond transmits nothing, and the balls do not touch.
    EXPECT_EQ(sim.particles().force[1], Vec3::Zero());
    EXPECT_EQ(sim.intact_bonds(), 0u);
    EXPECT_EQ(sim.cracks_of(mode), 1u);
    ASSERT_EQ(sim.cracks().size(), 1u);
    const Crack& c = sim.cracks()[0];
    EXPECT_EQ(c.mode, mode);
    EXPECT_EQ(sim.phases().at(static_cast<std::size_t>(c.phase)), "pull");
    EXPECT_DOUBLE_EQ(c.radius, rb);
    EXPECT_EQ(c.i, 0u);
    EXPECT_EQ(c.j, 1u);
    EXPECT_GE(c.time, t_before - 1e-3 * dt);
    EXPECT_LE(c.time, t_before + dt * (1 + 1e-3));
    // Contact point: on the line of centres, in the middle of the gap between surfaces.
    const Vec3 pi = sim.particles().x[0], pj = sim.particles().x[1];
    const double dist = (pj - pi).norm();
    const Vec3 expected_point = pi + (ri + 0.5 * (dist - ri - rj)) * (pj - pi) / dist;
    EXPECT_LT((c.position - expected_point).norm(), 1e-12);
  }
}

// Line of centres n and shear direction t (t.n = 0): along the axes, and oblique.
TEST(Bonds, TensileFailureAtExactLoad3D) {
  check_failure_at_exact_load<Space3D>(BondMode::Tension, Vec3::UnitX(), Vec3::UnitY());
}
TEST(Bonds, TensileFailureAtExactLoad3DOblique) {
  check_failure_at_exact_load<Space3D>(BondMode::Tension, Vec3(2, -1, 2).normalized(),
                                       Vec3(1, 2, 0).normalized());
}
TEST(Bonds, TensileFailureAtExactLoad2D) {
  check_failure_at_exact_load<Plane2D>(BondMode::Tension, Vec3(0.8, 0, 0.6), Vec3(-0.6, 0, 0.8));
}
TEST(Bonds, ShearFailureAtExactLoad3D) {
  check_failure_at_exact_load<Space3D>(BondMode::Shear, Vec3::UnitX(), Vec3::UnitY());
}
TEST(Bonds, ShearFailureAtExactLoad3DOblique) {
  check_failure_at_exact_load<Space3D>(BondMode::Shear, Vec3(2, -1, 2).normalized(),
                                       Vec3(1, 2, 0).normalized());
}
TEST(Bonds, ShearFailureAtExactLoad2D) {
  check_failure_at_exact_load<Plane2D>(BondMode::Shear, Vec3(0.8, 0, 0.6), Vec3(-0.6, 0, 0.8));
}

TEST(Bonds, EvaluatorBreaksInTensionAtSigmaCTimesArea) {
  // Drive the evaluator directly: separating normal velocity u, Fn_b = -kn_b A u dt k.
  // kn_b = 16e9 / 2e-3 = 8e12 Pa/m, A = pi (1e-3)^2; sigma = kn_b u dt k reaches
  // sigma_c = 25 MPa half-way through increment 51.
  const double r = 1e-3, rb = 1e-3, dt = 1e-7, sigma_c = 25e6;
  const ParallelBond law = ParallelBond::make<Space3D>(kEb, kBondKnKs, rb, r, r);
  const double kn_b = 8e12, a = kPi * rb * rb;
  EXPECT_NEAR(law.kn_area, kn_b * a, 1e-6 * kn_b * a);
  EXPECT_NEAR(law.ks_area, kn_b / kBondKnKs * a, 1e-6 * kn_b * a);
  EXPECT_NEAR(law.kn_inertia, kn_b * kPi * std::pow(rb, 4) / 4, 1e-6 * law.kn_inertia);
  EXPECT_NEAR(law.ks_polar, kn_b / kBondKnKs * kPi * std::pow(rb, 4) / 2, 1e-6 * law.ks_polar);
  const double u = sigma_c / (kn_b * dt * 50.5);
  const PairKinematics k = pair_kinematics(Vec3::Zero(), Vec3(2 * r, 0, 0), r, r, Vec3::Zero(),
                                           Vec3(u, 0, 0), Vec3::Zero(), Vec3::Zero(), dt);
  BondState st;
  Vec3 m;
  for (int step = 1; step <= 51; ++step) {
    const Vec3 f = law.evaluate(k, dt, st, m);
    EXPECT_NEAR(st.normal_force, -kn_b * a * u * dt * step, 1e-9 * sigma_c * a);
    EXPECT_NEAR(f.x(), st.normal_force, 1e-9 * sigma_c * a);  // pulls j back towards i
    EXPECT_NEAR(law.max_tensile_stress(st), kn_b * u * dt * step, 1e-9 * sigma_c);
    EXPECT_EQ(law.failure(st, sigma_c, kHuge), step <= 50 ? BondMode::Intact : BondMode::Tension)
        << "increment " << step;
  }
}

TEST(Bonds, PeripheralStressCombinesForceAndMoment) {
  // sigma_max = -Fn/A + |Ms| Rb / I ; tau_max = |Fs|/A + |Mn| Rb / J (3D).
  const double rb = 0.5e-3, sigma_c = 20e6, tau_c = 30e6;
  const ParallelBond law = ParallelBond::make<Space3D>(kEb, kBondKnKs, rb, 1e-3, 1e-3);
  const double a = kPi * rb * rb, inertia = kPi * std::pow(rb, 4) / 4,
               polar = kPi * std::pow(rb, 4) / 2;
  BondState st;
  // Tension 0.5 sigma_c plus bending 0.49 sigma_c: holds; bending 0.51 sigma_c: breaks.
  st.normal_force = -0.5 * sigma_c * a;
  st.bending = Vec3(0, 0.6, 0.8) * (0.49 * sigma_c * inertia / rb);
  EXPECT_NEAR(law.max_tensile_stress(st), 0.99 * sigma_c, 1e-9 * sigma_c);
  EXPECT_EQ(law.failure(st, sigma_c, tau_c), BondMode::Intact);
  st.bending *= 0.51 / 0.49;
  EXPECT_EQ(law.failure(st, sigma_c, tau_c), BondMode::Tension);
  // Compression (Fn > 0) offsets bending: Fn = +sigma_c A with bending 1.9 sigma_c gives
  // sigma_max = 0.9 sigma_c: intact.
  st.normal_force = sigma_c * a;
  st.bending = Vec3(0, 1, 0) * (1.9 * sigma_c * inertia / rb);
  EXPECT_NEAR(law.max_tensile_stress(st), 0.9 * sigma_c, 1e-9 * sigma_c);
  EXPECT_EQ(law.failure(st, sigma_c, tau_c), BondMode::Intact);
  // A compressed bond with no moment never fails in tension, even with sigma_c = 0.
  st.bending.setZero();
  EXPECT_EQ(law.failure(st, 1e-3, tau_c), BondMode::Intact);
  // Shear 0.7 tau_c plus twist 0.29 tau_c holds; twist 0.31 tau_c breaks.
  st = BondState{};
  st.shear_force = Vec3(0, 0, 0.7 * tau_c * a);
  st.twist = -0.29 * tau_c * polar / rb;
  EXPECT_NEAR(law.max_shear_stress(st), 0.99 * tau_c, 1e-9 * tau_c);
  EXPECT_EQ(law.failure(st, sigma_c, tau_c), BondMode::Intact);
  st.twist = -0.31 * tau_c * polar / rb;
  EXPECT_EQ(law.failure(st, sigma_c, tau_c), BondMode::Shear);
}

// --- moment transfer ----------------------------------------------------------------

// Equal balls spinning in opposite senses: no slip at the contact point
// (w x n (arm_j - arm_i) = 0), mean spin 0, relative rotation 2 w dt a step.
template <class Dim>
std::unique_ptr<Simulation<Dim>> spin_pair(const Vec3& n, const Vec3& spin_axis, double theta_total,
                                           int steps) {
  const double r = 1e-3;
  auto sim = std::make_unique<Simulation<Dim>>(clean_params());
  const Vec3 xi = Vec3::Zero(), xj = (2 * r + 1e-9) * n;
  sim->add_particle(xi, r);
  sim->add_particle(xj, r);
  sim->add_bond(0, 1, r, kHuge, kHuge);
  sim->step();
  const double dt = sim->dt();
  const double w = theta_total / (2.0 * dt * steps);
  for (int k = 0; k < steps; ++k) {
    prescribe(*sim, 0, xi, Vec3::Zero(), -w * spin_axis);
    prescribe(*sim, 1, xj, Vec3::Zero(), w * spin_axis);
    sim->step();
  }
  return sim;
}

TEST(Bonds, AStateCarriedInTheKernelsLanesSurvivesABondAddedMidRun) {
  // The bending of a spun pair (kept in the kernel's lanes between steps) is what the
  // pair reports, and a bond added to two other balls half-way leaves it as it is.
  const Vec3 n = Vec3(1, 1, 0).normalized(), axis = Vec3(0, 0, 1);
  const auto reference = spin_pair<Space3D>(n, axis, 1e-4, 100);
  const Vec3 expected = reference->bonds()[0].state.bending;
  ASSERT_GT(expected.norm(), 0.0);
  const double r = 1e-3;
  auto sim = std::make_unique<Simulation<Space3D>>(clean_params());
  const Vec3 xi = Vec3::Zero(), xj = (2 * r + 1e-9) * n;
  sim->add_particle(xi, r);
  sim->add_particle(xj, r);
  sim->add_particle(Vec3(0, 0, 10e-3), r);
  sim->add_particle(Vec3(2 * r + 1e-9, 0, 10e-3), r);
  sim->add_bond(0, 1, r, kHuge, kHuge);
  sim->step();
  const double dt = reference->dt();
  ASSERT_EQ(sim->dt(), dt);
  const double w = 1e-4 / (2.0 * dt * 100);
  for (int k = 0; k < 100; ++k) {
    if (k == 50) sim->add_bond(2, 3, r, kHuge, kHuge);
    prescribe(*sim, 0, xi, Vec3::Zero(), -w * axis);
    prescribe(*sim, 1, xj, Vec3::Zero(), w * axis);
    sim->step();
  }
  EXPECT_EQ(sim->bonds()[0].state.bending, expected);
  EXPECT_EQ(sim->bonds()[1].state.bending, Vec3::Zero());
}

TEST(Bonds, BendingMomentIsKnTimesInertiaTimesRotation3D) {
  // Relative rotation theta = 1e-4 rad about b perpendicular to n:
  // Ms on j = -kn_b I theta b, kn_b = 16e9 / 2e-3 = 8e12 Pa/m, I = pi Rb^4 / 4.
  const double theta = 1e-4, rb = 1e-3;
  const Vec3 n = Vec3(1, 1, 0).normalized(), b = Vec3(0, 0, 1);
  const auto sim = spin_pair<Space3D>(n, b, theta, 100);
  const double ms = 8e12 * kPi * std::pow(rb, 4) / 4 * theta;  // 6.28e-4 N m
  const Vec3 expected = -ms * b;
  const BondedPair& bond = sim->bonds()[0];
  EXPECT_EQ(bond.mode, BondMode::Intact);
  EXPECT_LT((bond.state.bending - expected).norm(), 1e-9 * ms);
  EXPECT_NEAR(bond.state.twist, 0.0, 1e-12 * ms);
  EXPECT_LT(bond.state.shear_force.norm(), 1e-6 * ms / rb);
  EXPECT_LT((sim->particles().moment[1] - expected).norm(), 1e-6 * ms);
  EXPECT_LT((sim->particles().moment[0] + expected).norm(), 1e-6 * ms);
  EXPECT_LT(sim->particles().force[1].norm(), 1e-6 * ms / rb);
}

// Relative twist theta = 1e-4 rad about n: Mn on j = -ks_b J theta n,
// ks_b = 8e12 / 4 = 2e12 Pa/m, J = pi Rb^4 / 2.
void check_twist(const Vec3& n) {
  const double theta = 1e-4, rb = 1e-3;
  const auto sim = spin_pair<Space3D>(n, n, theta, 100);
  const double mn = 2e12 * kPi * std::pow(rb, 4) / 2 * theta;  // 3.14e-4 N m
  const BondedPair& bond = sim->bonds()[0];
  EXPECT_NEAR(bond.state.twist, -mn, 1e-9 * mn);
  EXPECT_LT(bond.state.bending.norm(), 1e-9 * mn);
  EXPECT_LT((sim->particles().moment[1] + mn * n).norm(), 1e-6 * mn);
  EXPECT_LT((sim->particles().moment[0] - mn * n).norm(), 1e-6 * mn);
  // The twist counts in the shear stress: tau = |Mn| Rb / J = ks_b Rb theta = 2e5 Pa.
  const ParallelBond law = ParallelBond::make<Space3D>(kEb, kBondKnKs, rb, 1e-3, 1e-3);
  EXPECT_NEAR(law.max_shear_stress(bond.state), 2e12 * rb * theta, 1e-6 * 2e12 * rb * theta);
}

TEST(Bonds, TwistMomentIsKsTimesPolarTimesRotation3D) { check_twist(Vec3::UnitZ()); }
TEST(Bonds, TwistMomentIsKsTimesPolarTimesRotation3DOblique) {
  check_twist(Vec3(1, -2, 2).normalized());
}

TEST(Bonds, BendingMomentIsKnTimesInertiaTimesRotation2D) {
  // 2D: spin about y only; I = (2/3) t Rb^3, Ms = kn_b I theta.
  const double theta = 1e-4, rb = 1e-3;
  const Vec3 n = Vec3(0.6, 0, 0.8);
  const auto sim = spin_pair<Plane2D>(n, Vec3::UnitY(), theta, 100);
  const double ms = 8e12 * (2.0 / 3.0) * std::pow(rb, 3) * theta;  // 533 N m (per metre)
  const Vec3 expected = -ms * Vec3::UnitY();
  EXPECT_LT((sim->bonds()[0].state.bending - expected).norm(), 1e-9 * ms);
  EXPECT_LT((sim->particles().moment[1] - expected).norm(), 1e-6 * ms);
  EXPECT_LT((sim->particles().moment[0] + expected).norm(), 1e-6 * ms);
}

TEST(Bonds, PlaneBondHasNoTwist) {
  // 2D: A = 2 Rb t, I = (2/3) t Rb^3, no twist stiffness and no twist term in tau.
  const double rb = 0.8e-3, kn_b = kEb / 2e-3;
  const ParallelBond law = ParallelBond::make<Plane2D>(kEb, kBondKnKs, rb, 1e-3, 1e-3);
  EXPECT_NEAR(law.area, 2 * rb, 1e-18);
  EXPECT_NEAR(law.kn_area, kn_b * 2 * rb, 1e-6 * kn_b * rb);
  EXPECT_NEAR(law.kn_inertia, kn_b * 2.0 / 3.0 * std::pow(rb, 3), 1e-6 * law.kn_inertia);
  EXPECT_NEAR(law.radius_over_inertia, rb / (2.0 / 3.0 * std::pow(rb, 3)), 1e-6 / (rb * rb));
  EXPECT_EQ(law.ks_polar, 0.0);
  EXPECT_EQ(law.radius_over_polar, 0.0);
  // A (hypothetical) spin about n leaves the twist at zero.
  const double dt = 1e-7;
  const PairKinematics k = pair_kinematics(Vec3::Zero(), Vec3(2e-3, 0, 0), 1e-3, 1e-3, Vec3::Zero(),
                                           Vec3::Zero(), Vec3::Zero(), Vec3(10, 0, 0), dt);
  BondState st;
  Vec3 m;
  for (int s = 0; s < 10; ++s) law.evaluate(k, dt, st, m);
  EXPECT_EQ(st.twist, 0.0);
  EXPECT_EQ(m.dot(Vec3::UnitX()), 0.0);
  st.twist = 1e9;  // even a stray twist value does not count in 2D
  EXPECT_NEAR(law.max_shear_stress(st), st.shear_force.norm() / law.area, 1e-9);
}

// The engine keeps each bond's stiffnesses beside it; a radius changed once the bond
// exists (as the radius expansion does) must reach them: kn_b = Eb / (Ri + Rj).
TEST(Bonds, StiffnessFollowsARadiusChangedAfterBonding) {
  const double ri = 1.0e-3, rj = 1.5e-3, rj2 = 0.5e-3, rb = 0.5e-3, gap = 1e-9;
  Simulation<Space3D> sim(clean_params());
  const Vec3 xi = Vec3::Zero(), n = Vec3::UnitX();
  sim.add_particle(xi, ri);
  sim.add_particle(xi + (ri + rj + gap) * n, rj);
  sim.add_bond(0, 1, rb, kHuge, kHuge);
  sim.step();  // bond laws built for rj
  sim.set_radius(1, rj2);
  const Vec3 xj0 = xi + (ri + rj2 + gap) * n;
  prescribe(sim, 0, xi, Vec3::Zero());
  prescribe(sim, 1, xj0, Vec3::Zero());
  sim.step();             // the radius change takes effect, no motion yet
  const double u = 1e-3;  // m/s, pulling j away
  prescribe(sim, 0, xi, Vec3::Zero());
  prescribe(sim, 1, xj0 + u * sim.dt() * n, u * n);
  sim.step();
  const double expected = -kEb / (ri + rj2) * kPi * rb * rb * u * sim.dt();
  EXPECT_NEAR(sim.particles().force[1].dot(n), expected, 1e-9 * std::abs(expected));
  EXPECT_GT(std::abs(expected + kEb / (ri + rj) * kPi * rb * rb * u * sim.dt()),
            0.1 * std::abs(expected));
}

// dt = 0.8 min(sqrt(m / kt), sqrt(I / kr)) for one bonded pair of equal balls, by hand:
// kt = kn + kn_b A (each pair's stiffest direction, the normal); kr = (ks + ks_b A) R^2
// plus the larger of the bending kn_b I and twist ks_b J stiffnesses, which act about
// different axes and never add up on one.
TEST(Bonds, TimestepTakesEachPairsStiffestDirection) {
  const double r = 1e-3;
  Simulation<Space3D> sim(clean_params());
  sim.add_particle(Vec3::Zero(), r);
  sim.add_particle(Vec3(2 * r, 0, 0), r);
  sim.add_bond(0, 1, r, kHuge, kHuge);
  sim.step();
  const double kn = 4 * kEc * r * r / (2 * r), ks = kn / 3.0;
  const double kn_b = kEb / (2 * r), ks_b = kn_b / kBondKnKs;
  const double a = kPi * r * r, inertia = kPi * std::pow(r, 4) / 4, polar = 2 * inertia;
  const double kt = kn + kn_b * a;
  const double kr = (ks + ks_b * a) * r * r + std::max(kn_b * inertia, ks_b * polar);
  const double m = sim.particles().mass[0], ball_inertia = 0.4 * m * r * r;
  const double expected = 0.8 * std::min(std::sqrt(m / kt), std::sqrt(ball_inertia / kr));
  EXPECT_NEAR(sim.dt(), expected, 1e-12 * expected);
  // Here the rotation is the tighter bound, so summing bending and twist would show.
  EXPECT_LT(std::sqrt(ball_inertia / kr), std::sqrt(m / kt));
}

// --- after failure ------------------------------------------------------------------

void check_broken_bond_leaves_only_the_contact(const Vec3& n) {
  // Bonded balls 2 um into each other, weak bond (sigma_c = 0.1 MPa). Pull j apart by
  // 4e-8 m a step: the bond takes kn_b A 4e-8 = 8e12 pi 1e-6 4e-8 = 1.0 N of tension at
  // once, sigma = 0.32 MPa > sigma_c, so it breaks in the first pulling step. From then on
  // the force on j is the contact's alone, Kn overlap along n (Kn = 2 Ec R = 8e6 N/m),
  // until the balls part at step 50; then nothing, also on the way back (a contact never
  // pulls and a new contact never bonds), and Kn overlap again once they touch.
  const double r = 1e-3, overlap0 = 2e-6, kn = 8e6, step_len = 4e-8;
  Simulation<Space3D> sim(clean_params());
  sim.add_particle(Vec3::Zero(), r);
  sim.add_particle((2 * r - overlap0) * n, r);
  sim.add_bond(0, 1, r, 1e5, kHuge);
  sim.step();
  // At installation the bond is unloaded; the contact pushes with Kn overlap.
  EXPECT_LT((sim.particles().force[1] - kn * overlap0 * n).norm(), 1e-9 * kn * overlap0);
  EXPECT_EQ(sim.bonds()[0].mode, BondMode::Intact);
  const double dt = sim.dt();
  auto go = [&](int k, double dir) {
    const Vec3 xj = (2 * r - overlap0 + step_len * k) * n;
    prescribe(sim, 0, Vec3::Zero(), Vec3::Zero());
    prescribe(sim, 1, xj, dir * step_len / dt * n);
    sim.step();
    const Vec3 f = sim.particles().force[1];
    const double overlap = 2 * r - xj.norm();
    EXPECT_EQ(sim.bonds()[0].mode, BondMode::Tension) << "step " << k;
    EXPECT_GE(f.dot(n), 0.0) << "tension after failure, step " << k;
    if (overlap > 1e-12) {
      EXPECT_LT((f - kn * overlap * n).norm(), 1e-9 * kn * overlap0) << "step " << k;
    } else if (overlap < -1e-12) {
      EXPECT_EQ(f, Vec3::Zero()) << "step " << k;
    }
  };
  for (int k = 1; k <= 70; ++k) go(k, 1.0);   // apart
  for (int k = 70; k >= 0; --k) go(k, -1.0);  // back together
  EXPECT_EQ(sim.cracks().size(), 1u);
  EXPECT_EQ(sim.intact_bonds(), 0u);
  EXPECT_EQ(sim.bonds()[0].state.normal_force, 0.0);
}

TEST(Bonds, BrokenBondLeavesOnlyTheContact) {
  check_broken_bond_leaves_only_the_contact(Vec3::UnitY());
}
TEST(Bonds, BrokenBondLeavesOnlyTheContactOblique) {
  check_broken_bond_leaves_only_the_contact(Vec3(-1, 2, 2).normalized());
}

TEST(Bonds, ABrokenPairThatPartsLeavesTheLanesAndComesBackToTouch) {
  // The pair above, broken, then j set down 5 mm away: after the rebuild that follows,
  // the step no longer evaluates it (a gap of 5 mm against a reach of 2 r plus two half
  // skins, 2.25 mm). Brought back 40 um a step, it feels nothing until the balls touch,
  // then the contact's Kn overlap (Kn = 8e6 N/m) from its first step in contact.
  const double r = 1e-3, kn = 8e6, step_len = 4e-5;
  const Vec3 n = Vec3(2, -1, 2).normalized();
  Simulation<Space3D> sim(clean_params());
  sim.add_particle(Vec3::Zero(), r);
  sim.add_particle(2 * r * n, r);
  sim.add_bond(0, 1, r, 1e5, kHuge);
  // An intact pair far off, so that the lanes are never empty.
  sim.add_particle(Vec3(0.05, 0, 0), r);
  sim.add_particle(Vec3(0.05 + 2 * r, 0, 0), r);
  sim.add_bond(2, 3, r, kHuge, kHuge);
  sim.step();
  const double dt = sim.dt();
  prescribe(sim, 1, (2 * r + 1e-6) * n, 1e-6 / dt * n);  // the bond's incremental law reads v
  sim.step();
  ASSERT_EQ(sim.intact_bonds(), 1u);
  const double far = 2 * r + 5.02e-3;  // half a step off touching exactly
  for (int k = 0; k < 3; ++k) {
    prescribe(sim, 0, Vec3::Zero(), Vec3::Zero());
    prescribe(sim, 1, far * n, Vec3::Zero());
    sim.step();
  }
  EXPECT_EQ(sim.bonds_in_lanes(), 1u);
  int touched = 0;
  for (int k = 1; k <= 128; ++k) {
    const double d = far - step_len * k;
    prescribe(sim, 0, Vec3::Zero(), Vec3::Zero());
    prescribe(sim, 1, d * n, -step_len / dt * n);
    sim.step();
    const Vec3 f = sim.particles().force[1];
    const double overlap = 2 * r - d;
    if (overlap > 0.0) {
      ++touched;
      EXPECT_LT((f - kn * overlap * n).norm(), 1e-9 * kn * overlap) << "d = " << d;
    } else {
      EXPECT_EQ(f, Vec3::Zero()) << "d = " << d;
    }
  }
  EXPECT_EQ(touched, 3);
  EXPECT_EQ(sim.bonds_in_lanes(), 2u);
  EXPECT_EQ(sim.cracks().size(), 1u);
}

TEST(Bonds, CrackRecordsPhaseTimeAndContactPoint) {
  // Two bonds in two phases: the crack of each names its own phase.
  const double r = 1e-3;
  Simulation<Space3D> sim(clean_params());
  sim.add_particle(Vec3::Zero(), r);
  sim.add_particle(Vec3(2 * r, 0, 0), r);
  sim.add_particle(Vec3(0, 0.01, 0), r);
  sim.add_particle(Vec3(0, 0.01 + 2 * r, 0), r);
  sim.add_bond(0, 1, r, 1e3, kHuge);
  sim.add_bond(2, 3, r, 1e3, kHuge);
  sim.set_phase("seating");
  sim.step();
  const double dt = sim.dt();
  // Separate pair (0, 1) by 1e-9 m: sigma = 8e12 * 1e-9 = 8e3 Pa > 1e3 Pa.
  prescribe(sim, 1, Vec3(2 * r + 1e-9, 0, 0), Vec3(1e-9 / dt, 0, 0));
  const double t1 = sim.time();
  sim.step();
  ASSERT_EQ(sim.cracks().size(), 1u);
  sim.set_phase("cutting");
  sim.run(3);
  prescribe(sim, 3, sim.particles().x[3] + Vec3(0, 1e-9, 0), Vec3(0, 1e-9 / dt, 0));
  const double t2 = sim.time();
  sim.step();
  ASSERT_EQ(sim.cracks().size(), 2u);
  const Crack& a = sim.cracks()[0];
  const Crack& b = sim.cracks()[1];
  EXPECT_EQ(sim.phases().at(static_cast<std::size_t>(a.phase)), "seating");
  EXPECT_EQ(sim.phases().at(static_cast<std::size_t>(b.phase)), "cutting");
  EXPECT_EQ(a.mode, BondMode::Tension);
  EXPECT_EQ(b.i, 2u);
  EXPECT_EQ(b.j, 3u);
  EXPECT_NEAR(a.time, t1, 1.01 * dt);
  EXPECT_NEAR(b.time, t2, 1.01 * dt);
  EXPECT_GT(b.time, a.time);
  // Contact points where the balls meet, to within the tiny separations.
  EXPECT_LT((a.position - Vec3(r, 0, 0)).norm(), 1e-8);
  EXPECT_LT((b.position - Vec3(0, 0.01 + r, 0)).norm(), 1e-8);
  EXPECT_DOUBLE_EQ(a.radius, r);
}

// --- strength draws -------------------------------------------------------------------

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

TEST(Bonds, ResampledDrawsAreNeverNegative) {
  // 3D sigma_c = 25 +- 70 MPa. Resampling gives the normal truncated at 0, mean
  // mu + s phi(a) / (1 - Phi(a)), a = -mu/s = -0.357: 25 + 70 * 0.3742 / 0.6395 = 66 MPa
  // (the brief's "about 66 MPa").
  const double mean = 25e6, sd = 70e6;
  Rng rng(12345);
  double sum = 0.0, low = kHuge;
  constexpr int kDraws = 20000;
  for (int k = 0; k < kDraws; ++k) {
    const double v = draw_strength(rng, mean, sd, /*resample_negative=*/true);
    ASSERT_GE(v, 0.0);
    sum += v;
    low = std::min(low, v);
  }
  const double a = -mean / sd;
  const double phi = std::exp(-0.5 * a * a) / std::sqrt(2 * kPi);
  const double truncated_mean = mean + sd * phi / (1.0 - normal_cdf(a));
  EXPECT_NEAR(truncated_mean, 66e6, 0.5e6);
  EXPECT_NEAR(sum / kDraws, truncated_mean, 0.02 * truncated_mean);
  EXPECT_GT(low, 0.0);
}

TEST(Bonds, ClampedDrawsAreZeroAtTheNormalRate) {
  // Clamping: P(zero) = Phi(-mean/std) = Phi(-0.357) = 0.3605 (36 %, brief section 2).
  const double mean = 25e6, sd = 70e6;
  Rng rng(777);
  constexpr int kDraws = 20000;
  int zeros = 0;
  double positive_sum = 0.0;
  for (int k = 0; k < kDraws; ++k) {
    const double v = draw_strength(rng, mean, sd, /*resample_negative=*/false);
    ASSERT_GE(v, 0.0);
    if (v == 0.0) {
      ++zeros;
    } else {
      positive_sum += v;
    }
  }
  const double p = normal_cdf(-mean / sd);
  EXPECT_NEAR(p, 0.3605, 1e-3);
  EXPECT_NEAR(static_cast<double>(zeros) / kDraws, p, 0.02 * p);
  // Clamping does not move the positive draws: their mean is the truncated mean.
  const double a = -mean / sd;
  const double phi = std::exp(-0.5 * a * a) / std::sqrt(2 * kPi);
  const double truncated_mean = mean + sd * phi / (1.0 - p);
  EXPECT_NEAR(positive_sum / (kDraws - zeros), truncated_mean, 0.02 * truncated_mean);
}

TEST(Bonds, DrawWithoutScatterIsTheMean) {
  Rng rng(1);
  EXPECT_EQ(draw_strength(rng, 50e6, 0.0, true), 50e6);
  // 2D sigma_c = 50 +- 35 MPa: 7.7 % negative; resampling still never gives a negative.
  for (int k = 0; k < 5000; ++k) ASSERT_GE(draw_strength(rng, 50e6, 35e6, true), 0.0);
}

// The "compacted" rule of the confinement: a grain without an intact bond joins through
// its contacts only when it touches enough grains. Eight unbonded balls on the corners of
// a cube (spacing 1.9 r: each touches its 3 edge neighbours, no diagonal), ball 8 touching
// corner 0 from outside (so corner 0 touches 4), ball 9 bonded to ball 8 across a gap.
TEST(Bonds, LooseDebrisJoinsNothingWhenCompactionIsAsked) {
  const double r = 1e-3, a = 1.9 * r;
  SimulationParams params = testing_support::hand_check_params(kEc, 3.0, 0.5);
  params.skin = r;  // the pair lists reach the face diagonals (a gap of 0.687 r)
  Simulation<Space3D> sim(params);
  for (int k = 0; k < 8; ++k)
    sim.add_particle(Vec3(a * (k & 1), a * ((k >> 1) & 1), a * (k >> 2)), r);
  sim.add_particle(Vec3(-a, 0, 0), r);                // 8: touches corner 0 only
  sim.add_particle(Vec3(-2 * a - 0.3 * r, 0, 0), r);  // 9: no contact with 8, bonded to it
  sim.step();
  std::vector<std::uint32_t> at(10);  // storage index of each ball as added
  for (std::uint32_t k = 0; k < 10; ++k) at[sim.particles().id[k]] = k;
  auto count = [](const std::vector<std::uint32_t>& f) {
    return std::set<std::uint32_t>(f.begin(), f.end()).size();
  };
  // No rule: 0-8 are one fragment, 9 (not touching, not yet bonded) is alone.
  EXPECT_EQ(count(sim.fragments()), 2u);
  // 3 contacts needed: the cube holds, ball 8 (one contact) is loose, and so is 9.
  const auto f3 = sim.fragments(false, 3);
  EXPECT_EQ(count(f3), 3u);
  for (int k = 1; k < 8; ++k) EXPECT_EQ(f3[at[k]], f3[at[0]]);
  EXPECT_NE(f3[at[8]], f3[at[0]]);
  // 4 contacts: only corner 0 touches 4 grains, and all its neighbours are loose.
  EXPECT_EQ(count(sim.fragments(false, 4)), 10u);
  // Neighbours within a gap of 0.8 r count too: the face diagonals (1.9 sqrt(2) r apart,
  // a gap of 0.687 r) give every corner 6, so the cube holds together through its edges;
  // ball 8 counts 4 (corner 0, corners 2 and 4 across 0.687 r, ball 9 across 0.2 r) and
  // joins through its contact with 0; 9 (one neighbour) stays loose.
  const auto g = sim.fragments(false, 4, 0.8 * r);
  EXPECT_EQ(count(g), 2u);
  for (int k = 1; k < 9; ++k) EXPECT_EQ(g[at[k]], g[at[0]]);
  EXPECT_NE(g[at[9]], g[at[0]]);
  // A gap short of the diagonals changes nothing.
  EXPECT_EQ(count(sim.fragments(false, 4, 0.6 * r)), 10u);

  // A grain held by an intact bond is never loose: 8, bonded to 9, joins the cube again.
  Simulation<Space3D> held(testing_support::hand_check_params(kEc, 3.0, 0.5));
  for (int k = 0; k < 8; ++k)
    held.add_particle(Vec3(a * (k & 1), a * ((k >> 1) & 1), a * (k >> 2)), r);
  held.add_particle(Vec3(-a, 0, 0), r);
  held.add_particle(Vec3(-2 * a - 0.3 * r, 0, 0), r);
  held.add_bond(8, 9, r, 1e30, 1e30);
  held.step();
  ASSERT_EQ(held.intact_bonds(), 1u);
  EXPECT_EQ(count(held.fragments(false, 3)), 1u);
}

TEST(Bonds, FragmentsAreJoinedByIntactBondsAndTouchingBalls) {
  // 0-1 bonded across a 1 um gap, 2-3 overlapping without a bond, 4 alone, 5-6 bonded
  // across a gap by a bond without tensile strength, which breaks in the first step:
  // fragments {0, 1} {2, 3} {4} {5} {6}, each labelled by its smallest index.
  Simulation<Space3D> sim(testing_support::hand_check_params(kEc, 3.0, 0.5));
  const double r = 1e-3;
  for (int k = 0; k < 7; ++k) sim.add_particle(Vec3(10e-3 * k, 0, 0), r);
  auto& x = sim.particles().x;
  x[1] = x[0] + Vec3(2 * r + 1e-6, 0, 0);
  x[3] = x[2] + Vec3(0, 0, 1.9 * r);
  x[6] = x[5] + Vec3(2 * r + 1e-6, 0, 0);
  sim.add_bond(0, 1, r, 1e30, 1e30);
  sim.add_bond(5, 6, r, 0.0, 1e30);
  sim.step();
  ASSERT_EQ(sim.intact_bonds(), 1u);
  std::vector<std::uint32_t> at(7);  // storage index of each ball as added
  for (std::uint32_t k = 0; k < 7; ++k) at[sim.particles().id[k]] = k;
  const auto f = sim.fragments();
  auto label = [&](int id) { return f[at[static_cast<std::size_t>(id)]]; };
  EXPECT_EQ(label(0), label(1));
  EXPECT_EQ(label(2), label(3));
  EXPECT_NE(label(5), label(6));
  EXPECT_EQ(std::set<std::uint32_t>(f.begin(), f.end()).size(), 5u);
  for (std::uint32_t k = 0; k < 7; ++k) {
    std::uint32_t smallest = k;
    for (std::uint32_t q = 0; q < 7; ++q)
      if (f[q] == f[k]) smallest = std::min(smallest, q);
    EXPECT_EQ(f[k], smallest);
  }
}

}  // namespace
}  // namespace rockcut
