// Linear contact law (brief section 2): series stiffness, Coulomb slip, no tension,
// objectivity of the shear history. Every expected number is derived by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <vector>

#include "core/base/random.h"
#include "core/engine/contact_linear.h"
#include "core/engine/dimension.h"
#include "core/engine/pair_kinematics.h"
#include "core/engine/simulation.h"
#include "core/engine/walls.h"
#include "tests/support.h"

namespace rockcut {
namespace {

constexpr double kEc = 4.0e9;  // contact modulus, Pa
constexpr double kKnKs = 3.0;

SimulationParams clean_params(double friction) {
  return testing_support::hand_check_params(kEc, kKnKs, friction);
}

using testing_support::prescribe;

// --- normal stiffness in series ------------------------------------------------

TEST(ContactLaws, NormalStiffnessInSeries3D) {
  // kn_i = 4 Ri Ec = 1.6e7 N/m, kn_j = 4 Rj Ec = 4.0e7 N/m,
  // Kn = kn_i kn_j / (kn_i + kn_j) = 1.6e7 * 4e7 / 5.6e7 = 1.142857e7 N/m.
  const double ri = 1.0e-3, rj = 2.5e-3, overlap = 2.0e-6;
  const double kn = 1.6e7 * 4.0e7 / 5.6e7;
  const Vec3 n = Vec3(1.0, 2.0, -0.5).normalized();
  Simulation<Space3D> sim(clean_params(0.5));
  sim.add_particle(Vec3::Zero(), ri);
  sim.add_particle((ri + rj - overlap) * n, rj);
  sim.step();
  const Vec3 expected = kn * overlap * n;  // repulsion pushes j along +n
  EXPECT_LT((sim.particles().force[1] - expected).norm(), 1e-9 * expected.norm());
  EXPECT_LT((sim.particles().force[0] + expected).norm(), 1e-9 * expected.norm());
  // A purely normal force passes through both centres: no moment.
  EXPECT_LT(sim.particles().moment[1].norm(), 1e-12 * expected.norm() * ri);
  EXPECT_LT(sim.particles().moment[0].norm(), 1e-12 * expected.norm() * ri);
}

TEST(ContactLaws, NormalStiffnessInSeries2D) {
  // 2D disks: kn = 2 t Ec for either ball whatever its radius (t = 1 m), so
  // Kn = (2 t Ec)^2 / (4 t Ec) = t Ec = 4e9 N/m for the unequal pair.
  const double ri = 1.0e-3, rj = 2.5e-3, overlap = 2.0e-6;
  const double kn = 4.0e9;
  const Vec3 n = Vec3(0.6, 0.0, -0.8);  // in the x-z plane
  Simulation<Plane2D> sim(clean_params(0.5));
  sim.add_particle(Vec3::Zero(), ri);
  sim.add_particle((ri + rj - overlap) * n, rj);
  sim.step();
  const Vec3 expected = kn * overlap * n;
  EXPECT_LT((sim.particles().force[1] - expected).norm(), 1e-9 * expected.norm());
  EXPECT_LT((sim.particles().force[0] + expected).norm(), 1e-9 * expected.norm());
  EXPECT_EQ(sim.particles().force[1].y(), 0.0);
}

TEST(ContactLaws, SeriesStiffnessOfDimensionPolicies) {
  EXPECT_NEAR(Space3D::contact_stiffness(kEc, 1e-3, 2.5e-3), 1.6e7 * 4.0e7 / 5.6e7, 1e-3);
  EXPECT_DOUBLE_EQ(Space3D::ball_normal_stiffness(kEc, 1e-3), 1.6e7);
  EXPECT_DOUBLE_EQ(Plane2D::ball_normal_stiffness(kEc, 1e-3), 8.0e9);
  EXPECT_DOUBLE_EQ(Plane2D::contact_stiffness(kEc, 1e-3, 2.5e-3), 4.0e9);
  EXPECT_DOUBLE_EQ(LinearContact::series(1.6e7, 4.0e7), 1.6e7 * 4.0e7 / 5.6e7);
}

TEST(ContactLaws, EvaluatorNormalForce) {
  // Same pair as above, driven through the evaluator: Fn = Kn * overlap, along +n on j.
  const double ri = 1.0e-3, rj = 2.5e-3, overlap = 2.0e-6;
  const double kn = 1.6e7 * 4.0e7 / 5.6e7;
  const Vec3 n = Vec3(-0.3, 0.4, 1.0).normalized();
  const Vec3 xi(1e-3, -2e-3, 3e-3);
  const PairKinematics k = pair_kinematics(xi, xi + (ri + rj - overlap) * n, ri, rj, Vec3::Zero(),
                                           Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 1e-7);
  EXPECT_NEAR(k.overlap, overlap, 1e-15);
  EXPECT_LT((k.normal - n).norm(), 1e-14);
  // Contact point halfway through the overlap: arm_i + arm_j = distance.
  EXPECT_NEAR(k.arm_i, ri - 0.5 * overlap, 1e-15);
  EXPECT_NEAR(k.arm_j, rj - 0.5 * overlap, 1e-15);
  const LinearContact law{kn, kn / kKnKs, 0.5};
  Vec3 shear = Vec3::Zero();
  double fn = 0.0;
  const Vec3 f = law.evaluate(k, 1e-7, shear, fn);
  EXPECT_NEAR(fn, kn * overlap, 1e-9 * kn * overlap);
  EXPECT_LT((f - kn * overlap * n).norm(), 1e-9 * kn * overlap);
  EXPECT_EQ(shear, Vec3::Zero());
}

// --- Coulomb slip -----------------------------------------------------------------

TEST(ContactLaws, EvaluatorShearGrowsThenSlipsAtMuFn) {
  // Fixed geometry, j slides at u along +y relative to i: Fs_k = -Ks u dt k until
  // |Fs| reaches mu Fn; u is chosen so that this happens between steps 100 and 101.
  const double kn = 1.0e7, ks = kn / kKnKs, mu = 0.5, overlap = 2e-6, dt = 1e-7;
  const double fn_expected = kn * overlap;                // 20 N
  const double u = mu * fn_expected / (ks * dt * 100.5);  // m/s
  const LinearContact law{kn, ks, mu};
  const double ri = 1e-3, rj = 1e-3;
  const PairKinematics k =
      pair_kinematics(Vec3::Zero(), Vec3(ri + rj - overlap, 0, 0), ri, rj, Vec3::Zero(),
                      Vec3(0, u, 0), Vec3::Zero(), Vec3::Zero(), dt);
  Vec3 shear = Vec3::Zero();
  for (int step = 1; step <= 300; ++step) {
    double fn = 0.0;
    const Vec3 f = law.evaluate(k, dt, shear, fn);
    ASSERT_NEAR(fn, fn_expected, 1e-9 * fn_expected);
    ASSERT_NEAR(f.x(), fn_expected, 1e-9 * fn_expected);
    const double fs = std::hypot(f.y(), f.z());
    if (step <= 100) {
      ASSERT_NEAR(fs, ks * u * dt * step, 1e-12 * mu * fn_expected) << "step " << step;
    } else {
      ASSERT_NEAR(fs, mu * fn_expected, 1e-12 * mu * fn_expected) << "step " << step;
    }
    ASSERT_LT(f.y(), 0.0);  // opposes the sliding of j
    ASSERT_EQ(f.z(), 0.0);
  }
}

TEST(ContactLaws, SlidingPairSaturatesAtMuFnInSimulation) {
  // Ball j slides tangentially over ball i at a prescribed speed; the normal and the
  // tangential parts of the force on j are read in the contact frame of each step.
  // Before slip |Fs| = Ks u dt k, then |Fs| = mu Fn exactly.
  const double r = 1e-3, overlap = 2e-6, mu = 0.5;
  const double kn = Space3D::contact_stiffness(kEc, r, r);  // 4 Ec r r / 2r = 8e6 N/m
  EXPECT_DOUBLE_EQ(kn, 8.0e6);
  const double ks = kn / kKnKs;
  Simulation<Space3D> sim(clean_params(mu));
  const Vec3 xi = Vec3::Zero(), xj0(2 * r - overlap, 0, 0);
  sim.add_particle(xi, r);
  sim.add_particle(xj0, r);
  sim.step();  // at rest: sets dt
  const double dt = sim.dt();
  // Slip distance 3 mu overlap = 3e-6 m; reached between steps 200 and 201.
  const double u = mu * kn * overlap / (ks * dt * 200.5);
  int slipping_steps = 0;
  for (int k = 1; k <= 400; ++k) {
    const Vec3 xj = xj0 + Vec3(0, u * dt * k, 0);
    prescribe(sim, 0, xi, Vec3::Zero());
    prescribe(sim, 1, xj, Vec3(0, u, 0));
    sim.step();
    const Vec3 n = (xj - xi).normalized();
    const Vec3 f = sim.particles().force[1];
    const double fn = f.dot(n);
    const double fs = (f - fn * n).norm();
    const double overlap_k = 2 * r - (xj - xi).norm();
    ASSERT_NEAR(fn, kn * overlap_k, 1e-9 * kn * overlap);
    if (k <= 200) {
      // The tangential speed in the (slightly turned) contact plane is u cos(phi),
      // phi < 3e-3 rad: relative error below 1e-5.
      ASSERT_NEAR(fs, ks * u * dt * k, 1e-5 * ks * u * dt * k) << "step " << k;
      ASSERT_LT(fs, mu * fn);
    } else {
      ASSERT_NEAR(fs / fn, mu, 1e-9) << "step " << k;
      ++slipping_steps;
    }
    ASSERT_LT(f.y(), 0.0);  // friction opposes the sliding of j
    ASSERT_LT((sim.particles().force[0] + f).norm(), 1e-12 * f.norm());
  }
  EXPECT_EQ(slipping_steps, 200);
}

// --- no tension -----------------------------------------------------------------

TEST(ContactLaws, SeparatedBallsFeelNothing) {
  // Within the neighbour skin but 0.1 um apart: a pure contact carries no tension.
  const double r = 1e-3;
  Simulation<Space3D> sim(clean_params(0.5));
  sim.add_particle(Vec3::Zero(), r);
  sim.add_particle(Vec3(2 * r + 1e-7, 0, 0), r);
  sim.step();
  EXPECT_EQ(sim.particles().force[0], Vec3::Zero());
  EXPECT_EQ(sim.particles().force[1], Vec3::Zero());
  EXPECT_EQ(sim.particles().moment[1], Vec3::Zero());
  EXPECT_DOUBLE_EQ(sim.strain_energy(), 0.0);
}

// Start 2 um into each other, pull j away along n at 1e-8 m a step: the force is
// Kn overlap while they touch and exactly zero once they part (never attractive).
void check_pulled_apart_contact_never_pulls(const Vec3& n) {
  const double r = 1e-3, overlap0 = 2e-6, kn = 8.0e6;
  Simulation<Space3D> sim(clean_params(0.5));
  sim.add_particle(Vec3::Zero(), r);
  sim.add_particle((2 * r - overlap0) * n, r);
  sim.step();
  const double dt = sim.dt();
  const double u = 1e-8 / dt;
  int separated_steps = 0;
  for (int k = 1; k <= 300; ++k) {
    const Vec3 xj = (2 * r - overlap0 + 1e-8 * k) * n;
    prescribe(sim, 0, Vec3::Zero(), Vec3::Zero());
    prescribe(sim, 1, xj, u * n);
    sim.step();
    const Vec3 f = sim.particles().force[1];
    const double overlap = 2 * r - xj.norm();
    ASSERT_GE(f.dot(n), 0.0) << "tension at step " << k;
    if (overlap > 1e-12) {
      ASSERT_NEAR(f.dot(n), kn * overlap, 1e-9 * kn * overlap0);
    } else if (overlap < -1e-12) {
      ASSERT_EQ(f, Vec3::Zero()) << "step " << k;
      ++separated_steps;
    }
  }
  EXPECT_GT(separated_steps, 90);
}

TEST(ContactLaws, PulledApartContactNeverPulls) {
  check_pulled_apart_contact_never_pulls(Vec3::UnitX());
}

// The same along an oblique line of centres: a purely normal relative velocity leaves a
// rounding-level tangential part parallel to n, which must not poison the shear history.
TEST(ContactLaws, PulledApartContactNeverPullsOblique) {
  check_pulled_apart_contact_never_pulls(Vec3(1, 1, 1).normalized());
}

TEST(ContactLaws, RotateIntoPlaneOfAVectorAlongTheNormalIsFinite) {
  // A stored shear (or bending) vector that is rounding noise along n has no part in the
  // contact plane: projecting it must give a finite (zero-sized) vector, never NaN.
  for (const Vec3& d : {Vec3(1, 1, 1), Vec3(0.3, 0.5, 0.8), Vec3(1, -2, 2), Vec3(0, 0, 1)}) {
    const Vec3 n = d.normalized();
    Vec3 v = 1e-20 * n;
    rotate_into_plane(v, n, Vec3::Zero());
    EXPECT_TRUE(v.allFinite()) << d.transpose();
    EXPECT_LE(v.norm(), 1e-20 * (1 + 1e-9)) << d.transpose();
    // The tangential part of a purely normal velocity, turned into a shear increment.
    const Vec3 vel = 0.37 * n;
    Vec3 vs = vel - vel.dot(n) * n;
    rotate_into_plane(vs, n, Vec3(1e-4, 2e-4, 0));
    EXPECT_TRUE(vs.allFinite()) << d.transpose();
    EXPECT_LT(vs.norm(), 1e-15);
  }
}

TEST(ContactLaws, EvaluatorOutOfContactResetsHistory) {
  const LinearContact law{1e7, 1e7 / 3, 0.5};
  const PairKinematics k =
      pair_kinematics(Vec3::Zero(), Vec3(2e-3 + 1e-9, 0, 0), 1e-3, 1e-3, Vec3::Zero(),
                      Vec3(-1.0, 0.3, 0.0), Vec3::Zero(), Vec3::Zero(), 1e-7);
  Vec3 shear(0, 1.0, 0);
  double fn = 1.0;
  EXPECT_EQ(law.evaluate(k, 1e-7, shear, fn), Vec3::Zero());
  EXPECT_EQ(fn, 0.0);
  EXPECT_EQ(shear, Vec3::Zero());
}

// --- contact detection -----------------------------------------------------------

TEST(ContactLaws, OverlappingPairNearACellBoundaryIsFound) {
  // Equal balls R = 1 mm: neighbour cells must be at least 2 Rmax + skin = 2.25 mm wide
  // (skin = Rmin / 4) for every pair within the cut-off to lie in adjacent cells. The
  // centres span 5.625 mm in x (2.5 cut-offs); A at x = 1.8 mm and B at x = 3.75 mm
  // overlap by 2R - 1.95 mm = 50 um and must push each other with Kn 50 um = 8e6 * 5e-5
  // = 400 N, whatever the cell layout.
  const double r = 1e-3;
  Simulation<Space3D> sim(clean_params(0.5));
  sim.add_particle(Vec3(1.8e-3, 0, 0), r);
  sim.add_particle(Vec3(3.75e-3, 0, 0), r);
  sim.add_particle(Vec3(0, 0, 1e-2), r);  // these two only set the extent of the cloud
  sim.add_particle(Vec3(5.625e-3, 0, 1e-2), r);
  sim.step();
  EXPECT_NEAR(sim.particles().force[1].x(), 400.0, 1e-6);
  EXPECT_NEAR(sim.particles().force[0].x(), -400.0, 1e-6);
  EXPECT_EQ(sim.contacts().size(), 1u);  // A-B is the only pair within the cut-off
}

// Random cloud with small overlaps, all at rest: the net force on every ball after
// one step must be the brute-force sum of Kn overlap n over all its overlapping pairs.
template <class Dim>
void check_all_overlaps_found(std::uint64_t seed) {
  Rng rng(seed);
  // Solid fraction ~30 % (3D: 40 balls in a 6 mm cube; 2D: 12 disks in 8 x 8 mm), few
  // neighbour cells across the cloud, radii 0.6-0.9 mm: many pairs near the cut-off.
  const double box = Dim::kDim == 3 ? 6e-3 : 8e-3, rmin = 0.6e-3, rmax = 0.9e-3;
  const std::size_t count = Dim::kDim == 3 ? 40 : 12;
  std::vector<Vec3> x;
  std::vector<double> r;
  for (int attempt = 0; attempt < 100000 && x.size() < count; ++attempt) {
    const double rad = rng.uniform(rmin, rmax);
    Vec3 p(rng.uniform(0, box), Dim::kDim == 3 ? rng.uniform(0, box) : 0.0, rng.uniform(0, box));
    if (!x.empty() && rng.uniform() < 0.8) {
      // Most balls are put against an earlier one, up to 5 % into it.
      const std::size_t k = static_cast<std::size_t>(rng.uniform() * x.size());
      Vec3 d(rng.normal(), Dim::kDim == 3 ? rng.normal() : 0.0, rng.normal());
      p = x[k] + (r[k] + rad - 0.05 * rng.uniform() * std::min(r[k], rad)) * d.normalized();
    }
    bool ok = true;
    for (std::size_t k = 0; k < x.size() && ok; ++k)
      ok = (x[k] - p).norm() > r[k] + rad - 0.05 * std::min(r[k], rad);  // overlap <= 5 %
    if (!ok) continue;
    x.push_back(p);
    r.push_back(rad);
  }
  Simulation<Dim> sim(clean_params(0.5));
  for (std::size_t k = 0; k < x.size(); ++k) sim.add_particle(x[k], r[k]);
  sim.step();
  std::vector<Vec3> expected(x.size(), Vec3::Zero());
  int pairs = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      const Vec3 d = x[j] - x[i];
      const double overlap = r[i] + r[j] - d.norm();
      if (overlap <= 0) continue;
      const Vec3 f = Dim::contact_stiffness(kEc, r[i], r[j]) * overlap * d.normalized();
      expected[j] += f;
      expected[i] -= f;
      ++pairs;
    }
  ASSERT_EQ(x.size(), count);
  ASSERT_GT(pairs, static_cast<int>(count) / 4);
  const double scale = Dim::contact_stiffness(kEc, rmax, rmax) * 1e-6;  // 1 um of overlap
  int wrong = 0;
  for (std::size_t k = 0; k < x.size(); ++k)
    if ((sim.particles().force[k] - expected[k]).norm() > 1e-9 * (scale + expected[k].norm()))
      ++wrong;
  EXPECT_EQ(wrong, 0) << "seed " << seed << ": " << wrong << " of " << count
                      << " balls miss contact forces";
}

// The neighbour list holds exactly the unbonded pairs within the cut-off Ri + Rj + skin
// (skin = Rmin / 4), also when the radii span 1 to 6 as the cut block's depth zones do:
// the cells are sized by the largest pair and scanned only where this ball can reach.
template <class Dim>
void check_neighbour_list_is_complete(std::uint64_t seed) {
  Rng rng(seed);
  const double box = 6e-3, rmin = 0.1e-3, rmax = 0.6e-3;
  SimulationParams params = clean_params(0.5);
  params.max_speed = 1e300;  // the balls overlap at random: only the lists are looked at
  Simulation<Dim> sim(params);
  std::vector<Vec3> x;
  std::vector<double> r;
  for (int k = 0; k < (Dim::kDim == 3 ? 400 : 120); ++k) {
    // Mostly fine balls, a few coarse ones: coarse-fine pairs reach farthest.
    const double rad = rng.uniform() < 0.8 ? rng.uniform(rmin, 0.3e-3) : rng.uniform(0.3e-3, rmax);
    x.emplace_back(rng.uniform(0, box), Dim::kDim == 3 ? rng.uniform(0, box) : 0.0,
                   rng.uniform(0, box));
    r.push_back(rad);
    sim.add_particle(x.back(), rad);
  }
  sim.step();
  // Storage is sorted in space: compare by the ids the balls were added with.
  const auto& id = sim.particles().id;
  std::set<std::pair<std::uint32_t, std::uint32_t>> found, expected;
  for (const ContactPair& c : sim.contacts())
    found.emplace(std::min(id[c.i], id[c.j]), std::max(id[c.i], id[c.j]));
  const double skin = 0.25 * *std::min_element(r.begin(), r.end());
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t j = i + 1; j < x.size(); ++j)
      if ((x[j] - x[i]).norm() < r[i] + r[j] + skin) expected.emplace(i, j);
  ASSERT_GT(expected.size(), x.size() / 4);
  EXPECT_EQ(found, expected) << "seed " << seed;
}

