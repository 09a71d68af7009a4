// Specimen generation (brief section 3): radius expansion to the target porosity, no
// floaters, bonds on every contact within the gap tolerance, reproducible from the seed
// on any thread count, coarser size zones, build-once cache.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "core/cutting/cutting.h"
#include "core/engine/specimen.h"
#include "core/rock/material.h"
#include "core/rock/specimen_generation.h"
#include "core/rock/specimen_io.h"

namespace rockcut {
namespace {

namespace fs = std::filesystem;

// The shipped cards with the radii scaled down (the brief allows it) so that the tiny
// boxes hold ~100-150 balls: 2D x0.6 (0.06-0.18 mm) in 3 x 3 mm, 3D x0.7 (0.07-0.21 mm)
// in a 1.5 mm cube.
Material card(int dim) {
  Material m = load_material(dim == 3 ? "pfc-vosges-3d" : "pfc-vosges-2d");
  const double shrink = dim == 3 ? 0.7 : 0.6;
  m.radius_min *= shrink;
  m.radius_max *= shrink;
  return m;
}

SpecimenSpec box_spec(int dim, std::uint64_t seed) {
  SpecimenSpec s;
  s.dim = dim;
  s.box_lo = Vec3::Zero();
  s.box_hi = dim == 3 ? Vec3::Constant(1.5e-3) : Vec3(3e-3, 0.0, 3e-3);
  s.seed = seed;
  return s;
}

struct Generated {
  Specimen specimen;
  GenerationReport report;
};

// Each configuration is generated once for the whole suite.
const Generated& generated(int dim, std::uint64_t seed, int threads) {
  static std::map<std::tuple<int, std::uint64_t, int>, Generated> cache;
  const auto key = std::make_tuple(dim, seed, threads);
  auto it = cache.find(key);
  if (it == cache.end()) {
    Generated g;
    g.specimen = generate_specimen(card(dim), box_spec(dim, seed), threads, &g.report);
    it = cache.emplace(key, std::move(g)).first;
  }
  return it->second;
}

double ball_volume(int dim, double r) {
  return dim == 3 ? 4.0 / 3.0 * std::numbers::pi * r * r * r : std::numbers::pi * r * r;
}

double gap(const Specimen& s, std::uint32_t i, std::uint32_t j) {
  return (s.position[j] - s.position[i]).norm() - s.radius[i] - s.radius[j];
}

class Generation : public ::testing::TestWithParam<int> {};  // parameter: dim

TEST_P(Generation, PorosityAfterGrowthIsTheTarget) {
  const int dim = GetParam();
  const Generated& g = generated(dim, 1, 1);
  const Material m = card(dim);
  EXPECT_DOUBLE_EQ(g.report.porosity_target, m.porosity);
  EXPECT_NEAR(g.report.porosity_after_growth, m.porosity, 0.01 * m.porosity);
  // The reported porosity is 1 - ball volume / box volume of the specimen (2D: disks of
  // thickness 1 m in the x-z box; 3D: spheres in the cube).
  const Specimen& s = g.specimen;
  double solid = 0.0;
  for (double r : s.radius) solid += ball_volume(dim, r);
  const double box = dim == 3 ? std::pow(1.5e-3, 3) : 3e-3 * 3e-3;
  EXPECT_NEAR(s.porosity, 1.0 - solid / box, 1e-12);
  EXPECT_NEAR(g.report.porosity, s.porosity, 1e-12);
  EXPECT_GE(s.porosity, m.porosity - 1e-9);  // seating only shrinks the grown radii
  EXPECT_LT(s.porosity, 1.0);
  EXPECT_EQ(g.report.balls, s.size());
  EXPECT_EQ(g.report.bonds, s.bonds.size());
  EXPECT_GT(s.size(), 60u);
  EXPECT_LT(s.size(), 400u);
  EXPECT_EQ(s.dim, dim);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.zone.size(), s.size());
  // Radii stay in the card's range, give or take the volume scaling and the seating.
  for (double r : s.radius) {
    EXPECT_GT(r, 0.8 * m.radius_min);
    EXPECT_LT(r, 1.1 * m.radius_max);
  }
  // Every ball inside the box.
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_GE(s.position[k].x(), 0.0);
    EXPECT_GE(s.position[k].z(), 0.0);
    EXPECT_LE(s.position[k].x(), dim == 3 ? 1.5e-3 : 3e-3);
    EXPECT_LE(s.position[k].z(), dim == 3 ? 1.5e-3 : 3e-3);
    if (dim == 2) {
      EXPECT_EQ(s.position[k].y(), 0.0);
    }
  }
}

