// `rockcut compare` on synthetic result rows with answers worked by hand: matching on the
// parameters both tables have (empty reference cells match anything), the mean and 95 %
// Student t interval over seeds, ratio and "inside", and the errors that name a column.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "campaign/analysis/compare.h"
#include "support.h"

namespace rockcut {
namespace {

using Json = nlohmann::ordered_json;

Json row(double p, double doc, int seed, double e, double m,
         const std::string& material = "vosges-3d") {
  Json r;
  r["dim"] = "3d";
  r["material"] = material;
  r["fidelity"] = "quick";
  r["seed"] = seed;
  r["cutter"] = "circular";
  r["edge"] = "sharp";
  r["chamfer_angle_deg"] = 45.0;  // a default the sharp reference row leaves empty
  r["back_rake_deg"] = 15.0;
  r["side_rake_deg"] = 0.0;
  r["doc_mm"] = doc;
  r["confinement_mpa"] = p;
  r["e_mpa"] = e;
  r["m"] = m;
  r["ft_mean_n"] = e * 2.0;
  r["ft_std_n"] = e * 0.5;
  r["fn_mean_n"] = e * 2.0 / m;
  r["window_found"] = 1;
  return r;
}

class Compare : public testing_support::ScratchDirTest {
 protected:
  std::string reference(const std::string& text) {
    const std::string path = file("reference.csv");
    std::ofstream(path) << text;
    return path;
  }
};

const char* kAppendixC =
    "conf_mpa,side_rake_deg,back_rake_deg,doc_mm,cutter,shape,chamfer_angle_deg,chamfer_len_mm,"
    "wearflat_len_mm,"
    "ac_mm2,ft_n,ft_std_n,fn_n,fn_std_n,e_mpa,m,source_section,note\n"
    "20,0,15,1,circular,sharp,,,,4.77,1452,160,870,100,304,1.67,C.1,\n"
    "40,0,15,1,circular,sharp,,,,4.77,2240,200,1445,100,470,1.55,C.1,\"a note, with a comma\"\n"
    "20,0,30,1,circular,sharp,,,,4.77,1452,160,870,100,999,1.00,C.2,\n";

TEST_F(Compare, MeanIntervalRatioAndInsideWorkedByHand) {
  Json rows = Json::array();
  // E 300, 310, 320: mean 310, sd 10, t(0.975, 2) = 4.302653 -> half-width 24.841.
  rows.push_back(row(20, 1, 1, 300, 1.5));
  rows.push_back(row(20, 1, 2, 310, 1.6));
  rows.push_back(row(20, 1, 3, 320, 1.7));
  rows.push_back(row(40, 1, 1, 600, 1.2));  // one seed: no interval
  rows.push_back(row(0, 1, 1, 50, 1.0));    // no reference row at 0 MPa
  CompareOptions o;
  o.reference = reference(kAppendixC);
  const Comparison c = compare_with_reference(rows, o);
  ASSERT_EQ(c.rows.size(), 2u);
  EXPECT_EQ(c.model_groups, 3u);
  EXPECT_EQ(c.unmatched_groups, 1u);
  const Json& a = c.rows[0];
  EXPECT_EQ(a["confinement_mpa"].get<double>(), 20.0);
  EXPECT_EQ(a["n"].get<int>(), 3);
  EXPECT_NEAR(a["e_mpa_mean"].get<double>(), 310.0, 1e-9);
  const double half = 4.302652729749464 * 10.0 / std::sqrt(3.0);
  EXPECT_NEAR(a["e_mpa_ci95"][0].get<double>(), 310.0 - half, 1e-6);
  EXPECT_NEAR(a["e_mpa_ci95"][1].get<double>(), 310.0 + half, 1e-6);
  EXPECT_EQ(a["e_ref_mpa"].get<double>(), 304.0);
  EXPECT_NEAR(a["e_ratio"].get<double>(), 310.0 / 304.0, 1e-12);
  EXPECT_TRUE(a["e_ref_inside"].get<bool>());  // |304 - 310| < 24.8
  // +-24.8 of 310 is +-8.0 %: three replicates reach the default +-10 %; for +-5 % (15.5)
  // four give t(0.975, 3) 10 / 2 = 15.9, five 2.7764 x 10 / sqrt 5 = 12.4.
  EXPECT_NEAR(a["e_mpa_ci95_pct"].get<double>(), 100.0 * half / 310.0, 1e-9);
  EXPECT_EQ(a["e_mpa_replicates_needed"].get<int>(), 3);
  EXPECT_FALSE(a.contains("ft_cv_replicates_needed"));  // a spread is compared, not planned
  o.precision_pct = 5.0;
  EXPECT_EQ(compare_with_reference(rows, o).rows[0]["e_mpa_replicates_needed"].get<int>(), 5);
  o.precision_pct = 10.0;
  EXPECT_NEAR(a["m_mean"].get<double>(), 1.6, 1e-12);
  EXPECT_EQ(a["m_ref"].get<double>(), 1.67);
  EXPECT_NEAR(a["ft_ratio"].get<double>(), 620.0 / 1452.0, 1e-12);
  EXPECT_NEAR(a["ft_cv_mean"].get<double>(), 0.25, 1e-12);
  EXPECT_NEAR(a["ft_cv_ref"].get<double>(), 160.0 / 1452.0, 1e-12);
  EXPECT_EQ(a["reference_source_section"].get<std::string>(), "C.1");
  const Json& b = c.rows[1];
  EXPECT_EQ(b["n"].get<int>(), 1);
  EXPECT_TRUE(b["e_mpa_ci95"].is_null());
  EXPECT_TRUE(b["e_mpa_replicates_needed"].is_null());  // one seed: no spread to plan from
  EXPECT_TRUE(b["e_ref_inside"].is_null());
  EXPECT_NEAR(b["e_ratio"].get<double>(), 600.0 / 470.0, 1e-12);
  EXPECT_EQ(b["reference_note"].get<std::string>(), "a note, with a comma");
}

TEST_F(Compare, ReferenceOutsideTheIntervalSaysNo) {
  Json rows = Json::array();
  for (int s = 1; s <= 4; ++s) rows.push_back(row(20, 1, s, 500 + s, 1.0 + 0.01 * s));
  CompareOptions o;
  o.reference = reference(kAppendixC);
  const Comparison c = compare_with_reference(rows, o);
  ASSERT_EQ(c.rows.size(), 1u);
  EXPECT_FALSE(c.rows[0]["e_ref_inside"].get<bool>());
  EXPECT_FALSE(c.rows[0]["m_ref_inside"].get<bool>());
}

// The replicates' drifts decide whether a point settled: +25/+27/+29 % (mean 27, sd 2,
// half-width 4.97) is drifting although no single cut's test said so; -20/+5/+15 % is
// not (its interval holds 0); +4/+5/+6 % is significant but below the 10 % that matters.
TEST_F(Compare, ThePointIsDriftingWhenItsReplicatesDriftTogether) {
  auto point = [&](double p, std::initializer_list<double> drifts) {
    Json rows = Json::array();
    int seed = 1;
    for (double d : drifts) {
      Json r = row(p, 1, seed++, 300, 1.5);
      r["ft_drift_pct"] = d;
      r["steady_state"] = "steady";
      rows.push_back(r);
    }
    return rows;
  };
  CompareOptions o;
  o.reference = reference(kAppendixC);
  const Json a = compare_with_reference(point(20, {25, 27, 29}), o).rows.at(0);
  EXPECT_EQ(a["steady_state"], "drifting");
  EXPECT_NEAR(a["ft_drift_pct_mean"].get<double>(), 27.0, 1e-12);
  EXPECT_NEAR(a["ft_drift_pct_ci95"][0].get<double>(),
              27.0 - 4.302652729749464 * 2.0 / std::sqrt(3.0), 1e-9);
  EXPECT_EQ(a["drifting_cuts"].get<int>(), 0);
  EXPECT_EQ(compare_with_reference(point(20, {-20, 5, 15}), o).rows.at(0)["steady_state"],
            "steady");
  EXPECT_EQ(compare_with_reference(point(20, {4, 5, 6}), o).rows.at(0)["steady_state"], "steady");
  // One cut: its own test; records without a drift (older ones): unknown.
  Json one = point(40, {30});
  one[0]["steady_state"] = "drifting";
  EXPECT_EQ(compare_with_reference(one, o).rows.at(0)["steady_state"], "drifting");
  Json old = Json::array({row(40, 1, 1, 600, 1.2), row(40, 1, 2, 610, 1.2)});
  EXPECT_EQ(compare_with_reference(old, o).rows.at(0)["steady_state"], "unknown");
}

TEST_F(Compare, GroupsOutsideTheReferenceAreLabelled) {
  Json rows = Json::array();
  rows.push_back(row(20, 1, 1, 300, 1.5, "card-a"));
  rows.push_back(row(20, 1, 1, 400, 1.5, "card-b"));
  CompareOptions o;
  o.reference = reference(kAppendixC);
  const Comparison c = compare_with_reference(rows, o);
  ASSERT_EQ(c.rows.size(), 2u);
  EXPECT_EQ(c.rows[0]["group"].get<std::string>(), "material=card-a");
  EXPECT_EQ(c.rows[1]["group"].get<std::string>(), "material=card-b");
}

// A study rerun after a model change lands beside its old rows with the same parameters:
// the two physics versions are two points, not one pooled over both.
TEST_F(Compare, RowsOfTwoPhysicsVersionsAreNotPooled) {
  Json rows = Json::array();
  for (int seed : {1, 2}) {
    Json old_row = row(20, 1, seed, 300, 1.5), new_row = row(20, 1, seed, 200, 1.5);
    old_row["physics_version"] = "2026.12.20.1";
    new_row["physics_version"] = "2026.12.22.1";
    rows.push_back(old_row), rows.push_back(new_row);
  }
  CompareOptions o;
  o.reference = reference(kAppendixC);
  const Comparison c = compare_with_reference(rows, o);
  ASSERT_EQ(c.rows.size(), 2u);
  EXPECT_EQ(c.rows[0]["group"].get<std::string>(), "physics_version=2026.12.20.1");
  EXPECT_EQ(c.rows[0]["n"], 2);
  EXPECT_DOUBLE_EQ(c.rows[0]["e_mpa_mean"].get<double>(), 300.0);
  EXPECT_EQ(c.rows[1]["group"].get<std::string>(), "physics_version=2026.12.22.1");
  EXPECT_DOUBLE_EQ(c.rows[1]["e_mpa_mean"].get<double>(), 200.0);
}

TEST_F(Compare, AnUnknownColumnIsNamedAndSkipLeavesItOut) {
  Json rows = Json::array();
  rows.push_back(row(20, 1, 1, 300, 1.5));
  CompareOptions o;
  o.reference = reference("conf_mpa,doc_mm,bit_wear_grade,e_mpa\n20,1,3,304\n");
  try {
    compare_with_reference(rows, o);
    FAIL() << "an unknown column must be named";
  } catch (const ReferenceError& e) {
    EXPECT_NE(std::string(e.what()).find("bit_wear_grade"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--skip"), std::string::npos) << e.what();
  }
  o.skip = {"bit_wear_grade"};
  const Comparison c = compare_with_reference(rows, o);
  ASSERT_EQ(c.rows.size(), 1u);
  EXPECT_NEAR(c.rows[0]["e_ratio"].get<double>(), 300.0 / 304.0, 1e-12);
}

TEST_F(Compare, AMeasuredCellThatIsNotANumberNamesItsLine) {
  CompareOptions o;
  o.reference = reference("conf_mpa,doc_mm,e_mpa\n20,1,304\n40,1,4 70\n");
  try {
    compare_with_reference(Json::array(), o);
    FAIL() << "a bad number must be named";
  } catch (const ReferenceError& e) {
    EXPECT_NE(std::string(e.what()).find(":3: column 'e_mpa'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rockcut