TEST(ContactLaws, NeighbourListIsCompleteAcrossSizeZones3D) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) check_neighbour_list_is_complete<Space3D>(seed);
}
TEST(ContactLaws, NeighbourListIsCompleteAcrossSizeZones2D) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) check_neighbour_list_is_complete<Plane2D>(seed);
}

// --- rebuilds and balls in free flight ------------------------------------------------

// Every touching ball pair and ball-face pair is on the lists at every step, also when
// balls in free flight move by half their real clearance between rebuilds rather than
// half the skin: balls shot at a resting cluster, head-on pairs, and a wall coming up
// to meet them. Fails when a ball may use its whole clearance.
template <class Dim>
void check_flying_balls_never_miss_a_contact(std::uint64_t seed) {
  Rng rng(seed);
  SimulationParams params = clean_params(0.3);
  params.local_damping = 0.0;
  Simulation<Dim> sim(params);
  const double r = 0.1e-3;
  const int side = Dim::kDim == 3 ? 3 : 5;
  for (int a = 0; a < side; ++a)
    for (int b = 0; b < (Dim::kDim == 3 ? side : 1); ++b)
      for (int c = 0; c < side; ++c) sim.add_particle(2.0 * r * Vec3(a, b, c), r);
  const Vec3 centre = r * (side - 1) * Vec3(1.0, Dim::kDim == 3 ? 1.0 : 0.0, 1.0);
  auto random_direction = [&] {  // upwards: the floor below holds balls in front of it
    Vec3 d(rng.normal(), Dim::kDim == 3 ? rng.normal() : 0.0, 0.3 + std::abs(rng.normal()));
    return d.normalized();
  };
  std::vector<std::pair<std::uint32_t, Vec3>> launch;
  std::vector<Vec3> starts;
  while (starts.size() < 12) {  // at the cluster, from 1-4 mm apart, at 5-60 m/s
    const Vec3 from = centre + rng.uniform(1e-3, 4e-3) * random_direction();
    if (std::any_of(starts.begin(), starts.end(),
                    [&](const Vec3& o) { return (o - from).norm() < 0.7e-3; }))
      continue;
    starts.push_back(from);
    const std::uint32_t i = sim.add_particle(from, rng.uniform(0.1e-3, 0.3e-3));
    launch.emplace_back(i, rng.uniform(5.0, 60.0) * (centre - from).normalized());
  }
  for (int k = 0; k < 6; ++k) {  // head on, meeting away from everything
    const Vec3 meet = centre + Vec3(0.0, 0.0, 6e-3 + 2e-3 * k);
    const Vec3 d = random_direction();
    const double half = rng.uniform(0.5e-3, 2e-3), speed = rng.uniform(5.0, 60.0);
    launch.emplace_back(sim.add_particle(meet + half * d, r), -speed * d);
    launch.emplace_back(sim.add_particle(meet - half * d, r), speed * d);
  }
  const int floor = sim.walls().add_wall("floor", 1e8, kKnKs, 0.3);
  sim.walls().add_plane(floor, "floor", centre - Vec3(0.0, 0.0, 1.5e-3), Vec3::UnitZ());
  sim.walls().walls()[static_cast<std::size_t>(floor)].velocity = Vec3(0.0, 0.0, 20.0);
  sim.step();
  for (const auto& [i, v] : launch) sim.particles().v[i] = v;

  // A pair may be off the lists after a step that asks for a rebuild: the next step
  // renews them before it computes any force. It counts when no rebuild follows.
  int touching = 0, missed = 0, pending = 0;
  for (int s = 0; s < 2000; ++s) {
    const std::int64_t rebuilds = sim.rebuilds();
    sim.step();
    if (sim.rebuilds() == rebuilds) missed += pending;
    pending = 0;
    const auto& p = sim.particles();
    std::set<std::pair<std::uint32_t, std::uint32_t>> listed;
    for (const ContactPair& c : sim.contacts()) listed.emplace(c.i, c.j);
    std::set<std::pair<std::uint32_t, int>> on_walls;
    for (const WallContact& wc : sim.wall_contacts()) on_walls.emplace(wc.particle, wc.face);
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      if (p.frozen[i]) continue;
      for (std::uint32_t j = i + 1; j < p.size(); ++j) {
        const double reach = p.radius[i] + p.radius[j];
        if (p.frozen[j] || (p.x[j] - p.x[i]).squaredNorm() >= reach * reach) continue;
        ++touching;
        pending += listed.count({i, j}) == 0;
      }
      for (std::size_t f = 0; f < sim.walls().faces().size(); ++f) {
        const double d = face_distance(sim.walls().faces()[f], p.x[i]).distance;
        if (std::abs(d) >= p.radius[i]) continue;
        ++touching;
        pending += on_walls.count({i, static_cast<int>(f)}) == 0;
      }
    }
  }
  EXPECT_GT(touching, 1000) << "seed " << seed << ": the flying balls met nothing";
  EXPECT_EQ(missed, 0) << "seed " << seed << ": " << missed << " of " << touching
                       << " touching pairs were off the lists";
}

