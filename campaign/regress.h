// Regression of stored quantities against a baseline: every per-pass cut quantity and
// every lab quantity of a study (the nightly suite), exact when the baseline was made
// on the same platform (compiler, CPU, build), within documented per-quantity
// tolerances otherwise. Reports what moved, by how much, against which tolerance.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rockcut {

struct Tolerance {
  double rel = 0.0;  // |now - baseline| <= rel |baseline| + abs
  double abs = 0.0;
};

// The cross-platform tolerance of each compared quantity (docs/regression.md says why).
const std::vector<std::pair<std::string, Tolerance>>& regress_quantities();

// Compiler, build type, CPU tuning and model, physics version: equal signatures give
// bit-identical results.
std::string platform_signature();

// {case label: {"kind": cut|lab, "job_id": ..., "passes"|"lab": {quantity: value}}} from a
// finished campaign database.
nlohmann::ordered_json collect_regress_values(const std::string& db_path);

struct QuantityChange {
  std::string case_label;
  std::string where;  // "pass 1", "lab"
  std::string quantity;
  double baseline = 0.0, now = 0.0;
  double allowed = 0.0;  // the absolute difference the tolerance allows (0 when exact)
  bool regression = false;
};

struct RegressReport {
  bool exact = false;  // same platform as the baseline
  std::string platform, baseline_platform;
  std::size_t cases = 0, compared = 0;
  std::vector<std::string> case_labels;  // compared cases, in baseline order
  std::vector<QuantityChange> changes;  // every quantity that moved at all
  std::vector<std::string> missing;     // in the baseline, not in this run (or failed)
  std::vector<std::string> unexpected;  // in this run, not in the baseline
  std::size_t regressions() const;
  bool passed() const { return regressions() == 0 && missing.empty() && unexpected.empty(); }
};

RegressReport compare_with_baseline(const nlohmann::ordered_json& baseline,
                                    const nlohmann::ordered_json& values,
                                    const std::string& platform);

// The baseline file: provenance (code version, commit, date, host, platform) and values.
nlohmann::ordered_json make_baseline(const nlohmann::ordered_json& values, const std::string& study);

void write_junit(const RegressReport& r, const std::string& suite, const std::string& path);

}  // namespace rockcut
