// The regression check: identical runs pass exactly (on any thread count), a deliberate
// small change of a contact or bond parameter is caught, round-off tolerances apply only
// on other numerics, replicate ensembles are judged by their statistics, and missing
// cases fail.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "campaign/ensemble_stats.h"
#include "campaign/regress.h"
#include "campaign/runner.h"
#include "campaign/study.h"
#include "support.h"

namespace rockcut {
namespace {

using testing_support::ScratchDirTest;

class Regress : public ScratchDirTest {
 protected:
  nlohmann::ordered_json run(const std::string& cards, const std::string& name, int threads = 0) {
    const Study st = parse_study(R"(study: reg
kind: cut
defaults: {dim: 2d, fidelity: test, cut_length_mm: 3, velocity_m_s: 4, material: card}
points:
  - {doc_mm: 1.0, confinement_mpa: 0}
  - {doc_mm: 1.0, confinement_mpa: 10}
)",
                                 "reg.yaml", cards);
    RunOptions o;
    o.threads_per_job = threads;
    o.jobs = threads > 0 ? 1 : 0;
    o.quiet = true;
    o.write_files = false;
    o.cache_dir = file("specimens");
    run_study(st, file(name), o);
    return collect_regress_values(file(name));
  }
  // The 2D card with the first value after `key` (e.g. the grains' contact modulus, the
  // cement's tensile strength mean) scaled.
  std::string card_dir(const std::string& name,
                       const std::string& key = "contact_modulus_gpa:", double factor = 1.0) {
    const std::string dir = file(name);
    std::filesystem::create_directories(dir);
    std::string text = testing_support::read_text(ROCKCUT_SOURCE_DIR "/materials/vosges-2d.yaml");
    const auto at = text.find(key);
    EXPECT_NE(at, std::string::npos) << key;
    const auto num = text.find_first_of("0123456789", at + key.size());
    const auto end = text.find_first_not_of("0123456789.eE+-", num);
    const double v = std::stod(text.substr(num, end - num));
    text.replace(num, end - num, fmt::format("{:.17g}", v * factor));
    std::ofstream(dir + "/card.yaml") << text;
    return dir;
  }
};

TEST_F(Regress, IdenticalRunPassesExactlyOnAnyThreadCountAndSmallChangesAreCaught) {
  const nlohmann::ordered_json base = make_baseline(run(card_dir("a"), "a.db", 1), "reg");
  const RegressReport same =
      compare_with_baseline(base, run(card_dir("b"), "b.db", 2), platform_signature());
  EXPECT_TRUE(same.exact);
  EXPECT_EQ(same.cases, 2u);
  EXPECT_GT(same.checks.size(), 10u);
  EXPECT_EQ(same.moved(), 0u);
  EXPECT_EQ(same.statistical_tests(), 0u);  // each case run once: deterministic checks
  EXPECT_TRUE(same.passed());
  // Contact modulus 1 % stiffer, or the cement 5 % weaker: the same cases, other numbers.
  for (const auto& [key, factor] :
       {std::pair{"contact_modulus_gpa:", 1.01}, {"tensile_strength_mpa:", 0.95}}) {
    const RegressReport changed = compare_with_baseline(
        base, run(card_dir(fmt::format("c{}", factor), key, factor), "c.db"), platform_signature());
    EXPECT_EQ(changed.cases, 2u);
    EXPECT_GT(changed.regressions(), 0u) << key;
    EXPECT_FALSE(changed.passed());
    std::filesystem::remove(file("c.db"));
    if (factor != 1.01) continue;
    write_junit(changed, "reg", file("junit.xml"));
    const std::string xml = testing_support::read_text(file("junit.xml"));
    EXPECT_NE(xml.find("<failure"), std::string::npos);
    EXPECT_NE(xml.find("pass 1 | e_mpa | exact"), std::string::npos) << xml;
  }
}

// On other numerics a deterministic case ran on another packing: only its geometry is
// compared (to rounding), the rest is reported as not comparable and fails nothing.
TEST_F(Regress, OnOtherNumericsOnlyGeometryIsComparedExactlyOtherwise) {
  nlohmann::ordered_json values = {
      {"case", {{"kind", "cut"}, {"passes", {{"1", {{"ac_mm2", 4.5}, {"e_mpa", 70.0}}}}}}}};
  nlohmann::ordered_json base = make_baseline(values, "t");
  nlohmann::ordered_json moved = values;
  moved["case"]["passes"]["1"]["e_mpa"] = 140.0;  // another packing's sample
  base["provenance"]["platform"] = "gcc 12 | Release | native (another CPU), not portable";
  const RegressReport other = compare_with_baseline(base, moved, platform_signature());
  EXPECT_FALSE(other.exact);
  EXPECT_EQ(other.regressions(), 0u);
  EXPECT_EQ(other.not_comparable(), 1u);
  EXPECT_EQ(other.moved(), 0u);
  moved["case"]["passes"]["1"]["ac_mm2"] = 4.5 * (1.0 + 1e-6);  // geometry is geometry
  EXPECT_EQ(compare_with_baseline(base, moved, platform_signature()).regressions(), 1u);
  base["provenance"]["platform"] = platform_signature();
  moved = values;
  moved["case"]["passes"]["1"]["e_mpa"] = 70.000000001;  // exact on the same numerics
  const RegressReport same = compare_with_baseline(base, moved, platform_signature());
  EXPECT_TRUE(same.exact);
  EXPECT_EQ(same.regressions(), 1u);
}

std::vector<double> sample(const nlohmann::ordered_json& values) {
  std::vector<double> x;
  for (const auto& v : values["case"]["lab"]["peak_stress_mpa"]) x.push_back(v.get<double>());
  return x;
}

// Synthetic ensembles of a lab case: the same distribution passes whatever the draws, a
// 10 % weaker rock fails on its peak stress, a 4x wider spread fails Brown-Forsythe.
TEST_F(Regress, EnsemblesAreJudgedByTheirStatistics) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> peak(70.0, 2.0), modulus(8.0, 0.1);
  auto ensemble = [&](double scale, double spread, int n = 8) {
    nlohmann::ordered_json lab = {{"peak_stress_mpa", nlohmann::ordered_json::array()},
                                  {"young_modulus_gpa", nlohmann::ordered_json::array()}};
    for (int k = 0; k < n; ++k) {
      lab["peak_stress_mpa"].push_back(scale * (70.0 + spread * (peak(rng) - 70.0)));
      lab["young_modulus_gpa"].push_back(modulus(rng));
    }
    return nlohmann::ordered_json{{"case",
                                   {{"kind", "lab"},
                                    {"check", "statistical"},
                                    {"replicates", n},
                                    {"job_ids", std::vector<std::string>(n, "j")},
                                    {"lab", lab}}}};
  };
  const nlohmann::ordered_json base = make_baseline(ensemble(1.0, 1.0), "t");
  EXPECT_EQ(base["cases"]["case"]["lab"]["peak_stress_mpa"]["n"], 8);
  EXPECT_NEAR(base["cases"]["case"]["lab"]["peak_stress_mpa"]["mean"].get<double>(), 70.0, 2.0);
  const RegressReport same = compare_with_baseline(base, ensemble(1.0, 1.0), platform_signature());
  EXPECT_EQ(same.statistical_tests(), 3u);  // two means, the peak's spread
  EXPECT_TRUE(same.passed());
  for (const RegressCheck& c : same.checks) {
    EXPECT_GT(c.p_holm, 0.01) << c.quantity;
    if (c.test == "welch-t") {
      EXPECT_GT(c.detectable, 0.0);
    }
  }
  const RegressReport weaker =
      compare_with_baseline(base, ensemble(0.9, 1.0), platform_signature());
  ASSERT_EQ(weaker.regressions(), 1u);
  for (const RegressCheck& c : weaker.checks)
    if (c.regression) {
      EXPECT_EQ(c.quantity + " " + c.test, "peak_stress_mpa welch-t");
    }
  // (Brown-Forsythe is robust, not powerful: a spread 4x wider needs ensembles of ~24.)
  const RegressReport wilder = compare_with_baseline(make_baseline(ensemble(1.0, 1.0, 24), "t"),
                                                     ensemble(1.0, 4.0, 24), platform_signature());
  bool spread_failed = false;
  for (const RegressCheck& c : wilder.checks) {
    spread_failed |= c.regression && c.test == "brown-forsythe";
  }
  EXPECT_TRUE(spread_failed);
  // With seeds, replicate k pairs with replicate k: a 3 % weaker rock on the same specimens
  // is caught, where the unpaired test (sd 3 %, n 8) would not see it.
  nlohmann::ordered_json seeded = ensemble(1.0, 1.0);
  seeded["case"]["seeds"] = nlohmann::ordered_json::parse("[1, 2, 3, 4, 5, 6, 7, 8]");
  const nlohmann::ordered_json seeded_base = make_baseline(seeded, "t");
  nlohmann::ordered_json weaker_same_specimens = seeded;
  for (auto& v : weaker_same_specimens["case"]["lab"]["peak_stress_mpa"])
    v = v.get<double>() * (0.97 + 0.001 * peak(rng) / 70.0);
  const RegressReport paired =
      compare_with_baseline(seeded_base, weaker_same_specimens, platform_signature());
  bool paired_failed = false;
  for (const RegressCheck& c : paired.checks) {
    if (c.quantity == "peak_stress_mpa" && c.test == "paired-t") {
      paired_failed = c.regression;
      EXPECT_EQ(c.pairs, 8u);
      EXPECT_LT(c.detectable, 0.03 * 70.0);
    }
  }
  EXPECT_TRUE(paired_failed);
  EXPECT_GT(welch_t_test(summarize(sample(weaker_same_specimens)), summarize(sample(seeded))).p,
            0.001);
  // A run with a replicate failed is missing that replicate.
  nlohmann::ordered_json short_run = ensemble(1.0, 1.0);
  short_run["case"]["replicates"] = 9;
  EXPECT_FALSE(compare_with_baseline(base, short_run, platform_signature()).passed());
}