TEST(ContactLaws, BallsInFreeFlightNeverMissAContact3D) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
    check_flying_balls_never_miss_a_contact<Space3D>(seed);
}
TEST(ContactLaws, BallsInFreeFlightNeverMissAContact2D) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
    check_flying_balls_never_miss_a_contact<Plane2D>(seed);
}

// A grain flying off at 30 m/s with nothing near it asks for far fewer rebuilds than one
// per half skin of travel (skin = Rmin / 4 = 25 um): its clearance is what it may use.
TEST(ContactLaws, ABallInFreeFlightRebuildsTheListsRarely) {
  SimulationParams params = clean_params(0.3);
  params.local_damping = 0.0;
  Simulation<Space3D> sim(params);
  const double r = 0.1e-3;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      for (int c = 0; c < 4; ++c) sim.add_particle(2.0 * r * Vec3(a, b, c), r);
  const std::uint32_t grain = sim.add_particle(Vec3(0.3e-3, 0.3e-3, 1.2e-3), r);
  sim.step();
  sim.particles().v[grain] = Vec3(0.0, 0.0, 30.0);
  const std::int64_t before = sim.rebuilds();
  std::int64_t steps = 0;
  while (sim.particles().x[grain].z() < 6e-3) {
    sim.step();
    ++steps;
  }
  const double half_skins = (6e-3 - 1.2e-3) / (0.5 * 0.25 * r);
  EXPECT_LT(static_cast<double>(sim.rebuilds() - before), half_skins / 5.0)
      << steps << " steps, " << sim.rebuilds() - before << " rebuilds";
}

