// The regression check: identical runs pass exactly, a deliberate small change of a
// contact parameter is caught, tolerances apply only across platforms, and missing
// cases fail.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include "campaign/regress.h"
#include "campaign/runner.h"
#include "campaign/study.h"
#include "support.h"

namespace rockcut {
namespace {

using testing_support::ScratchDirTest;

class Regress : public ScratchDirTest {
 protected:
  nlohmann::ordered_json run(const std::string& cards, const std::string& name) {
    const Study st = parse_study(R"(study: reg
kind: cut
defaults: {dim: 2d, fidelity: test, cut_length_mm: 3, velocity_m_s: 4, material: card}
points:
  - {doc_mm: 1.0, confinement_mpa: 0}
  - {doc_mm: 1.0, confinement_mpa: 10}
)", "reg.yaml", cards);
    RunOptions o;
    o.quiet = true;
    o.write_files = false;
    o.materials_dir = cards;
    o.cache_dir = file("specimens");
    run_study(st, file(name), o);
    return collect_regress_values(file(name));
  }
  // The 2D card with its grains' contact modulus scaled.
  std::string card_dir(const std::string& name, double modulus_factor) {
    const std::string dir = file(name);
    std::filesystem::create_directories(dir);
    std::ifstream in(ROCKCUT_SOURCE_DIR "/materials/vosges-2d.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string key = "  contact_modulus_gpa: ";
    const auto at = text.find(key);
    EXPECT_NE(at, std::string::npos);
    const auto end = text.find('\n', at);
    const double gpa = std::stod(text.substr(at + key.size(), end - at - key.size()));
    text.replace(at, end - at, key + fmt::format("{:.17g}", gpa * modulus_factor));
    std::ofstream(dir + "/card.yaml") << text;
    return dir;
  }
};

TEST_F(Regress, IdenticalRunPassesExactlyAndASmallContactChangeIsCaught) {
  const nlohmann::ordered_json base = make_baseline(run(card_dir("a", 1.0), "a.db"), "reg");
  const RegressReport same = compare_with_baseline(base, run(card_dir("b", 1.0), "b.db"), platform_signature());
  EXPECT_TRUE(same.exact);
  EXPECT_EQ(same.cases, 2u);
  EXPECT_GT(same.compared, 10u);
  EXPECT_TRUE(same.changes.empty());
  EXPECT_TRUE(same.passed());
  // Contact modulus 1 % stiffer: the same cases, other numbers.
  const RegressReport changed = compare_with_baseline(base, run(card_dir("c", 1.01), "c.db"), platform_signature());
  EXPECT_EQ(changed.cases, 2u);
  EXPECT_GT(changed.regressions(), 0u);
  EXPECT_FALSE(changed.passed());
  write_junit(changed, "reg", file("junit.xml"));
  std::ifstream j(file("junit.xml"));
  const std::string xml((std::istreambuf_iterator<char>(j)), std::istreambuf_iterator<char>());
  EXPECT_NE(xml.find("<failure"), std::string::npos);
  EXPECT_NE(xml.find("tests=\"2\""), std::string::npos) << xml;
}

TEST_F(Regress, TolerancesApplyAcrossPlatformsOnly) {
  nlohmann::ordered_json values = {{"case", {{"kind", "lab"}, {"lab", {{"peak_stress_mpa", 70.0}, {"young_modulus_gpa", 8.0}}}}}};
  nlohmann::ordered_json base = make_baseline(values, "t");
  nlohmann::ordered_json moved = values;
  moved["case"]["lab"]["peak_stress_mpa"] = 71.0;  // 1.4 %: inside 5 % + 0.5 MPa
  base["provenance"]["platform"] = "another machine";
  const RegressReport other = compare_with_baseline(base, moved, platform_signature());
  EXPECT_FALSE(other.exact);
  ASSERT_EQ(other.changes.size(), 1u);
  EXPECT_FALSE(other.changes[0].regression);
  EXPECT_NEAR(other.changes[0].allowed, 0.05 * 70.0 + 0.5, 1e-12);
  moved["case"]["lab"]["peak_stress_mpa"] = 80.0;
  EXPECT_EQ(compare_with_baseline(base, moved, platform_signature()).regressions(), 1u);
  base["provenance"]["platform"] = platform_signature();
  moved["case"]["lab"]["peak_stress_mpa"] = 70.000000001;  // exact on the same platform
  EXPECT_EQ(compare_with_baseline(base, moved, platform_signature()).regressions(), 1u);
}

TEST_F(Regress, MissingAndUnexpectedCasesFail) {
  nlohmann::ordered_json values = {{"a", {{"kind", "lab"}, {"lab", {{"peak_stress_mpa", 70.0}}}}}};
  const nlohmann::ordered_json base = make_baseline(values, "t");
  const RegressReport gone = compare_with_baseline(base, nlohmann::ordered_json::object(), platform_signature());
  EXPECT_EQ(gone.missing.size(), 1u);
  EXPECT_FALSE(gone.passed());
  nlohmann::ordered_json more = values;
  more["b"] = values["a"];
  EXPECT_EQ(compare_with_baseline(base, more, platform_signature()).unexpected.size(), 1u);
}

}  // namespace
}  // namespace rockcut
