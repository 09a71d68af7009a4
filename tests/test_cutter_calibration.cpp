// The cutter-contact calibration's pieces: the shipped target (the named reference subset,
// held out from protocol 1), its objective worked by hand, and errors that name the key
// and line of a bad target file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/cutting/cutter_calibration.h"
#include "support.h"

namespace rockcut {
namespace {

class CutterCalibration : public testing_support::ScratchDirTest {};

// Two targets fit on the same reference points.
void expect_same_points(const CuttingTarget& a, const CuttingTarget& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].confinement, b.points[i].confinement);
    EXPECT_EQ(a.points[i].doc, b.points[i].doc);
    EXPECT_EQ(a.points[i].e, b.points[i].e);
    EXPECT_EQ(a.points[i].m, b.points[i].m);
  }
}

TEST_F(CutterCalibration, ShippedTargetIsTheNamedSubsetOutsideProtocolOne) {
  const CuttingTarget t = load_cutting_target("cutting-vosges");
  EXPECT_TRUE(is_cutting_target("cutting-vosges"));
  EXPECT_FALSE(is_cutting_target("lab-vosges"));
  ASSERT_EQ(t.points.size(), 2u);
  EXPECT_EQ(t.cutter.shape, "circular");
  EXPECT_EQ(t.cutter.back_rake_deg, 15.0);
  EXPECT_GE(t.seeds.size(), 3u);
  for (const CuttingTargetPoint& p : t.points) {
    // Protocol 1 validates at 0 / 20 / 40 MPa and DOC 0.5 / 1.5 mm: none of them is fitted.
    EXPECT_NE(p.doc, 0.5e-3);
    EXPECT_NE(p.doc, 1.5e-3);
  }
  // The values of sharp_circular_sr0_br15.csv at 10 and 30 MPa, DOC 1 mm.
  EXPECT_DOUBLE_EQ(t.points[0].e, 205e6);
  EXPECT_DOUBLE_EQ(t.points[0].m, 1.52);
  EXPECT_DOUBLE_EQ(t.points[1].e, 387e6);
  EXPECT_DOUBLE_EQ(t.points[1].m, 1.61);
}

// The 2D target fits the 2D cutter on the same two reference cuts, at the profile the 2D
// validation reports, with the product's mud loads (docs/cutting-experiments.md, E25).
TEST_F(CutterCalibration, TheTwoDimensionalTargetIsTheSameSubsetForThePolylineCutter) {
  const CuttingTarget t3 = load_cutting_target("cutting-vosges");
  const CuttingTarget t2 = load_cutting_target("cutting-vosges-2d");
  EXPECT_EQ(t2.cutter.shape, "polyline2d");
  EXPECT_EQ(t2.fidelity, "standard");
  EXPECT_EQ(t2.confinement_loads, kDefaultConfinementLoads);
  EXPECT_EQ(t3.confinement_loads, kDefaultConfinementLoads);
  expect_same_points(t2, t3);
}

// The pile's edge is fitted alone (the friction stays the card's) on the friction's
// subset, with the rule it belongs to, at the profile protocol 1 is checked at (E32).
TEST_F(CutterCalibration, ThePileEdgeTargetFitsOnlyTheEdgeOnTheSameSubset) {
  const CuttingTarget f = load_cutting_target("cutting-vosges");
  const CuttingTarget t = load_cutting_target("cutting-vosges-pile-edge");
  EXPECT_EQ(f.fit, "friction");
  EXPECT_EQ(t.fit, "pile_edge");
  EXPECT_EQ(t.confinement_loads, "permeable-pile-centres");
  EXPECT_EQ(t.fidelity, "standard");
  EXPECT_DOUBLE_EQ(t.fit_min(), 0.25e-3);
  EXPECT_DOUBLE_EQ(t.fit_max(), 2.0e-3);
  EXPECT_EQ(f.fit_max(), f.friction_max);
  expect_same_points(t, f);
  Material card;
  card.cutter_friction = 0.2;
  const Material edged = with_cutting_parameter(card, t, 1.5e-3);
  EXPECT_EQ(edged.pile_edge, 1.5e-3);
  EXPECT_EQ(edged.cutter_friction, 0.2);
  const Material rubbed = with_cutting_parameter(card, f, 0.3);
  EXPECT_EQ(rubbed.cutter_friction, 0.3);
  EXPECT_EQ(rubbed.pile_edge, 0.0);
}