TEST_P(Generation, NoFloaters) {
  // Every ball keeps at least 3 (3D) / 2 (2D) bonds or contacts.
  const int dim = GetParam();
  const Specimen& s = generated(dim, 1, 1).specimen;
  std::vector<std::set<std::uint32_t>> partners(s.size());
  for (const BondRecord& b : s.bonds) {
    partners[b.i].insert(b.j);
    partners[b.j].insert(b.i);
  }
  for (std::uint32_t i = 0; i < s.size(); ++i)
    for (std::uint32_t j = i + 1; j < s.size(); ++j)
      if (gap(s, i, j) < 0.0) {
        partners[i].insert(j);
        partners[j].insert(i);
      }
  // The box walls count as contacts (as in PFC): a ball seated on a wall is held.
  const double tol = card(dim).bond_gap_tolerance;
  const std::size_t min_partners = dim == 3 ? 3 : 2;
  for (std::uint32_t i = 0; i < s.size(); ++i) {
    std::size_t walls = 0;
    for (int a = 0; a < 3; ++a) {
      if (dim == 2 && a == 1) continue;
      if (s.position[i][a] - s.radius[i] - s.box_lo[a] <= tol) ++walls;
      if (s.box_hi[a] - s.position[i][a] - s.radius[i] <= tol) ++walls;
    }
    EXPECT_GE(partners[i].size() + walls, min_partners) << "ball " << i << " is a floater";
  }
}

TEST_P(Generation, BondsOnEveryContactWithinTheGapTolerance) {
  const int dim = GetParam();
  const Specimen& s = generated(dim, 1, 1).specimen;
  const Material m = card(dim);
  ASSERT_FALSE(s.bonds.empty());
  std::set<std::pair<std::uint32_t, std::uint32_t>> bonded;
  for (const BondRecord& b : s.bonds) {
    ASSERT_LT(b.i, s.size());
    ASSERT_LT(b.j, s.size());
    EXPECT_LT(b.i, b.j);
    EXPECT_TRUE(bonded.insert({b.i, b.j}).second) << "duplicate bond " << b.i << "-" << b.j;
    EXPECT_LE(gap(s, b.i, b.j), m.bond_gap_tolerance * (1 + 1e-9));
    // Rb = lambda min(Ri, Rj).
    EXPECT_DOUBLE_EQ(b.radius, m.bond_radius_multiplier * std::min(s.radius[b.i], s.radius[b.j]));
    // The card resamples negative draws.
    EXPECT_GE(b.tensile_strength, 0.0);
    EXPECT_GE(b.shear_strength, 0.0);
  }
  // And the converse: every pair closer than the tolerance carries a bond.
  for (std::uint32_t i = 0; i < s.size(); ++i)
    for (std::uint32_t j = i + 1; j < s.size(); ++j)
      if (gap(s, i, j) <= m.bond_gap_tolerance * (1 - 1e-9)) {
        EXPECT_TRUE(bonded.count({i, j})) << "unbonded contact " << i << "-" << j;
      }
  // Strength draws scatter about the card's means (resampled: above them).
  double sum_t = 0.0;
  for (const BondRecord& b : s.bonds) sum_t += b.tensile_strength;
  EXPECT_GT(sum_t / s.bonds.size(), 0.5 * m.bond_tensile.mean);
}

void expect_identical(const Specimen& a, const Specimen& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a.position[k], b.position[k]) << "ball " << k;
    ASSERT_EQ(a.radius[k], b.radius[k]) << "ball " << k;
    ASSERT_EQ(a.zone[k], b.zone[k]) << "ball " << k;
  }
  ASSERT_EQ(a.bonds.size(), b.bonds.size());
  for (std::size_t k = 0; k < a.bonds.size(); ++k) {
    EXPECT_EQ(a.bonds[k].i, b.bonds[k].i);
    EXPECT_EQ(a.bonds[k].j, b.bonds[k].j);
    EXPECT_EQ(a.bonds[k].radius, b.bonds[k].radius);
    EXPECT_EQ(a.bonds[k].tensile_strength, b.bonds[k].tensile_strength);
    EXPECT_EQ(a.bonds[k].shear_strength, b.bonds[k].shear_strength);
  }
  EXPECT_EQ(a.porosity, b.porosity);
  EXPECT_EQ(a.key, b.key);
}

