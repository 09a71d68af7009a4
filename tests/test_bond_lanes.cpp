// The bonded-pair kernel runs the pair laws over batches of lanes; each lane must give
// what the laws give one pair at a time with Vec3 (the engine's reference path, used
// by the hand-derived tests), to rounding, for touching and separated pairs, slipping
// contacts, intact, breaking and broken bonds, in 3D and 2D.
#include <gtest/gtest.h>

#include <cmath>

#include "core/base/random.h"
#include "core/engine/bond_lanes.h"
#include "core/engine/dimension.h"

namespace rockcut {
namespace {

constexpr double kBondModulus = 16e9, kContactModulus = 4e9;

Vec3 random_vector(Rng& rng, double scale) {
  return scale * Vec3(rng.normal(), rng.normal(), rng.normal());
}

struct PairInput {
  Vec3 xi, xj, vi, vj, wi, wj;
  double ri, rj, rb;
  BondState state;
  Vec3 contact_shear;
  ParallelBond law;
  double kn, ks, tensile, shear;
  bool intact;
};

struct PairResult {
  Vec3 force, moment_i, moment_j, contact_shear;
  BondState state;
  BondMode mode;
};

PairInput random_pair(Rng& rng, bool plane) {
  PairInput p;
  p.ri = rng.uniform(0.1e-3, 0.3e-3);
  p.rj = rng.uniform(0.1e-3, 0.3e-3);
  const Vec3 n = random_vector(rng, 1.0).normalized();
  const double overlap = rng.uniform(-0.03, 0.05) * std::min(p.ri, p.rj);  // some apart
  p.xi = random_vector(rng, 1e-3);
  p.xj = p.xi + (p.ri + p.rj - overlap) * n;
  p.vi = random_vector(rng, 0.1);
  p.vj = random_vector(rng, 0.1);
  p.wi = random_vector(rng, 300.0);
  p.wj = random_vector(rng, 300.0);
  p.state.normal_force = rng.normal() * 0.5;
  p.state.shear_force = random_vector(rng, 0.3);
  p.state.twist = rng.normal() * 2e-5;
  p.state.bending = random_vector(rng, 2e-5);
  p.contact_shear = random_vector(rng, 0.3);  // often beyond mu Fn: slips
  p.rb = rng.uniform(0.5, 1.0) * std::min(p.ri, p.rj);
  p.law = plane ? ParallelBond::make<Plane2D>(kBondModulus, 4.0, p.rb, p.ri, p.rj)
                : ParallelBond::make<Space3D>(kBondModulus, 4.0, p.rb, p.ri, p.rj);
  p.kn = plane ? Plane2D::contact_stiffness(kContactModulus, p.ri, p.rj)
               : Space3D::contact_stiffness(kContactModulus, p.ri, p.rj);
  p.ks = p.kn / 3.0;
  // Strengths around the stresses drawn above: about half the bonds break.
  p.tensile = rng.uniform(0.0, 2.0) * std::abs(p.state.normal_force) / p.law.area;
  p.shear = rng.uniform(0.0, 2.0) * p.state.shear_force.norm() / p.law.area;
  p.intact = rng.uniform() < 0.85;
  return p;
}

// The engine's step for one bonded pair, written with Vec3.
PairResult scalar_pair(const PairInput& p, double dt, double mu) {
  PairResult r;
  const PairKinematics kin = pair_kinematics(p.xi, p.xj, p.ri, p.rj, p.vi, p.vj, p.wi, p.wj, dt);
  r.contact_shear = p.contact_shear;
  double fn;
  Vec3 f = LinearContact{p.kn, p.ks, mu}.evaluate(kin, dt, r.contact_shear, fn);
  Vec3 m = Vec3::Zero();
  r.state = p.state;
  r.mode = p.intact ? BondMode::Intact : BondMode::Tension;
  if (p.intact) {
    Vec3 mb;
    const Vec3 fb = p.law.evaluate(kin, dt, r.state, mb);
    r.mode = p.law.failure(r.state, p.tensile, p.shear);
    if (r.mode == BondMode::Intact) {
      f += fb;
      m = mb;
    } else {
      r.state = BondState{};
    }
  } else {
    r.state = BondState{};
  }
  const Vec3 nxf = kin.normal.cross(f);
  r.force = f;
  r.moment_i = -kin.arm_i * nxf - m;
  r.moment_j = -kin.arm_j * nxf + m;
  return r;
}

void expect_close(const Vec3& a, const Vec3& b, double scale, const char* what, int lane) {
  EXPECT_LE((a - b).norm(), 1e-11 * (scale + b.norm())) << what << ", lane " << lane;
}

// The laws the lanes compute from the radii are those the scalar path is given.
template <class Dim>
void match_the_scalar_laws_pair_by_pair(std::uint64_t seed) {
  Rng rng(seed);
  const double dt = 2e-8, mu = 0.5;
  const BondedPairLaws laws{kBondModulus, 4.0, kContactModulus, 3.0, mu};
  int broke = 0, slipped = 0, apart = 0;
  for (int batch = 0; batch < 100; ++batch) {
    PairInput in[kBondBatch];
    BondBlock block;
    PairLanes lanes;
    for (std::size_t l = 0; l < kBondBatch; ++l) {
      PairInput& p = in[l];
      p = random_pair(rng, Dim::kDim == 2);
      set_lane(lanes.xi, l, p.xi);
      set_lane(lanes.xj, l, p.xj);
      set_lane(lanes.vi, l, p.vi);
      set_lane(lanes.vj, l, p.vj);
      set_lane(lanes.wi, l, p.wi);
      set_lane(lanes.wj, l, p.wj);
      lanes.ri[l] = p.ri;
      lanes.rj[l] = p.rj;
      // A broken bond's state is zero, as the engine keeps it.
      const BondState st = p.intact ? p.state : BondState{};
      block.normal_force[l] = st.normal_force;
      block.twist[l] = st.twist;
      set_lane(block.shear_force, l, st.shear_force);
      set_lane(block.bending, l, st.bending);
      set_lane(block.contact_shear, l, p.contact_shear);
      block.bond_radius[l] = p.rb;
      block.tensile_strength[l] = p.tensile;
      block.shear_strength[l] = p.shear;
      block.intact[l] = p.intact ? 1 : 0;
    }
    evaluate_bond_lanes<Dim>(block, lanes, dt, laws);
    for (std::size_t l = 0; l < kBondBatch; ++l) {
      const int lane_id = static_cast<int>(l);
      const PairResult want = scalar_pair(in[l], dt, mu);
      const BondMode got_mode = lanes.failed[l] != 0
                                    ? static_cast<BondMode>(lanes.failed[l])
                                    : (in[l].intact ? BondMode::Intact : BondMode::Tension);
      EXPECT_EQ(got_mode, want.mode) << "lane " << l;
      EXPECT_EQ(block.intact[l] != 0, want.mode == BondMode::Intact) << "lane " << l;
      if (in[l].intact && want.mode != BondMode::Intact) ++broke;
      if (in[l].xj.norm() > 0 && (in[l].xj - in[l].xi).norm() > in[l].ri + in[l].rj) ++apart;
      if (want.contact_shear.norm() < 0.999 * in[l].contact_shear.norm()) ++slipped;
      // The scales of the inputs (forces ~0.3 N, moments ~2e-5 N m): cancellation between
      // them leaves rounding of that size, far below any error in a law.
      const double fscale = 1.0, mscale = 1e-4;
      expect_close(to_vec3(lanes.force, l), want.force, fscale, "force", lane_id);
      expect_close(to_vec3(lanes.moment_i, l), want.moment_i, mscale, "moment on i", lane_id);
      expect_close(to_vec3(lanes.moment_j, l), want.moment_j, mscale, "moment on j", lane_id);
      expect_close(to_vec3(block.contact_shear, l), want.contact_shear, fscale, "contact shear",
                   lane_id);
      expect_close(to_vec3(block.shear_force, l), want.state.shear_force, fscale, "bond shear",
                   lane_id);
      expect_close(to_vec3(block.bending, l), want.state.bending, mscale, "bending", lane_id);
      EXPECT_NEAR(block.normal_force[l], want.state.normal_force,
                  1e-11 * (fscale + std::abs(want.state.normal_force)))
          << "lane " << l;
      EXPECT_NEAR(block.twist[l], want.state.twist, 1e-11 * (mscale + std::abs(want.state.twist)))
          << "lane " << l;
    }
  }
  // The draw covers every branch of the laws.
  EXPECT_GT(broke, 150);
  EXPECT_GT(apart, 100);
  EXPECT_GT(slipped, 150);
}

TEST(BondLanes, MatchTheScalarLawsPairByPair3D) {
  match_the_scalar_laws_pair_by_pair<Space3D>(2026);
}
TEST(BondLanes, MatchTheScalarLawsPairByPair2D) {
  match_the_scalar_laws_pair_by_pair<Plane2D>(2027);
}

}  // namespace
}  // namespace rockcut
