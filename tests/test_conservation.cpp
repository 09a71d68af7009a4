// Conservation laws and numerical health of the undamped engine (brief section 2):
// energy, linear and angular momentum, timestep stability, thread-count determinism.
#include <gtest/gtest.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/base/random.h"
#include "core/engine/simulation.h"
#include "core/engine/specimen.h"
#include "core/rock/material.h"
#include "core/rock/specimen_generation.h"

namespace rockcut {
namespace {

constexpr double kHuge = 1e30;  // a bond strength that never fails

SimulationParams undamped_params(double safety) {
  SimulationParams p;  // defaults: Ec 4 GPa, Eb 16 GPa, kn/ks 3 and 4, mu 0.5
  p.local_damping = 0.0;
  p.timestep_safety = safety;
  p.threads = 1;
  p.domain_lo = Vec3::Constant(-0.05);
  p.domain_hi = Vec3::Constant(0.05);
  return p;
}

// Eight balls on the corners of a cube, the 12 edges bonded (strengths that never
// fail), with random translational and angular velocities. The balls are 20 nm apart
// (2e-5 R), far more than the ~1 nm amplitude of the motion: the linear contacts never
// engage, so no friction slip dissipates energy and the system is exactly the elastic
// bond network (a closing contact whose shear history is dropped on opening, or that
// slips, is not conservative, and is not what this test is about).
template <class Sim>
void build_bonded_cube(Sim& sim, std::uint64_t seed) {
  const double r = 1e-3, h = r + 1e-8;
  for (int k = 0; k < 8; ++k)
    sim.add_particle(Vec3((k & 1) ? h : -h, (k & 2) ? h : -h, (k & 4) ? h : -h), r);
  for (int a = 0; a < 8; ++a)
    for (int b = a + 1; b < 8; ++b) {
      const int diff = a ^ b;
      if (diff == 1 || diff == 2 || diff == 4) sim.add_bond(a, b, r, kHuge, kHuge);
    }
  Rng rng(seed);
  for (std::size_t k = 0; k < 8; ++k) {
    for (int c = 0; c < 3; ++c) {
      sim.particles().v[k][c] = 1e-3 * rng.uniform(-1.0, 1.0);  // m/s
      sim.particles().w[k][c] = 1.0 * rng.uniform(-1.0, 1.0);   // rad/s (w R ~ v)
    }
  }
}

Vec3 linear_momentum(const ParticleArrays& p) {
  Vec3 s = Vec3::Zero();
  for (std::size_t k = 0; k < p.size(); ++k) s += p.mass[k] * p.v[k];
  return s;
}

Vec3 angular_momentum(const ParticleArrays& p) {
  Vec3 s = Vec3::Zero();
  for (std::size_t k = 0; k < p.size(); ++k)
    s += p.mass[k] * p.x[k].cross(p.v[k]) + p.w[k] / p.inv_inertia[k];
  return s;
}

TEST(Conservation, EnergyOfUndampedBondedCluster) {
  // With no damping, no walls and no failures the cluster is a conservative system:
  // E_kin + E_strain must stay constant. Leapfrog is symplectic, so its energy error
  // does not drift but oscillates, with amplitude ~ (w dt)^2; besides, kinetic_energy()
  // uses the half-step velocities and strain_energy() the bond state of the last force
  // evaluation, which puts a further O(w dt) wobble on the sum. Safety 0.2 (a quarter of
  // the production step) keeps w_max dt ~ 0.3: the instantaneous sum then stays within
  // ~5 % of its mean (~20 % at safety 0.8), so that the 500-step averages (hundreds of
  // periods) at the two ends compare to far better than the 1 % asked.
  Simulation<Space3D> sim(undamped_params(0.2));
  build_bonded_cube(sim, 42);
  constexpr int kSteps = 10000, kWindow = 500;
  double e_start = 0.0, e_end = 0.0, e_max = 0.0;
  for (int s = 0; s < kSteps; ++s) {
    sim.step();
    const double e = sim.kinetic_energy() + sim.strain_energy();
    e_max = std::max(e_max, e);
    if (s < kWindow) e_start += e / kWindow;
    if (s >= kSteps - kWindow) e_end += e / kWindow;
  }
  ASSERT_GT(e_start, 0.0);
  EXPECT_LT(std::abs(e_end - e_start) / e_start, 0.01)
      << "start " << e_start << " J, end " << e_end << " J";
  EXPECT_LT(e_max, 1.1 * e_start);
  EXPECT_GT(sim.strain_energy(), 0.0);  // energy did go into the bonds
  EXPECT_EQ(sim.intact_bonds(), 12u);
}

// Local damping's energy, by hand: a lone ball from rest under a constant force F along x.
// While v and F share their sign the damped force is (1 - alpha) F: the ball gains kinetic
// energy as under (1 - alpha) F, and damping takes alpha F over the same path, so what
// damping took is alpha / (1 - alpha) times the kinetic energy gained, step by step.
TEST(Conservation, LocalDampingTakesAlphaOfTheForceOverThePath) {
  SimulationParams params = undamped_params(0.8);
  params.local_damping = 0.7;
  params.gravity = Vec3::Zero();
  params.count_damping_energy = true;
  Simulation<Space3D> sim(params);
  sim.add_particle(Vec3::Zero(), 1e-3);
  const double force = 2.0;  // N
  sim.particles().external[0] = Vec3(force, 0.0, 0.0);
  // From rest sign(v) is 0, so the first step is undamped: count from the second on.
  sim.step();
  const double m = sim.particles().mass[0], v1 = sim.particles().v[0].x(), t1 = sim.time();
  const double d1 = sim.damping_energy();
  ASSERT_GT(v1, 0.0);
  sim.run(200);
  const double v = sim.particles().v[0].x();
  const double kinetic = 0.5 * m * (v * v - v1 * v1);
  EXPECT_NEAR(sim.damping_energy() - d1, 0.7 / 0.3 * kinetic, 1e-12 * kinetic);
  EXPECT_NEAR(v - v1, 0.3 * force * (sim.time() - t1) / m, 1e-12 * v);  // under 0.3 F
  // Undamped, nothing is taken.
  SimulationParams undamped = undamped_params(0.8);
  undamped.count_damping_energy = true;
  Simulation<Space3D> free_ball(undamped);
  free_ball.add_particle(Vec3::Zero(), 1e-3);
  free_ball.particles().external[0] = Vec3(force, 0.0, 0.0);
  free_ball.run(50);
  EXPECT_EQ(free_ball.damping_energy(), 0.0);
}

// A damped bonded cluster settles: what it had (kinetic and strain energy) goes to damping.
TEST(Conservation, ADampedClusterGivesItsEnergyToTheDamping) {
  SimulationParams params = undamped_params(0.2);
  params.local_damping = 0.7;
  params.count_damping_energy = true;
  Simulation<Space3D> sim(params);
  build_bonded_cube(sim, 11);
  const double e0 = sim.kinetic_energy() + sim.strain_energy();
  ASSERT_GT(e0, 0.0);
  sim.run(20000);
  const double left = sim.kinetic_energy() + sim.strain_energy();
  EXPECT_LT(left, 1e-3 * e0);
  EXPECT_NEAR(sim.damping_energy() + left, e0, 0.02 * e0);
}

TEST(Conservation, LinearMomentumWithoutWallsOrDamping) {
  // Every pair force acts on j and, opposite, on i: sum F = 0 to rounding, so the total
  // momentum keeps its initial value to ~1e-12 of the momentum scale sum m |v|.
  Simulation<Space3D> sim(undamped_params(0.8));
  build_bonded_cube(sim, 7);
  const Vec3 p0 = linear_momentum(sim.particles());
  double scale = 0.0;
  for (std::size_t k = 0; k < 8; ++k)
    scale += sim.particles().mass[k] * sim.particles().v[k].norm();
  for (int s = 0; s < 10000; ++s) sim.step();
  EXPECT_LT((linear_momentum(sim.particles()) - p0).norm(), 1e-12 * scale);
}

TEST(Conservation, LinearMomentumOfA2DClusterWithContacts) {
  // Unbonded disks colliding in the plane: contacts, friction and slip, still sum F = 0.
  Simulation<Plane2D> sim(undamped_params(0.8));
  const double r = 1e-3;
  Rng rng(3);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) {
      sim.add_particle(Vec3(2.02 * r * i, 0, 2.02 * r * k), r * rng.uniform(0.9, 1.0));
      sim.particles().v.back() = Vec3(rng.uniform(-0.05, 0.05), 0, rng.uniform(-0.05, 0.05));
    }
  const Vec3 p0 = linear_momentum(sim.particles());
  double scale = 0.0;
  for (std::size_t k = 0; k < sim.particles().size(); ++k)
    scale += sim.particles().mass[k] * sim.particles().v[k].norm();
  for (int s = 0; s < 5000; ++s) sim.step();
  EXPECT_LT((linear_momentum(sim.particles()) - p0).norm(), 1e-12 * scale);
}

TEST(Conservation, AngularMomentumOfUndampedBondedCluster) {
  // The moments of a pair, -arm_i n x f - m on i and -arm_j n x f + m on j, balance the
  // couple of +-f exactly: (xj - xi) x f - (arm_i + arm_j) n x f = 0 as
  // arm_i + arm_j = |xj - xi|. The leapfrog update of L = sum m x(t+dt) x v(t+dt/2) +
  // I w(t+dt/2) changes it by dt sum (x(t) x F + M) = 0, so L is kept to rounding
  // ("roughly conserved" is exact here: ~1e-15 of sum m |x| |v| + I |w| after 1e4 steps).
  Simulation<Space3D> sim(undamped_params(0.8));
  build_bonded_cube(sim, 11);
  sim.step();
  const Vec3 l0 = angular_momentum(sim.particles());
  double scale = 0.0;
  for (std::size_t k = 0; k < 8; ++k) {
    const ParticleArrays& p = sim.particles();
    scale += p.mass[k] * p.x[k].norm() * p.v[k].norm() + p.w[k].norm() / p.inv_inertia[k];
  }
  for (int s = 0; s < 10000; ++s) sim.step();
  EXPECT_LT((angular_momentum(sim.particles()) - l0).norm(), 1e-12 * scale);
}

// --- timestep stability -----------------------------------------------------------------

// The shipped 3D card with radii x0.7 (0.07-0.21 mm): ~150 balls in a 1.5 mm cube.
Material small_grain_material_3d() {
  Material m = load_material("pfc-vosges-3d");
  m.radius_min *= 0.7;
  m.radius_max *= 0.7;
  return m;
}

Specimen small_generated_specimen_3d() {
  const Material m = small_grain_material_3d();
  SpecimenSpec spec;
  spec.dim = 3;
  spec.box_lo = Vec3::Zero();
  spec.box_hi = Vec3::Constant(1.5e-3);
  spec.seed = 5;
  return generate_specimen(m, spec, 1);
}

// A random bonded packing: the generated specimen, bonds that never fail, random
// velocities of 1 cm/s and spins of 10 rad/s (the rotational bound of the step is
// tested too), no damping, no walls.
void start_random_packing(Simulation<Space3D>& sim, const Specimen& s) {
  Specimen strong = s;
  for (BondRecord& b : strong.bonds) b.tensile_strength = b.shear_strength = kHuge;
  sim.load_specimen(strong);
  Rng rng(99);
  for (Vec3& v : sim.particles().v)
    for (int c = 0; c < 3; ++c) v[c] = 1e-2 * rng.uniform(-1.0, 1.0);
  for (Vec3& w : sim.particles().w)
    for (int c = 0; c < 3; ++c) w[c] = 10.0 * rng.uniform(-1.0, 1.0);
}

TEST(Conservation, AutomaticTimestepIsStableAndOversizedOneBlowsUp) {
  const Specimen s = small_generated_specimen_3d();
  ASSERT_GT(s.size(), 50u);
  ASSERT_GT(s.bonds.size(), s.size());
  const Material m = small_grain_material_3d();
  SimulationParams p = simulation_params(m);
  p.local_damping = 0.0;
  p.threads = 1;
  p.domain_lo = s.box_lo;
  p.domain_hi = s.box_hi;
  {
    // dt = 0.8 sqrt(m / sum k): 5000 undamped steps, the energy stays bounded (the
    // seating overlaps and the velocities put energy in; none is created).
    p.timestep_safety = 0.8;
    Simulation<Space3D> sim(p);
    start_random_packing(sim, s);
    sim.step();
    const double e0 = sim.kinetic_energy() + sim.strain_energy();
    double e_max = e0;
    for (int k = 0; k < 5000; ++k) {
      ASSERT_NO_THROW(sim.step()) << "step " << k;
      e_max = std::max(e_max, sim.kinetic_energy() + sim.strain_energy());
    }
    EXPECT_TRUE(std::isfinite(e_max));
    EXPECT_LT(e_max, 2.0 * e0) << "e0 " << e0;
  }
  {
    // Five times the safe step: leapfrog is unstable past w dt = 2; the engine must
    // stop with a SimulationError that says so, never return garbage.
    p.timestep_safety = 4.0;
    Simulation<Space3D> sim(p);
    start_random_packing(sim, s);
    std::string message;
    try {
      sim.run(5000);
    } catch (const SimulationError& e) {
      message = e.what();
    }
    EXPECT_NE(message.find("blow-up"), std::string::npos) << "message: '" << message << "'";
  }
}

// --- determinism --------------------------------------------------------------------------

// A jittered lattice of balls (more than the parallel loops' grain sizes), bonded where
// the gap is below 1 % of R, with weak scattered strengths so that bonds break.
Specimen jittered_lattice(int dim, int nx, int nz, std::uint64_t seed) {
  const double r = 1e-3;
  Rng rng(seed);
  Specimen s;
  s.dim = dim;
  const int ny = dim == 3 ? nx : 1;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        Vec3 x(2 * r * i, dim == 3 ? 2 * r * j : 0.0, 2 * r * k);
        for (int c = 0; c < 3; ++c)
          if (dim == 3 || c != 1) x[c] += 2e-3 * r * rng.uniform(-1.0, 1.0);
        s.position.push_back(x);
        s.radius.push_back(r * rng.uniform(0.99, 1.0));
        s.zone.push_back(0);
      }
  s.box_lo = Vec3::Constant(-r);
  s.box_hi = Vec3(2 * r * nx - r, dim == 3 ? 2 * r * ny - r : r, 2 * r * nz - r);
  for (std::uint32_t a = 0; a < s.size(); ++a)
    for (std::uint32_t b = a + 1; b < s.size(); ++b) {
      const double gap = (s.position[b] - s.position[a]).norm() - s.radius[a] - s.radius[b];
      if (gap > 0.01 * r) continue;
      BondRecord rec;
      rec.i = a;
      rec.j = b;
      rec.radius = std::min(s.radius[a], s.radius[b]);
      rec.tensile_strength = std::max(0.0, 2e6 + 2e6 * rng.normal());
      rec.shear_strength = std::max(0.0, 2e6 + 2e6 * rng.normal());
      s.bonds.push_back(rec);
    }
  return s;
}