TEST_P(Generation, SameSeedSameSpecimenOnAnyThreadCount) {
  const int dim = GetParam();
  const Specimen& a = generated(dim, 1, 1).specimen;
  // Regenerated from scratch (not the suite's copy), and on two threads.
  const Specimen again = generate_specimen(card(dim), box_spec(dim, 1), 1);
  expect_identical(a, again);
  expect_identical(a, generated(dim, 1, 2).specimen);
}

TEST_P(Generation, AnotherSeedAnotherSpecimen) {
  const int dim = GetParam();
  const Specimen& a = generated(dim, 1, 1).specimen;
  const Specimen& b = generated(dim, 2, 1).specimen;
  EXPECT_NE(a.key, b.key);
  bool differs = a.size() != b.size();
  for (std::size_t k = 0; !differs && k < a.size(); ++k)
    differs = a.position[k] != b.position[k] || a.radius[k] != b.radius[k];
  EXPECT_TRUE(differs);
  // Same statistics though: the same target porosity after growth.
  EXPECT_NEAR(generated(dim, 2, 1).report.porosity_after_growth, card(dim).porosity,
              0.01 * card(dim).porosity);
}

INSTANTIATE_TEST_SUITE_P(Generation, Generation, ::testing::Values(2, 3),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::to_string(info.param) + "D";
                         });

// A late large ball that found no room in 200 random tries used to be put down where the
// last try fell, overlapping its neighbours, and the growth then blew up (the quick 3D
// block of a 60 deg side-rake cut, seed 2: a ball at 523 m/s in step 7). It keeps
// trying now, and the packing grows and settles.
// The card's seating stress: the radii are scaled until the packing carries it, so a
// higher one is a denser packing (the overlaps the bonds then lock in), and another
// specimen in the cache.
TEST(GenerationSeating, AHigherSeatingStressPacksDenser) {
  const Generated& loose = generated(3, 1, 1);
  EXPECT_NEAR(loose.report.seating_stress, kDefaultSeatingStress, 0.2 * kDefaultSeatingStress);
  Material dense = card(3);
  dense.seating_stress = 30.0e6;
  GenerationReport report;
  const Specimen s = generate_specimen(dense, box_spec(3, 1), 1, &report);
  EXPECT_NEAR(report.seating_stress, 30.0e6, 0.2 * 30.0e6);
  EXPECT_LT(s.porosity, loose.specimen.porosity - 0.005);
  EXPECT_GE(s.porosity, dense.porosity - 1e-9);  // still no denser than the growth target
  EXPECT_NE(box_spec(3, 1).fingerprint(dense), box_spec(3, 1).fingerprint(card(3)));
  // The mean overlap of touching pairs grows with the stress they carry.
  auto mean_overlap = [](const Specimen& x) {
    double sum = 0.0;
    int n = 0;
    for (const BondRecord& b : x.bonds) {
      const double g = gap(x, b.i, b.j);
      if (g < 0.0) {
        sum -= g;
        ++n;
      }
    }
    return n > 0 ? sum / n : 0.0;
  };
  EXPECT_GT(mean_overlap(s), 5.0 * mean_overlap(loose.specimen));
}

TEST(GenerationPlacement, ALateLargeBallIsNotPutDownOverlapping) {
  CutJob job;
  job.material = load_material("vosges-3d");
  job.cutter.side_rake_deg = 60.0;
  job.seed = 2;
  const CutBlock b = plan_cut_block(job);
  GenerationReport report;
  Specimen s;
  ASSERT_NO_THROW(s = generate_specimen(b.material, b.spec, 1, &report));
  EXPECT_GT(s.size(), 300U);
  EXPECT_NEAR(report.porosity_after_growth, b.material.porosity, 0.01 * b.material.porosity);
}