// A grain skimming a sheet of resting balls at 30 m/s, 1.2 skins clear of it: its
// clearance is the sheet, so with the skin alone it rebuilds every 0.6 skin of travel.
// A fast ball's lists reach further (mover_lookahead_steps), the sheet beside it is on
// them, and it rebuilds far less often. It touches nothing all along.
std::int64_t skimming_grain_rebuilds(double lookahead_steps) {
  SimulationParams params = clean_params(0.3);
  params.local_damping = 0.0;
  params.mover_lookahead_steps = lookahead_steps;
  Simulation<Space3D> sim(params);
  const double r = 0.1e-3, skin = 0.25 * r;
  for (int a = 0; a < 30; ++a)
    for (int b = 0; b < 3; ++b) sim.add_particle(2.02 * r * Vec3(a, b, 0.0), r);
  const std::uint32_t grain =
      sim.add_particle(Vec3(0.0, 2.02 * r, 2.0 * r + 1.2 * skin), r);  // over the middle row
  sim.step();
  sim.particles().v[grain] = Vec3(30.0, 0.0, 0.0);
  const std::int64_t before = sim.rebuilds();
  while (sim.particles().x[grain].x() < 25 * 2.02 * r) {
    sim.step();
    EXPECT_EQ(sim.particles().force[grain].norm(), 0.0) << "the grain touched the sheet";
  }
  EXPECT_NEAR(sim.particles().v[grain].x(), 30.0, 1e-9);
  return sim.rebuilds() - before;
}