// Replicates of one point (jobs differing by their seed) are one statistical case.
TEST_F(Regress, ReplicatesFormOneStatisticalCase) {
  const std::string cards = card_dir("r");
  const Study st = parse_study(R"(study: rep
kind: cut
replicates: 3
defaults: {dim: 2d, fidelity: test, cut_length_mm: 2, velocity_m_s: 4, material: card, doc_mm: 1.0}
)",
                               "rep.yaml", cards);
  RunOptions o;
  o.quiet = true;
  o.write_files = false;
  o.cache_dir = file("specimens");
  run_study(st, file("rep.db"), o);
  const nlohmann::ordered_json v = collect_regress_values(file("rep.db"));
  ASSERT_EQ(v.size(), 1u) << v.dump(1);
  const auto& c = v.begin().value();
  EXPECT_EQ(v.begin().key().find("seed"), std::string::npos);
  EXPECT_EQ(c["check"], "statistical");
  EXPECT_EQ(c["seeds"], nlohmann::ordered_json::parse("[1, 2, 3]"));
  ASSERT_EQ(c["passes"]["1"]["e_mpa"].size(), 3u);
  const RegressReport r = compare_with_baseline(make_baseline(v, "rep"), v, platform_signature());
  EXPECT_TRUE(r.passed());
  EXPECT_GT(r.statistical_tests(), 0u);
}

TEST_F(Regress, MissingAndUnexpectedCasesFail) {
  nlohmann::ordered_json values = {{"a", {{"kind", "lab"}, {"lab", {{"peak_stress_mpa", 70.0}}}}}};
  const nlohmann::ordered_json base = make_baseline(values, "t");
  const RegressReport gone =
      compare_with_baseline(base, nlohmann::ordered_json::object(), platform_signature());
  EXPECT_EQ(gone.missing.size(), 1u);
  EXPECT_FALSE(gone.passed());
  nlohmann::ordered_json more = values;
  more["b"] = values["a"];
  EXPECT_EQ(compare_with_baseline(base, more, platform_signature()).unexpected.size(), 1u);
}

}  // namespace
}  // namespace rockcut