TEST(GenerationZones, CoarserRadiiInTheLowerZone) {
  // 2D 4 x 4 mm, lower half x2 radii (0.12-0.36 mm), upper half the card's (0.06-0.18 mm):
  // the lower zone's mean radius is about twice the upper's and its balls sit lower.
  const Material m = card(2);
  SpecimenSpec spec;
  spec.dim = 2;
  spec.box_lo = Vec3::Zero();
  spec.box_hi = Vec3(4e-3, 0.0, 4e-3);
  spec.seed = 3;
  spec.zones = {{2e-3, 4e-3, 1.0}, {0.0, 2e-3, 2.0}};  // zone 0 upper, zone 1 lower
  GenerationReport report;
  const Specimen s = generate_specimen(m, spec, 1, &report);
  EXPECT_NEAR(report.porosity_after_growth, m.porosity, 0.01 * m.porosity);
  double sum_r[2] = {0, 0}, sum_z[2] = {0, 0};
  double min_r[2] = {1, 1}, max_r[2] = {0, 0};
  int count[2] = {0, 0};
  double r_low = 0, r_high = 0;
  int n_low = 0, n_high = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const int z = s.zone[k];
    ASSERT_TRUE(z == 0 || z == 1);
    sum_r[z] += s.radius[k];
    sum_z[z] += s.position[k].z();
    min_r[z] = std::min(min_r[z], s.radius[k]);
    max_r[z] = std::max(max_r[z], s.radius[k]);
    ++count[z];
    if (s.position[k].z() < 2e-3) {
      r_low += s.radius[k];
      ++n_low;
    } else {
      r_high += s.radius[k];
      ++n_high;
    }
  }
  ASSERT_GT(count[0], 20);
  ASSERT_GT(count[1], 5);
  // Equal solid area in each half: ~4x as many fine balls as coarse ones.
  EXPECT_GT(count[0], 2 * count[1]);
  const double ratio = (sum_r[1] / count[1]) / (sum_r[0] / count[0]);
  EXPECT_GT(ratio, 1.6);
  EXPECT_LT(ratio, 2.4);
  EXPECT_GT(min_r[1], 0.8 * 2.0 * m.radius_min);
  EXPECT_LT(max_r[0], 1.1 * m.radius_max);
  EXPECT_LT(sum_z[1] / count[1], sum_z[0] / count[0]);
  EXPECT_LT(sum_z[1] / count[1], 2e-3);
  EXPECT_GT(sum_z[0] / count[0], 2e-3);
  ASSERT_GT(n_low, 0);
  ASSERT_GT(n_high, 0);
  EXPECT_GT(r_low / n_low, 1.5 * (r_high / n_high));
}

class GenerationCache : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rockcut_generation_cache_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  fs::path dir_;
};

TEST_F(GenerationCache, BuildsOnceThenLoads) {
  const Material m = card(2);
  const SpecimenSpec spec = box_spec(2, 1);
  bool was_cached = true;
  const Specimen first = cached_or_generated(m, spec, 1, dir_.string(), &was_cached);
  EXPECT_FALSE(was_cached);
  const std::string key = hash_key(spec.fingerprint(m));
  EXPECT_EQ(first.key, key);
  EXPECT_TRUE(fs::exists(dir_ / (key + ".h5")));
  const Specimen second = cached_or_generated(m, spec, 1, dir_.string(), &was_cached);
  EXPECT_TRUE(was_cached);
  expect_identical(first, second);
  // It is the specimen generate_specimen makes.
  expect_identical(first, generated(2, 1, 1).specimen);
  // Another seed is another key: built, not loaded.
  const Specimen other = cached_or_generated(m, box_spec(2, 2), 1, dir_.string(), &was_cached);
  EXPECT_FALSE(was_cached);
  EXPECT_NE(other.key, key);
  // The packing is geometry: a card that differs only in stiffness or cement shares it
  // (loaded, not rebuilt) and gets its own bond strengths drawn on it.
  Material cement = m;
  cement.contact_modulus *= 2;
  cement.bond_tensile.mean *= 2;
  EXPECT_EQ(hash_key(spec.fingerprint(cement)), key);
  const Specimen shared = cached_or_generated(cement, spec, 1, dir_.string(), &was_cached);
  EXPECT_TRUE(was_cached);
  ASSERT_EQ(shared.size(), first.size());
  EXPECT_EQ(shared.position, first.position);
  ASSERT_EQ(shared.bonds.size(), first.bonds.size());
  double mean_first = 0.0, mean_shared = 0.0;
  for (std::size_t k = 0; k < first.bonds.size(); ++k) {
    EXPECT_EQ(shared.bonds[k].i, first.bonds[k].i);
    EXPECT_EQ(shared.bonds[k].j, first.bonds[k].j);
    mean_first += first.bonds[k].tensile_strength / first.bonds.size();
    mean_shared += shared.bonds[k].tensile_strength / first.bonds.size();
  }
  EXPECT_GT(mean_shared, 1.3 * mean_first);
  // What shapes the packing is another key: other radii.
  Material finer = m;
  finer.radius_min *= 0.9;
  EXPECT_NE(hash_key(spec.fingerprint(finer)), key);
}

}  // namespace
}  // namespace rockcut