// The search closes in on the minimum within its budget on either range, not stopping at
// its first evaluation: a parabola with its minimum at 1.1 mm (the edge, a range of
// 1.75e-3 m) and at 0.3 (the friction).
TEST_F(CutterCalibration, TheSearchClosesInOnTheMinimumOfEitherParameter) {
  for (const auto& [name, best] :
       {std::pair{"cutting-vosges-pile-edge", 1.1e-3}, std::pair{"cutting-vosges", 0.3}}) {
    SCOPED_TRACE(name);
    const CuttingTarget t = load_cutting_target(name);
    std::vector<double> tried;
    search_cutting_parameter(t, 8, [&, best = best](double x) {
      tried.push_back(x);
      return std::pow((x - best) / (t.fit_max() - t.fit_min()), 2);
    });
    EXPECT_GE(tried.size(), 4u);
    EXPECT_LE(tried.size(), 8u);
    double closest = tried.front();
    for (double x : tried) {
      EXPECT_GE(x, t.fit_min());
      EXPECT_LE(x, t.fit_max());
      if (std::abs(x - best) < std::abs(closest - best)) closest = x;
    }
    EXPECT_LT(std::abs(closest - best), 0.02 * (t.fit_max() - t.fit_min()));
  }
}

TEST_F(CutterCalibration, ObjectiveIsTheSumOfSquaredLogRatios) {
  CuttingTarget t;
  t.points = {{10e6, 1e-3, 200e6, 1.5}, {30e6, 1e-3, 400e6, 1.6}};
  EXPECT_DOUBLE_EQ(cutting_objective(t, {200e6, 400e6}, {1.5, 1.6}), 0.0);
  const double j =
      std::pow(std::log(2.0), 2) + std::pow(std::log(0.5), 2) + std::pow(std::log(1.1), 2);
  EXPECT_NEAR(cutting_objective(t, {400e6, 400e6}, {0.75, 1.76}), j, 1e-12);
  // A cut that lost the rock (no force) is the worst, not a NaN.
  EXPECT_GT(cutting_objective(t, {0.0, 400e6}, {1.5, 1.6}), 50.0);
}

TEST_F(CutterCalibration, BadTargetsNameTheKeyAndLine) {
  auto refused = [&](const std::string& text, const std::string& what) {
    const std::string path = file("target.yaml");
    std::ofstream(path) << text;
    try {
      load_cutting_target(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  const std::string good =
      "name: t\nkind: cutting\npoints:\n  - {confinement_mpa: 10, doc_mm: 1, e_mpa: 205, m: "
      "1.52}\n";
  const std::string path = file("good.yaml");
  std::ofstream(path) << good;
  EXPECT_EQ(load_cutting_target(path).points.size(), 1u);
  refused("name: t\npoints: []\n", "key 'kind'");
  refused(good + "colour: red\n", ":5: key 'colour': unknown key");
  refused(
      "name: t\nkind: cutting\npoints:\n  - {confinement_mpa: 10, doc_mm: 1, e_mpa: lots, m: 1}\n",
      ":4: key 'e_mpa': not a number");
  refused(
      "name: t\nkind: cutting\npoints:\n  - {confinement_mpa: 10, doc_mm: 0, e_mpa: 205, m: 1}\n",
      "positive doc");
  refused(good + "fidelity: sublime\n", "key 'fidelity'");
  refused(good + "friction_range: [0.5, 0.1]\n", "min < max");
  refused(good + "confinement_loads: everywhere\n", ":5: key 'confinement_loads'");
  refused(good + "cutter_mud: lots\n", ":5: key 'cutter_mud'");
  refused(good + "fit: stiffness\n", ":5: key 'fit'");
  refused(good + "pile_edge_range_mm: [0.5, 2]\n", "only with fit: pile_edge");
  refused(good + "fit: pile_edge\nconfinement_loads: permeable-pile-centres\n",
          "key 'pile_edge_range_mm'");
  refused(good + "fit: pile_edge\npile_edge_range_mm: [0.5, 2]\n", "permeable-pile-centres");
  refused(good +
              "fit: pile_edge\nconfinement_loads: permeable-pile-centres\n"
              "pile_edge_range_mm: [2, 1]\n",
          ":7: key 'pile_edge_range_mm': needs 0 <= min < max");
  const std::string edge = file("edge.yaml");
  std::ofstream(edge) << good
                      << "fit: pile_edge\nconfinement_loads: permeable-pile-centres\n"
                         "pile_edge_range_mm: [0.5, 2]\n";
  EXPECT_DOUBLE_EQ(load_cutting_target(edge).fit_max(), 2e-3);
}

}  // namespace
}  // namespace rockcut