TEST(ContactLaws, AFastGrainsListsReachBeyondTheSkin) {
  const std::int64_t skin_only = skimming_grain_rebuilds(0.0);
  const std::int64_t reaching = skimming_grain_rebuilds(200.0);
  const double travel = 25 * 2.02 * 0.1e-3, half_clearance = 0.6 * 0.25 * 0.1e-3;
  EXPECT_GT(static_cast<double>(skin_only), 0.6 * travel / half_clearance);
  EXPECT_LT(static_cast<double>(reaching), 0.3 * static_cast<double>(skin_only))
      << skin_only << " rebuilds with the skin alone, " << reaching << " reaching further";
}

TEST(ContactLaws, EveryOverlappingPairIsFound3D) {
  for (std::uint64_t seed = 1; seed <= 30; ++seed) check_all_overlaps_found<Space3D>(seed);
}
TEST(ContactLaws, EveryOverlappingPairIsFound2D) {
  for (std::uint64_t seed = 1; seed <= 30; ++seed) check_all_overlaps_found<Plane2D>(seed);
}

// --- objectivity --------------------------------------------------------------------

TEST(ContactLaws, ShearHistoryRotatesWithRigidlyRotatingPair3D) {
  // Build a shear force at rest (no slip: mu = 10), then turn the pair rigidly by 1 rad
  // about an oblique axis through a point off the pair. A rigid motion has zero
  // relative velocity at the contact point (vj - wj x n aj - vi - wi x n ai =
  // W x n (dist - ai - aj) = 0), so the force on j must simply turn with the pair:
  // F_k = R(k theta) F_0 with |Fs| and Fn unchanged. Each step is exact to second
  // order in theta = 2e-4 rad: after 5000 steps the error is ~ 5000 theta^2 = 2e-4.
  const double ri = 1e-3, rj = 1.6e-3, overlap = 2e-6, mu = 10.0;
  Simulation<Space3D> sim(clean_params(mu));
  const Vec3 xi0 = Vec3::Zero(), xj_rest(ri + rj - overlap, 0, 0);
  sim.add_particle(xi0, ri);
  sim.add_particle(xj_rest, rj);
  sim.step();
  const double dt = sim.dt();
  // Slide j along (0, 0.6, 0.8) by 2e-6 m in 100 steps: |Fs| = Ks 2e-6, Fn = Kn 2e-6,
  // |Fs| / Fn = 1/3, well below mu.
  const Vec3 slide_dir(0.0, 0.6, 0.8);
  const double u = 2e-6 / (100 * dt);
  Vec3 xj0 = xj_rest;
  for (int k = 1; k <= 100; ++k) {
    xj0 = xj_rest + u * dt * k * slide_dir;
    prescribe(sim, 0, xi0, Vec3::Zero());
    prescribe(sim, 1, xj0, u * slide_dir);
    sim.step();
  }
  const Vec3 f0 = sim.particles().force[1];
  const Vec3 n0 = (xj0 - xi0).normalized();
  const double fn0 = f0.dot(n0);
  const double fs0 = (f0 - fn0 * n0).norm();
  ASSERT_GT(fs0, 0.3 * fn0);

  const Vec3 axis = Vec3(0.3, 0.5, 0.8).normalized();
  const Vec3 centre(0.5e-3, -1e-3, 0.2e-3);
  const double theta = 2e-4;
  const Vec3 omega = theta / dt * axis;
  for (int k = 1; k <= 5000; ++k) {
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(theta * k, axis).toRotationMatrix();
    const Vec3 xi = centre + rot * (xi0 - centre);
    const Vec3 xj = centre + rot * (xj0 - centre);
    prescribe(sim, 0, xi, omega.cross(xi - centre), omega);
    prescribe(sim, 1, xj, omega.cross(xj - centre), omega);
    sim.step();
    if (k % 500 != 0) continue;
    const Vec3 f = sim.particles().force[1];
    const Vec3 n = (xj - xi).normalized();
    const double fn = f.dot(n);
    const double fs = (f - fn * n).norm();
    EXPECT_NEAR(fn, fn0, 1e-9 * fn0) << "step " << k;
    EXPECT_NEAR(fs, fs0, 1e-3 * fs0) << "step " << k;
    EXPECT_LT((f - rot * f0).norm(), 1e-3 * f0.norm()) << "step " << k;
  }
}

