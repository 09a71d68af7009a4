// Summaries on synthetic result rows with known answers: grouping, E-S lines, optimal
// DOC, the E_opt model of the brief, the envelope, and groups too small to fit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "campaign/analysis/summary.h"
#include "support.h"

namespace rockcut {
namespace {

Records row(double p, double doc, const std::string& cutter, double wear, double e, double s,
            double m) {
  Records r;
  r["dim"] = "3d";
  r["material"] = "vosges-3d";
  r["fidelity"] = "quick";
  r["seed"] = 1;
  r["cutter"] = "rectangular";
  r["cutter_name"] = cutter;
  r["edge"] = wear > 0 ? "blunt" : "sharp";
  r["wearflat_mm"] = wear > 0 ? Records(wear) : Records();
  r["back_rake_deg"] = 15.0;
  r["side_rake_deg"] = 0.0;
  r["doc_mm"] = doc;
  r["confinement_mpa"] = p;
  r["e_mpa"] = e;
  r["s_mpa"] = s;
  r["m"] = m;
  return r;
}

TEST(Summary, EsLinePerWearGroupGivesBackFrictionAndIntrinsicEnergy) {
  // E = (1 - mu zeta) eps + mu S with eps = 100, zeta = 0.8, mu = 0.6, two groups.
  Records rows = Records::array();
  for (double doc : {1.0, 2.0})
    for (double wear : {0.0, 0.5, 1.0, 2.0}) {
      const double eps = 100.0 * doc, zeta = 0.8, mu = 0.6;
      const double s = zeta * eps + 150.0 * wear;  // the wear flat adds drag
      rows.push_back(
          row(0, doc, wear > 0 ? "worn" : "sharp", wear, (1 - mu * zeta) * eps + mu * s, s, 1.0));
    }
  const Records out = summarize_es(rows, {});
  ASSERT_EQ(out["groups"].size(), 2u);
  for (const auto& g : out["groups"]) {
    EXPECT_EQ(g["points"], 4);
    EXPECT_NEAR(g["mu"].get<double>(), 0.6, 1e-9);
    EXPECT_NEAR(g["zeta"].get<double>(), 0.8, 1e-9);
    EXPECT_NEAR(g["eps_line_mpa"].get<double>(), g["eps_mpa"].get<double>(), 1e-6);
  }
  EXPECT_EQ(out["groups"][0]["group"], "doc_mm=1");
}

// The quickstart once called mu = -0.006 (R^2 1e-6) and mu = 2.4 "ok": a fit is ok only
// when it means something, and the table says why not.
TEST(Summary, EsFitIsOkOnlyWhenItMeansSomething) {
  auto group = [](const std::vector<std::pair<double, double>>& se) {
    Records rows = Records::array();
    double wear = 0.0;
    for (const auto& [s, e] : se) {
      rows.push_back(row(0, 1.0, wear > 0 ? "worn" : "sharp", wear, e, s, 1.0));
      wear += 0.5;
    }
    return summarize_es(rows, {})["groups"][0];
  };
  const Records good = group({{100, 120}, {150, 151}, {200, 179}, {250, 212}});
  EXPECT_TRUE(good["ok"].get<bool>()) << good.dump();
  const Records steep = group({{100, 120}, {110, 144}, {120, 168}});  // mu 2.4
  EXPECT_TRUE(steep["fitted"].get<bool>());
  EXPECT_FALSE(steep["ok"].get<bool>());
  EXPECT_NE(steep["reason"].get<std::string>().find("outside (0, 1)"), std::string::npos);
  const Records flat = group({{100, 120}, {150, 90}, {200, 125}, {250, 95}});  // no slope
  EXPECT_FALSE(flat["ok"].get<bool>());
  EXPECT_NE(flat["reason"].get<std::string>().find("R^2"), std::string::npos) << flat.dump();
  const Records two = group({{100, 120}, {150, 150}});
  EXPECT_FALSE(two["ok"].get<bool>());
  EXPECT_NE(two["reason"].get<std::string>().find("2 cutters"), std::string::npos);
  const Records negative = group({{100, 20}, {150, 60}, {200, 100}});  // mu 0.8, E0 -60
  EXPECT_FALSE(negative["ok"].get<bool>());
  EXPECT_NE(negative["reason"].get<std::string>().find("E0"), std::string::npos);
}

// Replicates are averaged before the line is fitted: three specimens of each of three
// cutters give the line through the three means (points 3, specimens 9), and two cutters
// stay two points however many specimens each has.
TEST(Summary, EsFitGoesThroughTheMeansOfTheReplicates) {
  auto rows_of = [](const std::vector<std::pair<double, double>>& se, int cutters) {
    Records rows = Records::array();
    for (int c = 0; c < cutters; ++c)
      for (int k = 0; k < 3; ++k) {
        const auto [s, e] = se[static_cast<std::size_t>(3 * c + k)];
        rows.push_back(row(0, 1.0, c > 0 ? "worn" : "sharp", 0.5 * c, e, s, 1.0));
      }
    return rows;
  };
  // Means (100, 120), (150, 150), (200, 185): the line E = 54.17 + 0.65 S by hand.
  const std::vector<std::pair<double, double>> se = {{99, 118},  {100, 120}, {101, 122},
                                                     {148, 149}, {150, 150}, {152, 151},
                                                     {195, 180}, {200, 185}, {205, 190}};
  const Records g = summarize_es(rows_of(se, 3), {})["groups"][0];
  EXPECT_EQ(g["points"].get<int>(), 3);
  EXPECT_EQ(g["specimens"].get<int>(), 9);
  EXPECT_NEAR(g["mu"].get<double>(), 0.65, 1e-12);
  EXPECT_NEAR(g["e0_mpa"].get<double>(), 455.0 / 3.0 - 0.65 * 150.0, 1e-9);
  EXPECT_NEAR(g["eps_mpa"].get<double>(), 120.0, 1e-12) << "eps is the sharp cutter's mean E";
  const Records two = summarize_es(rows_of(se, 2), {})["groups"][0];
  EXPECT_EQ(two["points"].get<int>(), 2);
  EXPECT_FALSE(two["ok"].get<bool>());
}

TEST(Summary, OptimalDocPerPressureFindsTheKnownMinimum) {
  Records rows = Records::array();
  for (double p : {0.0, 20.0})
    for (double d : {0.5, 1.0, 1.5, 2.0, 2.5}) {
      const double a = 30 + p, b = 10, c = 20;  // minimum at sqrt(a / c)
      rows.push_back(row(p, d, "sharp", 0, a / d + b + c * d, 50, 1.5));
    }
  const Records out = summarize_optimal_doc(rows, {});
  ASSERT_EQ(out["groups"].size(), 2u);
  EXPECT_EQ(out["groups"][0]["status"], "minimum");
  EXPECT_NEAR(out["groups"][0]["doc_opt_mm"].get<double>(), std::sqrt(30.0 / 20.0), 1e-6);
  EXPECT_NEAR(out["groups"][1]["doc_opt_mm"].get<double>(), std::sqrt(50.0 / 20.0), 1e-6);
  EXPECT_NEAR(out["groups"][1]["e_opt_mpa"].get<double>(), 10 + 2 * std::sqrt(50.0 * 20.0), 1e-6);
}

TEST(Summary, SmallAndEmptyGroupsSaySoInsteadOfFailing) {
  const Records none = summarize_optimal_doc(Records::array(), {});
  EXPECT_TRUE(none["groups"].empty());
  Records one = Records::array();
  one.push_back(row(0, 1.0, "sharp", 0, 80, 60, 1.3));
  const Records es = summarize_es(one, {});
  ASSERT_EQ(es["groups"].size(), 1u);
  EXPECT_FALSE(es["groups"][0]["ok"].get<bool>());
  EXPECT_FALSE(es["groups"][0]["note"].get<std::string>().empty());
  EXPECT_DOUBLE_EQ(es["groups"][0]["eps_mpa"].get<double>(),
                   80.0);  // the sharp point still tells eps
  const Records doc = summarize_optimal_doc(one, {});
  EXPECT_EQ(doc["groups"][0]["status"], "no fit");
  EXPECT_TRUE(doc["groups"][0]["doc_opt_mm"].is_null());
  const Records env = summarize_envelope(Records::array(), {});
  EXPECT_NE(env["note"].get<std::string>().find("no lab results"), std::string::npos);
  const Records model = summarize_eopt_model(one, Records::array(), {});
  EXPECT_NE(model["note"].get<std::string>().find("needs E_opt at 0 MPa"), std::string::npos);
}

// The brief's test case: E0 68 MPa, phi 46.2/31.6/24.1 deg, M = 1.8 near the optimum,
// back rake 15 deg: 68/139/169/229/289/331 MPa at 0/5/10/20/30/40 MPa.
TEST(Summary, EoptModelReproducesTheBriefFromFittedOptima) {
  Records rows = Records::array();
  const double a = 17, c = 17 / (1.39 * 1.39), b = 68 - 2 * std::sqrt(a * c);  // E* = 68 at 1.39 mm
  for (double d : {0.5, 1.0, 1.5, 2.0, 2.5})
    rows.push_back(row(0, d, "sharp", 0, a / d + b + c * d, 60, 1.8));
  SummaryOptions o;
  o.phi_deg = {46.2, 31.6, 24.1};
  const Records out = summarize_eopt_model(rows, Records::array(), o);
  ASSERT_FALSE(out.contains("note")) << out.dump();
  EXPECT_NEAR(out["e0_mpa"].get<double>(), 68.0, 1e-6);
  EXPECT_NEAR(out["theta_f_deg"].get<double>(), 14.05, 0.01);
  const std::map<double, double> brief = {{0, 68},   {5, 139},  {10, 169},
                                          {20, 229}, {30, 289}, {40, 331}};
  int checked = 0;
  for (const auto& r : out["table"]) {
    const double p = r["confinement_mpa"].get<double>();
    if (!brief.count(p)) continue;
    EXPECT_NEAR(r["e_opt_model_mpa"].get<double>(), brief.at(p), 1.0) << p;
    ++checked;
  }
  EXPECT_EQ(checked, 6);
}

TEST(Summary, EnvelopeRecoversCohesionAndFriction) {
  // Exact sigma1 = q + k sigma3 on one segment: c = 20 MPa, phi = 40 deg.
  const double k = std::pow(std::tan(M_PI / 4 + 20.0 * M_PI / 180), 2), q = 2 * 20 * std::sqrt(k);
  Records lab = Records::array();
  for (double s3 : {5.0, 10.0, 20.0, 30.0})
    lab.push_back({{"sigma3_mpa", s3}, {"peak_stress_mpa", q + k * s3}});
  const Records out = summarize_envelope(lab, {});
  ASSERT_EQ(out["segments"].size(), 3u);
  EXPECT_NEAR(out["segments"][1]["cohesion_mpa"].get<double>(), 20.0, 1e-6);
  EXPECT_NEAR(out["segments"][1]["friction_angle_deg"].get<double>(), 40.0, 1e-6);
  EXPECT_TRUE(out["segments"][0]["cohesion_mpa"].is_null());  // one test below 5 MPa: no line
}

TEST(Summary, FactorSummaryAveragesReplicatesPerGroup) {
  Records rows = Records::array();
  for (int seed : {1, 2})
    for (double d : {1.0, 2.0}) {
      Records r = row(10, d, "sharp", 0, 100 * d + seed, 50, 2.5);
      r["seed"] = seed;
      r["wall_s"] = 10.0 * seed, r["threads"] = 2;  // 20 and 40 core-seconds
      rows.push_back(r);
    }
  SummaryOptions o;
  o.x = "doc_mm";
  const Records out = summarize_factor(rows, o);
  ASSERT_EQ(out["table"].size(), 2u);
  EXPECT_EQ(out["table"][0]["replicates"], 2);
  EXPECT_DOUBLE_EQ(out["table"][0]["e_mpa"].get<double>(), 101.5);
  EXPECT_DOUBLE_EQ(out["table"][1]["m"].get<double>(), 2.5);
  // E 101, 102: mean 101.5, sd 0.7071, t(0.975, 1) = 12.7062 -> half-width 6.353.
  const double half = 12.706204736174707 * std::sqrt(0.5) / std::sqrt(2.0);
  EXPECT_NEAR(out["table"][0]["e_mpa_ci95"][0].get<double>(), 101.5 - half, 1e-9);
  EXPECT_NEAR(out["table"][0]["e_mpa_ci95"][1].get<double>(), 101.5 + half, 1e-9);
  // +-6.353 of 101.5 is +-6.26 %; for +-10 % (10.15) two replicates are already enough
  // (M has no spread: two as well); for +-0.5 % (0.5075) sd 0.7071 needs n = 10:
  // t(0.975, 9) 0.7071 / sqrt 10 = 0.506 against t(0.975, 8) 0.7071 / 3 = 0.544 at 9.
  // Each replicate cost 20 and 40 core-seconds: 30 a replicate, 60 for two, 300 for ten.
  const Records& p = out["table"][0];
  EXPECT_NEAR(p["e_mpa_ci95_pct"].get<double>(), 100.0 * half / 101.5, 1e-9);
  EXPECT_EQ(p["replicates_needed"].get<int>(), 2);
  EXPECT_DOUBLE_EQ(p["core_s_per_replicate"].get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(p["core_s_for_precision"].get<double>(), 60.0);
  o.precision_pct = 0.5;
  const Records tight = summarize_factor(rows, o)["table"][0];
  EXPECT_EQ(tight["replicates_needed"].get<int>(), 10);
  EXPECT_DOUBLE_EQ(tight["core_s_for_precision"].get<double>(), 300.0);
  o.x = "colour";
  EXPECT_THROW(summarize_factor(rows, o), std::invalid_argument);
}

// The same study run on two physics versions into one database: two series a pressure,
// named by the version, each the mean of its own replicates only.
TEST(Summary, TwoPhysicsVersionsAreTwoSeries) {
  Records rows = Records::array();
  const std::pair<const char*, double> runs[] = {{"2026.12.20.1", 300}, {"2026.12.22.1", 200}};
  for (const auto& [version, e] : runs)
    for (int seed : {1, 2}) {
      Records r = row(10, 1.0, "sharp", 0, e + seed, 50, 2.5);
      r["seed"] = seed;
      r["physics_version"] = version;
      rows.push_back(r);
    }
  SummaryOptions o;
  o.x = "doc_mm";
  const Records out = summarize_factor(rows, o);
  ASSERT_EQ(out["table"].size(), 2u);
  EXPECT_EQ(out["table"][0]["group"], "physics_version=2026.12.20.1");
  EXPECT_EQ(out["table"][0]["replicates"], 2);
  EXPECT_DOUBLE_EQ(out["table"][0]["e_mpa"].get<double>(), 301.5);
  EXPECT_EQ(out["table"][1]["group"], "physics_version=2026.12.22.1");
  EXPECT_DOUBLE_EQ(out["table"][1]["e_mpa"].get<double>(), 201.5);
}

// The 3D block width follows the groove, so it changes with the DOC: it must not split
// the DOC series of one pressure into single points.
TEST(Summary, BlockWidthThatFollowsTheDocDoesNotSplitGroups) {
  Records rows = Records::array();
  const double a = 20, c = 20 / (1.5 * 1.5), b = 60 - 2 * std::sqrt(a * c);  // E* = 60 at 1.5 mm
  for (double d : {0.5, 1.0, 1.5, 2.0, 2.5}) {
    Records r = row(0.1, d, "sharp", 0, a / d + b + c * d, 60, 1.5);
    r["block_width_mm"] = 10.0 + 4.0 * d;
    rows.push_back(r);
  }
  const Records out = summarize_optimal_doc(rows, {});
  ASSERT_EQ(out["groups"].size(), 1u);
  EXPECT_NEAR(out["groups"][0]["doc_opt_mm"].get<double>(), 1.5, 1e-9);
  EXPECT_NEAR(out["groups"][0]["e_opt_mpa"].get<double>(), 60.0, 1e-9);
}

// A factor of names on the x axis (the fidelity profiles against each other): its values
// in the study's order, and what follows from it (each profile's cut length) is no group.
TEST(Summary, AFactorOfNamesIsAnAxisAndWhatFollowsItNoGroup) {
  Records rows = Records::array();
  for (int seed : {1, 2, 3})
    for (const auto& [fidelity, cut] : {std::pair{"quick", 10.0}, std::pair{"standard", 20.0}}) {
      Records r = row(20, 1.0, "sharp", 0, (cut == 10.0 ? 300.0 : 400.0) + seed, 50, 1.0);
      r["fidelity"] = fidelity;
      r["cut_length_mm"] = cut;
      r["seed"] = seed;
      rows.push_back(r);
    }
  SummaryOptions o;
  o.x = "fidelity";
  const Records out = summarize_factor(rows, o);
  ASSERT_EQ(out["table"].size(), 2u);
  EXPECT_EQ(out["table"][0]["fidelity"], "quick");
  EXPECT_EQ(out["table"][1]["fidelity"], "standard");
  EXPECT_EQ(out["table"][0]["group"], "all");
  EXPECT_EQ(out["table"][0]["replicates"], 3);
  EXPECT_DOUBLE_EQ(out["table"][0]["e_mpa"].get<double>(), 302.0);
  EXPECT_DOUBLE_EQ(out["table"][1]["e_mpa"].get<double>(), 402.0);
  // A factor that varies on its own at each x stays a group.
  for (auto& r : rows) r["back_rake_deg"] = 15.0 + 10.0 * (r["seed"].get<int>() % 2);
  EXPECT_EQ(summarize_factor(rows, o)["table"].size(), 4u);
}

TEST(Summary, FactorSummaryFacetsByAnotherFactor) {
  Records rows = Records::array();
  for (double p : {0.0, 20.0})
    for (double d : {0.5, 1.0, 1.5}) rows.push_back(row(p, d, "sharp", 0, 100 + p + d, 50, 1.0));
  SummaryOptions o;
  o.x = "doc_mm";
  o.by = {"confinement_mpa"};
  const Records out = summarize_factor(rows, o);
  ASSERT_EQ(out["table"].size(), 6u);
  EXPECT_EQ(out["table"][0]["facet"], "confinement_mpa=0");
  EXPECT_EQ(out["table"][3]["facet"], "confinement_mpa=20");
  EXPECT_DOUBLE_EQ(out["table"][4]["e_mpa"].get<double>(), 121.0);
  EXPECT_EQ(out["table"][4]["group"], "all");  // nothing else varies inside a facet
  o.by = {"colour"};
  EXPECT_THROW(summarize_factor(rows, o), std::invalid_argument);
}

// A facet holds at most kSeriesPerPanel groups a panel: eight side rakes at each of two
// pressures make four panels (6 + 2 each), six make two.
TEST(Summary, AFacetWithManyGroupsGoesOnInANextPanel) {
  auto panels = [](int rakes) {
    Records rows = Records::array();
    for (double p : {0.0, 20.0})
      for (int k = 0; k < rakes; ++k)
        for (double d : {0.5, 1.0}) {
          Records r = row(p, d, "sharp", 0, 100 + p + d + k, 50, 1.0);
          r["side_rake_deg"] = 5.0 * k;
          rows.push_back(r);
        }
    SummaryOptions o;
    o.x = "doc_mm";
    o.by = {"confinement_mpa"};
    return summarize_factor(rows, o)["panels"].get<int>();
  };
  EXPECT_EQ(panels(8), 4);
  EXPECT_EQ(panels(6), 2);
  EXPECT_EQ(panels(1), 2);
}

class SummaryFiles : public testing_support::ScratchDirTest {};

// The laboratory CSV beside two cards' series: one fit per series, and the comparison
// per confining stress against the laboratory's peak.
TEST_F(SummaryFiles, EnvelopeIsDrawnBesideTheLaboratoryData) {
  std::ofstream(file("lab.csv"))
      << "conf_mpa,yield_stress_mpa,peak_stress_mpa\n0,57,71\n20,105,148\n";
  Records lab = Records::array();
  for (const char* card : {"a", "b"})
    for (double s3 : {0.0, 20.0, 20.0})
      lab.push_back({{"material", card},
                     {"dim", "3d"},
                     {"sigma3_mpa", s3},
                     {"peak_stress_mpa",
                      (card[0] == 'a' ? 1.0 : 2.0) * (s3 == 0 ? 71.0 : 148.0 + (lab.size() % 2))}});
  SummaryOptions o;
  o.lab_data = file("lab.csv");
  const Records out = summarize_envelope(lab, o);
  EXPECT_EQ(out["points"], 6);
  std::set<std::string> series;
  for (const auto& s : out["segments"]) series.insert(s["series"].get<std::string>());
  EXPECT_EQ(series, (std::set<std::string>{"a (3d)", "b (3d)", "lab"}));
  ASSERT_EQ(out["comparison"].size(), 4u);
  EXPECT_EQ(out["comparison"][0]["series"], "a (3d)");
  EXPECT_NEAR(out["comparison"][0]["difference_pct"].get<double>(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(out["comparison"][1]["peak_stress_mpa"].get<double>(),
                   148.5);  // replicates pooled
  EXPECT_NEAR(out["comparison"][2]["difference_pct"].get<double>(), 100.0, 1e-9);
  std::ofstream(file("bad.csv")) << "sigma,peak\n0,71\n";
  o.lab_data = file("bad.csv");
  EXPECT_THROW(summarize_envelope(lab, o), std::invalid_argument);
}

TEST_F(SummaryFiles, SurfaceFindsTheMinimumAndPlotsIt) {
  Records rows = Records::array();
  for (double d : {0.5, 1.0, 1.5, 2.0})
    for (double sr : {0.0, 10.0, 20.0}) {
      Records r = row(20, d, "sharp", 0,
                      100 + 40 * (d - 1.2) * (d - 1.2) + 0.05 * (sr - 8) * (sr - 8), 50, 1.0);
      r["side_rake_deg"] = sr;
      rows.push_back(r);
    }
  SummaryOptions o;
  o.surface_x = "doc_mm", o.surface_y = "side_rake_deg";
  o.plots_dir = file("plots");
  const Records out = summarize_surface(rows, o);
  ASSERT_EQ(out["groups"].size(), 1u);
  EXPECT_NEAR(out["groups"][0]["doc_mm_at_min"].get<double>(), 1.2, 1e-9);
  EXPECT_NEAR(out["groups"][0]["side_rake_deg_at_min"].get<double>(), 8.0, 1e-9);
  EXPECT_NEAR(out["groups"][0]["e_min_mpa"].get<double>(), 100.0, 1e-9);
  EXPECT_TRUE(std::filesystem::exists(file("plots/surface_doc_mm_side_rake_deg.csv")));
  o.surface_y = "colour";
  EXPECT_THROW(summarize_surface(rows, o), std::invalid_argument);
}

}  // namespace
}  // namespace rockcut
