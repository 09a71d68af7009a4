// Material cards: shipped values, exact round trip, refusals with file:line, lookup.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "core/rock/material.h"

namespace rockcut {
namespace {

namespace fs = std::filesystem;

// A valid card; the refusal tests break one line of it at a time.
const char* const kCard = R"(name: test-card
dim: 3
grain:
  density_kg_m3: 2650
  radius_min_mm: 0.1
  radius_ratio: 3
  contact_modulus_gpa: 4
  kn_ks: 3
  friction: 4
cement:
  radius_multiplier: 1
  modulus_gpa: 16
  kn_ks: 4
  tensile_strength_mpa: {mean: 25, std: 70}
  shear_strength_mpa: {mean: 130, std: 60}
  negative_draw: resample
packing:
  porosity: 0.2
damping:
  local: 0.7
)";

// Replaces the first occurrence of `from` in `text` (which must be there).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

// 1-based line of the first occurrence of `needle`.
int line_of(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  EXPECT_NE(pos, std::string::npos) << needle;
  int line = 1;
  for (std::size_t i = 0; i < pos && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

// Parses `text` as "bad.yaml", expects a MaterialError and returns its message.
std::string error_of(const std::string& text) {
  try {
    parse_material(text, "materials/bad.yaml");
  } catch (const MaterialError& e) {
    return e.what();
  }
  ADD_FAILURE() << "card was accepted:\n" << text;
  return "";
}

void expect_refused(const std::string& text, int line, const std::string& key,
                    const std::string& what) {
  const std::string msg = error_of(text);
  EXPECT_EQ(msg.rfind("materials/bad.yaml:" + std::to_string(line) + ":", 0), 0u) << msg;
  if (!key.empty()) {
    EXPECT_NE(msg.find("key '" + key + "'"), std::string::npos) << msg;
  }
  EXPECT_NE(msg.find(what), std::string::npos) << msg;
}

void expect_same(const Material& a, const Material& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.dim, b.dim);
  EXPECT_EQ(a.density, b.density);
  EXPECT_EQ(a.radius_min, b.radius_min);
  EXPECT_EQ(a.radius_max, b.radius_max);
  EXPECT_EQ(a.contact_modulus, b.contact_modulus);
  EXPECT_EQ(a.contact_kn_ks, b.contact_kn_ks);
  EXPECT_EQ(a.friction, b.friction);
  EXPECT_EQ(a.bond_radius_multiplier, b.bond_radius_multiplier);
  EXPECT_EQ(a.bond_modulus, b.bond_modulus);
  EXPECT_EQ(a.bond_kn_ks, b.bond_kn_ks);
  EXPECT_EQ(a.bond_tensile.mean, b.bond_tensile.mean);
  EXPECT_EQ(a.bond_tensile.std, b.bond_tensile.std);
  EXPECT_EQ(a.bond_shear.mean, b.bond_shear.mean);
  EXPECT_EQ(a.bond_shear.std, b.bond_shear.std);
  EXPECT_EQ(a.negative_draw, b.negative_draw);
  EXPECT_EQ(a.porosity, b.porosity);
  EXPECT_EQ(a.bond_gap_tolerance, b.bond_gap_tolerance);
  EXPECT_EQ(a.seating_stress, b.seating_stress);
  EXPECT_EQ(a.local_damping, b.local_damping);
  EXPECT_EQ(a.cutting_damping, b.cutting_damping);
  EXPECT_EQ(a.cutter_normal_stiffness, b.cutter_normal_stiffness);
  EXPECT_EQ(a.cutter_kn_ks, b.cutter_kn_ks);
  EXPECT_EQ(a.cutter_friction, b.cutter_friction);
  EXPECT_EQ(a.pile_edge, b.pile_edge);
  EXPECT_EQ(a.provenance, b.provenance);
  EXPECT_EQ(material_fingerprint(a), material_fingerprint(b));
}

// Shipped cards, read from the source tree whatever ROCKCUT_MATERIALS_DIR says.
Material shipped(const std::string& name) {
  return load_material(name, ROCKCUT_SOURCE_DIR "/materials");
}

// Sets or clears an environment variable for one scope, then puts it back.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value != nullptr) {
      ::setenv(name, value, 1);
    } else {
      ::unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// A scratch directory per test, removed afterwards.
class TempDir {
 public:
  explicit TempDir(const std::string& tag)
      : path_(fs::temp_directory_path() /
              ("rockcut_material_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name) << text;
  }

 private:
  fs::path path_;
};

TEST(Material, ShippedPfcVosges3dHoldsTheStudyValuesInSi) {
  const Material m = shipped("pfc-vosges-3d");
  EXPECT_EQ(m.name, "pfc-vosges-3d");
  EXPECT_EQ(m.dim, 3);
  EXPECT_EQ(m.density, 2650.0);
  EXPECT_EQ(m.radius_min, 0.1e-3);
  EXPECT_DOUBLE_EQ(m.radius_max, 0.3e-3);
  EXPECT_EQ(m.contact_modulus, 4.0e9);
  EXPECT_EQ(m.contact_kn_ks, 3.0);
  EXPECT_EQ(m.friction, 4.0);
  EXPECT_EQ(m.bond_radius_multiplier, 1.0);
  EXPECT_EQ(m.bond_modulus, 16.0e9);
  EXPECT_EQ(m.bond_kn_ks, 4.0);
  EXPECT_EQ(m.bond_tensile.mean, 25.0e6);
  EXPECT_EQ(m.bond_tensile.std, 70.0e6);
  EXPECT_EQ(m.bond_shear.mean, 130.0e6);
  EXPECT_EQ(m.bond_shear.std, 60.0e6);
  EXPECT_EQ(m.negative_draw, NegativeDrawRule::Resample);
  EXPECT_EQ(m.porosity, 0.2);
  EXPECT_EQ(m.bond_gap_tolerance, 1.0e-6);
  EXPECT_EQ(m.local_damping, 0.7);
  EXPECT_EQ(m.cutter_normal_stiffness, 1.0e8);
  EXPECT_EQ(m.cutter_kn_ks, 1.0);
  EXPECT_EQ(m.cutter_friction, 0.4);
  ASSERT_TRUE(m.provenance.count("source"));
  EXPECT_NE(m.provenance.at("source").find("micro_properties.csv"), std::string::npos);
}

TEST(Material, ShippedPfcVosges2dHoldsTheStudyValuesInSi) {
  const Material m = shipped("pfc-vosges-2d");
  EXPECT_EQ(m.dim, 2);
  EXPECT_EQ(m.radius_min, 0.1e-3);
  EXPECT_DOUBLE_EQ(m.radius_max, 0.3e-3);
  EXPECT_EQ(m.contact_modulus, 6.5e9);
  EXPECT_EQ(m.contact_kn_ks, 3.0);
  EXPECT_EQ(m.friction, 20.0);
  EXPECT_EQ(m.bond_radius_multiplier, 1.0);
  EXPECT_EQ(m.bond_modulus, 6.5e9);
  EXPECT_EQ(m.bond_kn_ks, 3.0);
  EXPECT_EQ(m.bond_tensile.mean, 50.0e6);
  EXPECT_EQ(m.bond_tensile.std, 35.0e6);
  EXPECT_EQ(m.bond_shear.mean, 50.0e6);
  EXPECT_EQ(m.bond_shear.std, 35.0e6);
  EXPECT_EQ(m.negative_draw, NegativeDrawRule::Resample);
  EXPECT_EQ(m.porosity, 0.2);
}

// The calibrated cards keep the study's grains and packing and change only what
// the calibration moves: the moduli and the bond strengths.
TEST(Material, CalibratedCardsKeepThePfcGrainsAndRecordTheirCalibration) {
  for (const char* dim : {"2d", "3d"}) {
    const Material pfc = shipped(std::string("pfc-vosges-") + dim);
    const Material cal = shipped(std::string("vosges-") + dim);
    EXPECT_EQ(cal.name, std::string("vosges-") + dim);
    EXPECT_EQ(cal.dim, pfc.dim);
    EXPECT_EQ(cal.radius_min, pfc.radius_min);
    EXPECT_EQ(cal.radius_max, pfc.radius_max);
    EXPECT_EQ(cal.porosity, pfc.porosity);
    EXPECT_EQ(cal.friction, pfc.friction);
    EXPECT_EQ(cal.contact_kn_ks, pfc.contact_kn_ks);
    EXPECT_EQ(cal.bond_kn_ks, pfc.bond_kn_ks);
    // One multiplier for both moduli keeps their ratio.
    EXPECT_NEAR(cal.bond_modulus / cal.contact_modulus, pfc.bond_modulus / pfc.contact_modulus,
                1e-12 * pfc.bond_modulus / pfc.contact_modulus);
    ASSERT_TRUE(cal.provenance.count("calibrated_by"));
    EXPECT_NE(cal.provenance.at("calibrated_by").find("rockcut calibrate"), std::string::npos);
    EXPECT_EQ(cal.provenance.at("start_card"), std::string("pfc-vosges-") + dim);
  }
}

TEST(Material, OptionalKeysTakeTheStructDefaults) {
  const Material m = parse_material(kCard, "card.yaml");
  const Material d;
  EXPECT_EQ(m.bond_gap_tolerance, d.bond_gap_tolerance);
  EXPECT_EQ(m.cutter_normal_stiffness, d.cutter_normal_stiffness);
  EXPECT_EQ(m.cutter_kn_ks, d.cutter_kn_ks);
  EXPECT_EQ(m.cutter_friction, d.cutter_friction);
  EXPECT_TRUE(m.provenance.empty());
  const Material no_density =
      parse_material(replaced(kCard, "  density_kg_m3: 2650\n", ""), "card.yaml");
  EXPECT_EQ(no_density.density, 2650.0);
  const Material no_damping =
      parse_material(replaced(kCard, "damping:\n  local: 0.7\n", ""), "card.yaml");
  EXPECT_EQ(no_damping.local_damping, 0.7);
}

// A cutter softer than the grains lets them be pushed through its faces (a 2D card
// once carried the 3D value, 1e8 N/m, against grains of 2 t Ec ~ 1.9e10 N/m per metre).
TEST(Material, ShippedCardsMakeTheCutterStifferThanAGrain) {
  for (const char* name : {"vosges-3d", "vosges-2d", "pfc-vosges-3d", "pfc-vosges-2d"}) {
    const Material m = shipped(name);
    const double kn_grain =
        m.dim == 3 ? 4.0 * m.radius_max * m.contact_modulus : 2.0 * 1.0 * m.contact_modulus;
    EXPECT_GT(m.cutter_normal_stiffness, 5.0 * kn_grain) << name;
    EXPECT_GT(default_cutter_normal_stiffness(m.dim), 5.0 * kn_grain) << name;
  }
  const Material no_cutter_2d = parse_material(replaced(kCard, "dim: 3", "dim: 2"), "card.yaml");
  EXPECT_EQ(no_cutter_2d.cutter_normal_stiffness, default_cutter_normal_stiffness(2));
}

TEST(Material, ShippedCardsRoundTripThroughYaml) {
  for (const char* name : {"pfc-vosges-3d", "pfc-vosges-2d", "vosges-3d", "vosges-2d"}) {
    SCOPED_TRACE(name);
    const Material m = shipped(name);
    expect_same(parse_material(material_to_yaml(m), "written.yaml"), m);
  }
}

TEST(Material, ArbitraryDoublesRoundTripExactly) {
  // Values a calibrator could produce: no short decimal form in card units.
  Material m;
  m.name = "calibrated \"odd\" name: with \\ and\ttab";
  m.dim = 2;
  m.density = 2651.0 / 3.0;
  m.radius_min = 0.1e-3 / 3.0;
  m.radius_max = m.radius_min * 2.7182818284590452;
  m.contact_modulus = 4.372100000000001e9;
  m.contact_kn_ks = 1.0 / 7.0;
  m.friction = 0.0;
  m.bond_radius_multiplier = 2.0;
  m.bond_modulus = 1.0e13 / 3.0;
  m.bond_kn_ks = 3.3;
  m.bond_tensile = {1.0e8 / 3.0, 0.0};
  m.bond_shear = {123456789.123, 2.0e7 / 7.0};
  m.negative_draw = NegativeDrawRule::Clamp;
  m.porosity = 0.1 + 0.2;
  m.bond_gap_tolerance = 0.0;
  m.seating_stress = 1.0e7 / 3.0;
  m.local_damping = 0.0;
  m.cutter_normal_stiffness = 1.0e-3;  // tiny, to hit the scientific notation path
  m.cutter_kn_ks = 1.0e20;
  m.cutter_friction = 0.4;
  m.provenance = {{"target_ucs_mpa", "48.5"}, {"empty", ""}, {"yes", "true"}};
  const std::string yaml = material_to_yaml(m);
  expect_same(parse_material(yaml, "written.yaml"), m);
  // The struct's own defaults (R_max = 0.3e-3 is not 0.1e-3 * 3 in doubles) too.
  Material d;
  d.name = "defaults";  // cards must be named
  expect_same(parse_material(material_to_yaml(d), "written.yaml"), d);
}

TEST(Material, FingerprintCoversPhysicsButNotNameOrProvenance) {
  const Material a = shipped("pfc-vosges-3d");
  Material b = a;
  b.name = "other";
  b.provenance["note"] = "x";
  EXPECT_EQ(material_fingerprint(a), material_fingerprint(b));
  EXPECT_EQ(material_fingerprint(a).find('\n'), std::string::npos);
  b.negative_draw = NegativeDrawRule::Clamp;
  EXPECT_NE(material_fingerprint(a), material_fingerprint(b));
  b = a;
  b.cutter_friction = std::nextafter(a.cutter_friction, 1.0);  // one ulp
  EXPECT_NE(material_fingerprint(a), material_fingerprint(b));
  EXPECT_STREQ(to_string(NegativeDrawRule::Resample), "resample");
  EXPECT_STREQ(to_string(NegativeDrawRule::Clamp), "clamp");
}

TEST(Material, RefusesNegativeModulus) {
  const std::string card = replaced(kCard, "contact_modulus_gpa: 4", "contact_modulus_gpa: -4");
  expect_refused(card, line_of(card, "contact_modulus_gpa"), "grain.contact_modulus_gpa",
                 "must be > 0 (got -4)");
  // The column points at the value (1-based): "  contact_modulus_gpa: " is 23 chars.
  EXPECT_NE(error_of(card).find(":7:24: "), std::string::npos) << error_of(card);
}

TEST(Material, RefusesRadiusRatioBelowOne) {
  const std::string card = replaced(kCard, "radius_ratio: 3", "radius_ratio: 0.5");
  expect_refused(card, line_of(card, "radius_ratio"), "grain.radius_ratio", "must be >= 1");
}

TEST(Material, RefusesNonsensicalStd) {
  const std::string five_times = replaced(kCard, "{mean: 25, std: 70}", "{mean: 25, std: 126}");
  expect_refused(five_times, line_of(five_times, "tensile_strength_mpa"),
                 "cement.tensile_strength_mpa.std", "nonsensical");
  const std::string huge = replaced(kCard, "{mean: 130, std: 60}", "{mean: 1300, std: 1500}");
  expect_refused(huge, line_of(huge, "shear_strength_mpa"), "cement.shear_strength_mpa.std",
                 "more than 1000 MPa");
  const std::string negative = replaced(kCard, "{mean: 25, std: 70}", "{mean: 25, std: -1}");
  expect_refused(negative, line_of(negative, "tensile_strength_mpa"),
                 "cement.tensile_strength_mpa.std", "must be >= 0");
  const std::string zero_mean = replaced(kCard, "{mean: 25, std: 70}", "{mean: 0, std: 7}");
  expect_refused(zero_mean, line_of(zero_mean, "tensile_strength_mpa"),
                 "cement.tensile_strength_mpa.mean", "must be > 0");
}

TEST(Material, RefusesMissingKeyAtTheParentLine) {
  const std::string card = replaced(kCard, "  friction: 4\n", "");
  expect_refused(card, line_of(card, "grain:"), "grain.friction", "missing");
  const std::string no_std = replaced(kCard, "{mean: 25, std: 70}", "{mean: 25}");
  expect_refused(no_std, line_of(no_std, "tensile_strength_mpa"), "cement.tensile_strength_mpa.std",
                 "missing");
  const std::string no_section = replaced(kCard, "packing:\n  porosity: 0.2\n", "");
  expect_refused(no_section, 1, "packing", "missing");
}

TEST(Material, RefusesUnknownKey) {
  const std::string card = replaced(kCard, "  kn_ks: 3\n", "  kn_ks: 3\n  frictoin: 4\n");
  expect_refused(card, line_of(card, "frictoin"), "grain.frictoin", "unknown key");
  const std::string top = kCard + std::string("colour: red\n");
  expect_refused(top, line_of(top, "colour"), "colour", "unknown key");
}

TEST(Material, RefusesDuplicateKey) {
  // yaml-cpp 0.7 would keep the first value silently.
  const std::string card =
      replaced(kCard, "  kn_ks: 3\n", "  kn_ks: 3\n  contact_modulus_gpa: 5\n");
  const int second = line_of(card, "contact_modulus_gpa: 5");
  expect_refused(card, second, "grain.contact_modulus_gpa", "duplicate key");
  EXPECT_NE(error_of(card).find("first given on line 7"), std::string::npos) << error_of(card);
  const std::string prov = kCard + std::string("provenance:\n  a: x\n  a: y\n");
  expect_refused(prov, line_of(prov, "  a: y"), "provenance.a", "duplicate key");
}

TEST(Material, RefusesBadEnum) {
  const std::string card = replaced(kCard, "negative_draw: resample", "negative_draw: Resample");
  expect_refused(card, line_of(card, "negative_draw"), "cement.negative_draw",
                 "must be resample or clamp (got 'Resample')");
}

TEST(Material, RefusesYamlSyntaxError) {
  const std::string card = replaced(kCard, "{mean: 130, std: 60}", "{mean: 130, std: 60");
  const std::string msg = error_of(card);
  EXPECT_EQ(msg.rfind("materials/bad.yaml:", 0), 0u) << msg;
  EXPECT_NE(msg.find("YAML syntax error"), std::string::npos) << msg;
  const std::string tab = replaced(kCard, "  kn_ks: 4\n", "\tkn_ks: 4\n");
  expect_refused(tab, line_of(tab, "\tkn_ks"), "", "YAML syntax error");
}

TEST(Material, RefusesOtherBadValues) {
  const auto refuse = [](const std::string& from, const std::string& to, const std::string& key,
                         const std::string& what) {
    SCOPED_TRACE(to);
    const std::string card = replaced(kCard, from, to);
    expect_refused(card, line_of(card, to), key, what);
  };
  refuse("friction: 4", "friction: four", "grain.friction", "must be a number (got 'four')");
  refuse("friction: 4", "friction: .inf", "grain.friction", "must be a number");
  refuse("friction: 4", "friction: \"4\"", "grain.friction", "quoted string");
  refuse("friction: 4", "friction: [4]", "grain.friction", "must be a number (got a list)");
  refuse("friction: 4", "friction:", "grain.friction", "must be a number (got nothing)");
  refuse("friction: 4", "friction: -0.1", "grain.friction", "must be >= 0");
  refuse("dim: 3", "dim: 4", "dim", "must be 2 or 3");
  refuse("dim: 3", "dim: 2.5", "dim", "must be 2 or 3");
  refuse("density_kg_m3: 2650", "density_kg_m3: 0", "grain.density_kg_m3", "must be > 0");
  refuse("radius_min_mm: 0.1", "radius_min_mm: -0.1", "grain.radius_min_mm", "must be > 0");
  refuse("  kn_ks: 3", "  kn_ks: 0", "grain.kn_ks", "must be > 0");
  refuse("modulus_gpa: 16", "modulus_gpa: 0", "cement.modulus_gpa", "must be > 0");
  refuse("radius_multiplier: 1", "radius_multiplier: 2.5", "cement.radius_multiplier",
         "must be in (0, 2]");
  refuse("radius_multiplier: 1", "radius_multiplier: 0", "cement.radius_multiplier",
         "must be in (0, 2]");
  refuse("porosity: 0.2", "porosity: 1", "packing.porosity", "must be in (0, 1)");
  refuse("porosity: 0.2", "porosity: 0", "packing.porosity", "must be in (0, 1)");
  refuse("local: 0.7", "local: 1", "damping.local", "must be in [0, 1)");
  refuse("damping:\n  local: 0.7\n", "damping: 5\n", "damping", "must be a map");
  const std::string cutting = replaced(kCard, "local: 0.7", "local: 0.7\n  cutting: 1");
  expect_refused(cutting, line_of(cutting, "cutting: 1"), "damping.cutting", "must be in [0, 1)");
}

// The cutting phase's own damping (a dynamic cut, not a quasi-static test): absent, it is
// the card's local damping and the fingerprint (so every job identity) is the old one.
TEST(Material, CuttingDampingIsOptionalAndOnlyThenInTheFingerprint) {
  const Material plain = parse_material(kCard, "card.yaml");
  EXPECT_LT(plain.cutting_damping, 0.0);
  const Material cut =
      parse_material(replaced(kCard, "local: 0.7", "local: 0.7\n  cutting: 0.3"), "card.yaml");
  EXPECT_EQ(cut.local_damping, 0.7);
  EXPECT_EQ(cut.cutting_damping, 0.3);
  EXPECT_EQ(material_fingerprint(plain).find("cutting_damping"), std::string::npos);
  EXPECT_NE(material_fingerprint(cut), material_fingerprint(plain));
  EXPECT_EQ(parse_material(material_to_yaml(cut), "written.yaml").cutting_damping, 0.3);
}

// The packing's seating stress: absent, the default, and neither the written card nor
// the fingerprint (so no job identity) mentions it.
TEST(Material, SeatingStressIsOptionalAndOnlyThenInTheFingerprint) {
  const Material plain = parse_material(kCard, "card.yaml");
  EXPECT_EQ(plain.seating_stress, kDefaultSeatingStress);
  EXPECT_EQ(material_fingerprint(plain).find("seating_stress"), std::string::npos);
  EXPECT_EQ(material_to_yaml(plain).find("seating_stress"), std::string::npos);
  const Material dense = parse_material(
      replaced(kCard, "porosity: 0.2", "porosity: 0.2\n  seating_stress_mpa: 30"), "card.yaml");
  EXPECT_EQ(dense.seating_stress, 30.0e6);
  EXPECT_NE(material_fingerprint(dense), material_fingerprint(plain));
  EXPECT_EQ(parse_material(material_to_yaml(dense), "written.yaml").seating_stress, 30.0e6);
  const std::string zero =
      replaced(kCard, "porosity: 0.2", "porosity: 0.2\n  seating_stress_mpa: 0");
  expect_refused(zero, line_of(zero, "seating_stress_mpa: 0"), "packing.seating_stress_mpa",
                 "must be > 0");
}

// The pile's edge the mud loads the face debris up to (a fitted value, E32): absent it is
// 0, and neither the written card nor the fingerprint (so no job identity) mentions it.
TEST(Material, ThePileEdgeIsOptionalAndOnlyThenInTheFingerprint) {
  const Material plain = parse_material(kCard, "card.yaml");
  EXPECT_EQ(plain.pile_edge, 0.0);
  EXPECT_EQ(material_fingerprint(plain).find("pile_edge"), std::string::npos);
  EXPECT_EQ(material_to_yaml(plain).find("pile_edge"), std::string::npos);
  const std::string with = std::string(kCard) + "cutter_contact:\n  pile_edge_mm: 1.25\n";
  const Material edged = parse_material(with, "card.yaml");
  EXPECT_DOUBLE_EQ(edged.pile_edge, 1.25e-3);
  EXPECT_NE(material_fingerprint(edged), material_fingerprint(plain));
  expect_same(parse_material(material_to_yaml(edged), "written.yaml"), edged);
  const std::string below = std::string(kCard) + "cutter_contact:\n  pile_edge_mm: -0.5\n";
  expect_refused(below, line_of(below, "pile_edge_mm"), "cutter_contact.pile_edge_mm",
                 "must be >= 0");
}

TEST(Material, AcceptsEdgeValues) {
  const auto accepts = [](const std::string& from, const std::string& to) {
    SCOPED_TRACE(to);
    EXPECT_NO_THROW(parse_material(replaced(kCard, from, to), "card.yaml"));
  };
  accepts("radius_ratio: 3", "radius_ratio: 1");
  accepts("radius_multiplier: 1", "radius_multiplier: 2");
  accepts("local: 0.7", "local: 0");
  accepts("friction: 4", "friction: 0");
  accepts("{mean: 25, std: 70}", "{mean: 25, std: 125}");  // exactly 5x
  accepts("modulus_gpa: 16", "modulus_gpa: 1.6E+1");
  accepts("negative_draw: resample", "negative_draw: clamp");
  const Material m =
      parse_material(replaced(kCard, "modulus_gpa: 16", "modulus_gpa: +16.0e0"), "card.yaml");
  EXPECT_EQ(m.bond_modulus, 16.0e9);
}

TEST(Material, LoadsByNameFromADirectoryOrTheEnvironment) {
  const TempDir dir("lookup");
  dir.write("my-rock.yaml", kCard);
  dir.write("other.yaml", kCard);
  EXPECT_EQ(load_material("my-rock", dir.path().string()).name, "test-card");
  EXPECT_EQ(load_material("my-rock.yaml", dir.path().string()).name, "test-card");
  // A path is loaded directly, and named in errors.
  EXPECT_EQ(load_material((dir.path() / "other.yaml").string()).name, "test-card");
  dir.write("broken.yaml", replaced(kCard, "dim: 3", "dim: 7"));
  try {
    load_material("broken", dir.path().string());
    ADD_FAILURE() << "broken card loaded";
  } catch (const MaterialError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.yaml:2:"), std::string::npos) << e.what();
  }
  // Not found: the message lists what there is.
  try {
    load_material("granite", dir.path().string());
    ADD_FAILURE() << "missing card loaded";
  } catch (const MaterialError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("granite"), std::string::npos) << msg;
    EXPECT_NE(msg.find("broken, my-rock, other"), std::string::npos) << msg;
  }
  // ROCKCUT_MATERIALS_DIR applies only when no directory is passed.
  {
    const ScopedEnv env("ROCKCUT_MATERIALS_DIR", dir.path().c_str());
    EXPECT_EQ(load_material("my-rock").name, "test-card");
    EXPECT_THROW(load_material("pfc-vosges-3d"), MaterialError);
    EXPECT_EQ(load_material("pfc-vosges-3d", ROCKCUT_SOURCE_DIR "/materials").name,
              "pfc-vosges-3d");
  }
  // Without it, the source tree's materials/, whose cards a miss lists.
  const ScopedEnv env("ROCKCUT_MATERIALS_DIR", nullptr);
  EXPECT_EQ(load_material("pfc-vosges-3d").name, "pfc-vosges-3d");
  try {
    load_material("no-such-card");
    ADD_FAILURE() << "missing card loaded";
  } catch (const MaterialError& e) {
    EXPECT_NE(std::string(e.what()).find("pfc-vosges-3d"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rockcut
