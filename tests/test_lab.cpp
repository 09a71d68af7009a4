// The virtual lab on tiny specimens, the Mohr-Coulomb fit on exact circles, and the
// calibration's bookkeeping. The long lab runs live in docs/lab.md.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "core/lab/calibration.h"
#include "core/lab/lab.h"
#include "core/lab/mohr_coulomb.h"
#include "core/rock/material.h"

namespace rockcut {
namespace {

std::string temp_cache(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("rockcut-lab-" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

LabOptions tiny_2d(const std::string& cache) {
  LabOptions o;
  o.size = 5e-3;  // about 150 disks
  o.cache_dir = cache;
  o.threads = 2;
  return o;
}

TEST(Lab, UnconfinedTestOfTiny2dSpecimenFailsBrittleWithSaneModulus) {
  const Material m = load_material("vosges-2d");
  const LabResult r = run_lab_test(m, tiny_2d(temp_cache("ucs")));
  EXPECT_EQ(r.test, "ucs");
  EXPECT_EQ(r.behaviour, "brittle");
  EXPECT_GT(r.peak_stress, 5e6);
  EXPECT_LT(r.peak_stress, 500e6);
  // The modulus of a bonded disk packing sits between a fraction of the grain and
  // cement moduli and their sum.
  EXPECT_GT(r.young_modulus, 0.1 * m.bond_modulus);
  EXPECT_LT(r.young_modulus, m.bond_modulus + m.contact_modulus);
  EXPECT_GT(r.cracks_tension + r.cracks_shear, 0u);
  EXPECT_EQ(r.curve.col("axial_strain").values.size(), r.curve.col("axial_stress").values.size());
  EXPECT_DOUBLE_EQ(r.strain_rate, default_closing_speed(2) / 5e-3);
}

TEST(Lab, DefaultRateHoldsThePlatenSpeedWhateverTheSize) {
  // The reference sizes load at the rates the cards were calibrated at.
  EXPECT_DOUBLE_EQ(default_strain_rate(3, default_lab_size(3)), 20.0);
  EXPECT_DOUBLE_EQ(default_strain_rate(2, default_lab_size(2)), 20.0);
  // Twice the size, half the strain rate: the same wave transits until the peak.
  EXPECT_DOUBLE_EQ(default_strain_rate(3, 20e-3), 10.0);
  EXPECT_DOUBLE_EQ(default_strain_rate(2, 30e-3), 10.0);
}

TEST(Lab, ResultDoesNotDependOnThreadCount) {
  const Material m = load_material("vosges-2d");
  const std::string cache = temp_cache("threads");
  LabOptions one = tiny_2d(cache), two = tiny_2d(cache);
  one.threads = 1;
  one.max_strain = two.max_strain = 0.004;
  const LabResult a = run_lab_test(m, one), b = run_lab_test(m, two);
  EXPECT_EQ(a.peak_stress, b.peak_stress);
  EXPECT_EQ(a.cracks_tension, b.cracks_tension);
  EXPECT_EQ(a.cracks_shear, b.cracks_shear);
  EXPECT_EQ(a.steps, b.steps);
}

TEST(Lab, TriaxialServoHoldsTheConfiningStress) {
  const Material m = load_material("vosges-2d");
  LabOptions o = tiny_2d(temp_cache("triaxial"));
  o.sigma3 = 10e6;
  o.max_strain = 0.006;
  const LabResult r = run_lab_test(m, o);
  EXPECT_EQ(r.test, "triaxial");
  const auto& lateral = r.curve.col("lateral_stress").values;  // MPa
  ASSERT_GT(lateral.size(), 10u);
  double mean = 0.0;
  for (double s : lateral) mean += s;
  mean /= static_cast<double>(lateral.size());
  EXPECT_NEAR(mean, 10.0, 0.5);
  EXPECT_GT(r.peak_stress, o.sigma3);
}

TEST(Lab, RefusesNegativeConfinement) {
  LabOptions o;
  o.sigma3 = -1e6;
  EXPECT_THROW(run_lab_test(load_material("vosges-2d"), o), std::invalid_argument);
}

// sigma1 = 2 c cos(phi) / (1 - sin(phi)) + sigma3 (1 + sin(phi)) / (1 - sin(phi)).
double mohr_coulomb_sigma1(double c, double phi_deg, double s3) {
  const double p = phi_deg * std::numbers::pi / 180.0;
  return 2.0 * c * std::cos(p) / (1.0 - std::sin(p)) +
         s3 * (1.0 + std::sin(p)) / (1.0 - std::sin(p));
}

TEST(MohrCoulomb, RecoversCohesionAndFrictionFromExactCircles) {
  // The study's 3D envelope: (14.9 MPa, 46.2 deg), (24.9, 31.6), (36.9, 24.1).
  const double c[3] = {14.9e6, 24.9e6, 36.9e6}, phi[3] = {46.2, 31.6, 24.1};
  std::vector<double> s3, s1;
  for (double s : {0.0, 2.0e6, 5e6}) {
    s3.push_back(s);
    s1.push_back(mohr_coulomb_sigma1(c[0], phi[0], s));
  }
  for (double s : {10e6, 20e6}) {
    s3.push_back(s);
    s1.push_back(mohr_coulomb_sigma1(c[1], phi[1], s));
  }
  for (double s : {40e6, 50e6, 70e6}) {
    s3.push_back(s);
    s1.push_back(mohr_coulomb_sigma1(c[2], phi[2], s));
  }
  // Each segment gets only its own points: boundaries are not shared here.
  const auto segs = fit_mohr_coulomb(s3, s1, {0.0, 5e6, 5.1e6, 20e6, 40e6, 70e6});
  ASSERT_EQ(segs.size(), 5u);
  EXPECT_NEAR(segs[0].cohesion, c[0], 1e-3);
  EXPECT_NEAR(segs[0].friction_angle_deg, phi[0], 1e-9);
  EXPECT_NEAR(segs[2].cohesion, c[1], 1e-3);
  EXPECT_NEAR(segs[2].friction_angle_deg, phi[1], 1e-9);
  EXPECT_NEAR(segs[4].cohesion, c[2], 1e-3);
  EXPECT_NEAR(segs[4].friction_angle_deg, phi[2], 1e-9);
  EXPECT_FALSE(segs[1].note.empty());  // one test only between 5 and 5.1 MPa
}

TEST(MohrCoulomb, SaysSoWhenStrengthDoesNotGrowWithConfinement) {
  const auto segs = fit_mohr_coulomb({0.0, 10e6}, {100e6, 95e6}, {0.0, 10e6});
  ASSERT_EQ(segs.size(), 1u);
  EXPECT_NE(segs[0].note.find("slope"), std::string::npos);
}

TEST(Calibration, MultipliersScaleModuliStrengthsAndShear) {
  const Material m = load_material("pfc-vosges-3d");
  const Material s = scaled_material(m, 2.0, 3.0, 0.5);
  EXPECT_DOUBLE_EQ(s.contact_modulus, 2.0 * m.contact_modulus);
  EXPECT_DOUBLE_EQ(s.bond_modulus, 2.0 * m.bond_modulus);
  EXPECT_DOUBLE_EQ(s.bond_tensile.mean, 3.0 * m.bond_tensile.mean);
  EXPECT_DOUBLE_EQ(s.bond_tensile.std, 3.0 * m.bond_tensile.std);
  EXPECT_DOUBLE_EQ(s.bond_shear.mean, 1.5 * m.bond_shear.mean);
  EXPECT_DOUBLE_EQ(s.bond_shear.std, 1.5 * m.bond_shear.std);
  EXPECT_DOUBLE_EQ(s.friction, m.friction);
}

// A specimen whose UCS test has no elastic stretch (a packing seated far above the rock's
// strength bursts against the platens) stops the calibration with a reason, before the
// proportional step scales the card by E_target / 0.
TEST(Calibration, AStartCardWithNoElasticResponseIsRefusedByName) {
  Material m = load_material("pfc-vosges-2d");
  m.seating_stress = 300e6;
  CalibrationOptions o;
  o.lab = tiny_2d(temp_cache("burst"));
  o.max_evaluations = 3;
  const LabResult ucs = run_lab_test(m, o.lab);
  ASSERT_EQ(ucs.young_modulus, 0.0)
      << "the burst did not happen: peak at strain " << ucs.strain_at_peak;
  try {
    calibrate(m, load_target("lab-vosges"), o);
    FAIL() << "calibrated a card with no elastic response";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'pfc-vosges-2d' gives no elastic response"),
              std::string::npos)
        << e.what();
  }
}

TEST(Calibration, ShippedTargetIsTheLabData) {
  const CalibrationTarget t = load_target("lab-vosges");
  EXPECT_DOUBLE_EQ(t.ucs, 71e6);
  EXPECT_DOUBLE_EQ(t.young_modulus, 8.668e9);
  EXPECT_DOUBLE_EQ(t.sigma3, 20e6);
  EXPECT_DOUBLE_EQ(t.confined_peak, 148e6);
  EXPECT_THROW(load_target("no-such-target"), std::runtime_error);
}

TEST(Calibration, ShippedCardsCarryTheirProvenanceAndMeetTheTargets) {
  // The achieved numbers are measured by `rockcut calibrate`; the card records them.
  for (const char* name : {"vosges-3d", "vosges-2d"}) {
    const Material m = load_material(name);
    ASSERT_TRUE(m.provenance.count("achieved")) << name;
    EXPECT_EQ(m.provenance.at("within_tolerance"), "yes") << name;
  }
}

}  // namespace
}  // namespace rockcut