struct RunRecord {
  std::vector<Vec3> x, v, w, force, moment;
  std::vector<Crack> cracks;
  std::vector<Vec3> face_forces;
  double dt = 0.0;
};

template <class Dim>
RunRecord compress(const Specimen& s, int threads) {
  SimulationParams p;  // damped (alpha 0.7), as a lab test
  p.threads = threads;
  p.domain_lo = s.box_lo;
  p.domain_hi = s.box_hi;
  Simulation<Dim> sim(p);
  sim.load_specimen(s);
  const double kn_wall = 10.0 * Dim::ball_normal_stiffness(p.contact_modulus, 1e-3);
  WallSet& walls = sim.walls();
  const int bottom = walls.add_wall("bottom", kn_wall, 1.0, 0.3);
  walls.add_plane(bottom, "bottom", s.box_lo, Vec3::UnitZ());
  const int top = walls.add_wall("top", kn_wall, 1.0, 0.3);
  walls.add_plane(top, "top", s.box_hi, -Vec3::UnitZ());
  walls.walls()[static_cast<std::size_t>(top)].velocity = Vec3(0, 0, -5.0);  // m/s
  sim.set_phase("loading");
  sim.run(400);
  RunRecord r;
  const ParticleArrays& pa = sim.particles();
  r.x = pa.x;
  r.v = pa.v;
  r.w = pa.w;
  r.force = pa.force;
  r.moment = pa.moment;
  r.cracks = sim.cracks();
  for (const WallFace& f : sim.walls().faces()) r.face_forces.push_back(f.force);
  r.dt = sim.dt();
  return r;
}

