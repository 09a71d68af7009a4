// Fingerprints: one bit anywhere changes them, and `rockcut fingerprint` (a fresh packing,
// a lab curve, cut signals) gives the same hashes on one thread and on two.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "campaign/slurm.h"
#include "core/io/fingerprint.h"

namespace rockcut {
namespace {

TEST(Fingerprint, OneBitAnywhereChangesIt) {
  Table t;
  t.columns = {{"x", "mm", {0.0, 0.1, 0.2}}, {"ft", "N", {1.5, 2.5, 3.5}}};
  const std::string h = fingerprint_of(t);
  EXPECT_EQ(h.size(), 16u);
  Table same = t;
  same.attributes["wall_s"] = "12";  // attributes are provenance, not results
  EXPECT_EQ(fingerprint_of(same), h);
  Table last_bit = t;
  last_bit.columns[1].values[2] = std::nextafter(3.5, 4.0);
  EXPECT_NE(fingerprint_of(last_bit), h);
  Table renamed = t;
  renamed.columns[1].name = "fn";
  EXPECT_NE(fingerprint_of(renamed), h);

  Specimen s;
  s.position = {Vec3(0, 0, 0), Vec3(1e-3, 0, 0)};
  s.radius = {0.5e-3, 0.5e-3};
  s.zone = {0, 0};
  s.bonds = {BondRecord{0, 1, 0.5e-3, 50e6, 60e6}};
  const std::string hs = fingerprint_of(s);
  s.bonds[0].tensile_strength = std::nextafter(50e6, 0.0);
  EXPECT_NE(fingerprint_of(s), hs);
}

TEST(Fingerprint, TheCommandGivesTheSameHashesOnOneAndTwoThreads) {
#if defined(__SANITIZE_ADDRESS__)
  // 5 s of engine twice is ~5 min under the sanitizers; the Release suite runs it, and
  // the sanitizers see the same code paths in the lab, cut and generation tests.
  GTEST_SKIP() << "the Release build runs this test";
#endif
  auto hashes = [](const char* threads) {
    const CommandResult r =
        run_command({ROCKCUT_EXE, "fingerprint", "--threads", threads, "--format", "json"});
    EXPECT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    std::vector<std::string> h;
    for (const auto& f : j.at("fingerprints")) h.push_back(f.at("fingerprint"));
    return h;
  };
  const std::vector<std::string> one = hashes("1"), two = hashes("2");
  ASSERT_EQ(one.size(), 5u);
  EXPECT_EQ(one, two);
}

}  // namespace
}  // namespace rockcut