TEST(ContactLaws, ShearHistoryRotatesWithRigidlyRotatingPair2D) {
  // Same in the x-z plane, rotation about y: 1 rad in 5000 steps.
  const double r = 1e-3, overlap = 2e-6, mu = 10.0;
  Simulation<Plane2D> sim(clean_params(mu));
  const Vec3 xi0 = Vec3::Zero(), xj_rest(2 * r - overlap, 0, 0);
  sim.add_particle(xi0, r);
  sim.add_particle(xj_rest, r);
  sim.step();
  const double dt = sim.dt();
  const double u = 2e-6 / (100 * dt);
  Vec3 xj0 = xj_rest;
  for (int k = 1; k <= 100; ++k) {
    xj0 = xj_rest + Vec3(0, 0, u * dt * k);
    prescribe(sim, 0, xi0, Vec3::Zero());
    prescribe(sim, 1, xj0, Vec3(0, 0, u));
    sim.step();
  }
  const Vec3 f0 = sim.particles().force[1];
  const Vec3 n0 = (xj0 - xi0).normalized();
  const double fn0 = f0.dot(n0);
  const double fs0 = (f0 - fn0 * n0).norm();
  ASSERT_GT(fs0, 0.3 * fn0);
  const double theta = 2e-4;
  const Vec3 omega(0, theta / dt, 0);
  for (int k = 1; k <= 5000; ++k) {
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(theta * k, Vec3::UnitY()).toRotationMatrix();
    const Vec3 xi = rot * xi0, xj = rot * xj0;
    prescribe(sim, 0, xi, omega.cross(xi), omega);
    prescribe(sim, 1, xj, omega.cross(xj), omega);
    sim.step();
    if (k % 1000 != 0) continue;
    const Vec3 f = sim.particles().force[1];
    const Vec3 n = (xj - xi).normalized();
    const double fn = f.dot(n);
    EXPECT_NEAR(fn, fn0, 1e-9 * fn0);
    EXPECT_NEAR((f - fn * n).norm(), fs0, 1e-6 * fs0);
    EXPECT_LT((f - rot * f0).norm(), 1e-6 * f0.norm());
  }
}