template <class Dim>
void check_thread_determinism(const Specimen& s) {
  const RunRecord one = compress<Dim>(s, 1);
  const RunRecord two = compress<Dim>(s, 2);
  EXPECT_GT(one.cracks.size(), 0u) << "the test needs bonds to break";
  ASSERT_EQ(one.x.size(), two.x.size());
  EXPECT_EQ(one.dt, two.dt);
  for (std::size_t k = 0; k < one.x.size(); ++k) {
    ASSERT_EQ(one.x[k], two.x[k]) << "ball " << k;
    ASSERT_EQ(one.v[k], two.v[k]) << "ball " << k;
    ASSERT_EQ(one.w[k], two.w[k]) << "ball " << k;
    ASSERT_EQ(one.force[k], two.force[k]) << "ball " << k;
    ASSERT_EQ(one.moment[k], two.moment[k]) << "ball " << k;
  }
  ASSERT_EQ(one.cracks.size(), two.cracks.size());
  for (std::size_t k = 0; k < one.cracks.size(); ++k) {
    EXPECT_EQ(one.cracks[k].position, two.cracks[k].position);
    EXPECT_EQ(one.cracks[k].time, two.cracks[k].time);
    EXPECT_EQ(one.cracks[k].mode, two.cracks[k].mode);
    EXPECT_EQ(one.cracks[k].i, two.cracks[k].i);
    EXPECT_EQ(one.cracks[k].j, two.cracks[k].j);
  }
  ASSERT_EQ(one.face_forces.size(), two.face_forces.size());
  for (std::size_t k = 0; k < one.face_forces.size(); ++k)
    EXPECT_EQ(one.face_forces[k], two.face_forces[k]);
}

TEST(Conservation, BitIdenticalOnOneAndTwoThreads3D) {
  // 10 x 10 x 10 balls: more balls (1000) and bonds than the grain of the parallel
  // loops (512), so two threads really split the work.
  check_thread_determinism<Space3D>(jittered_lattice(3, 10, 10, 21));
}

TEST(Conservation, BitIdenticalOnOneAndTwoThreads2D) {
  check_thread_determinism<Plane2D>(jittered_lattice(2, 32, 32, 22));
}

// Work a caller adds between steps (the confinement's lamp, a tbb::parallel_for) runs on
// the simulation's threads inside in_arena, not on every core: `--threads 1` is one.
TEST(Simulation, WorkRunInItsArenaKeepsToItsThreads) {
  for (int threads : {1, 2}) {
    SimulationParams p = undamped_params(0.8);
    p.threads = threads;
    Simulation<Space3D> sim(p);
    int seen = 0;
    sim.in_arena([&] { seen = tbb::this_task_arena::max_concurrency(); });
    EXPECT_EQ(seen, threads);
  }
}

}  // namespace
}  // namespace rockcut