TEST(ContactLaws, EvaluatorShearTurnsWithSpinAboutNormal) {
  // A pair spinning together about its own axis (twist of the contact plane): the
  // stored shear turns by w dt about n each step. 0.5 rad in 5000 steps.
  const double dt = 1e-7, w = 1e-4 / dt;
  const LinearContact law{1e7, 1e7 / 3, 10.0};
  const Vec3 n = Vec3::UnitX();
  const PairKinematics k = pair_kinematics(Vec3::Zero(), Vec3(2e-3 - 1e-6, 0, 0), 1e-3, 1e-3,
                                           Vec3::Zero(), Vec3::Zero(), w * n, w * n, dt);
  EXPECT_LT(k.velocity.norm(), 1e-12);  // spinning about the line of centres: no slip
  Vec3 shear(0, 2.0, 0);
  double fn = 0.0;
  for (int s = 0; s < 5000; ++s) law.evaluate(k, dt, shear, fn);
  const Vec3 expected = 2.0 * Vec3(0, std::cos(0.5), std::sin(0.5));
  EXPECT_NEAR(shear.norm(), 2.0, 2.0 * 1e-4);  // first-order turn: |.| grows by N (w dt)^2 / 2
  EXPECT_LT((shear - expected).norm(), 2.0 * 1e-3);
}

}  // namespace
}  // namespace rockcut
