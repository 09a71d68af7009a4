#include "campaign/regress.h"

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "campaign/query.h"
#include "campaign/store.h"
#include "core/version.h"

namespace rockcut {

const std::vector<std::pair<std::string, Tolerance>>& regress_quantities() {
  // Geometry is exact to rounding; the rest is a chaotic many-body response to the last
  // bit of every contact, so another compiler or CPU moves it like another specimen would.
  static const std::vector<std::pair<std::string, Tolerance>> q = {
      {"ac_mm2", {1e-6, 0.0}},         {"e_mpa", {0.35, 5.0}},          {"s_mpa", {0.35, 5.0}},
      {"m", {0.35, 0.1}},              {"ft_mean_n", {0.35, 5.0}},      {"fn_mean_n", {0.35, 5.0}},
      {"ft_std_n", {0.5, 5.0}},        {"cracks_tension", {0.35, 10.0}}, {"cracks_shear", {0.5, 10.0}},
      {"peak_stress_mpa", {0.05, 0.5}}, {"young_modulus_gpa", {0.05, 0.05}},
      {"poisson_ratio", {0.15, 0.02}}, {"lab_cracks_tension", {0.35, 10.0}},
      {"lab_cracks_shear", {0.5, 10.0}}};
  return q;
}

std::string platform_signature() {
  std::string cpu = "unknown cpu";
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
#if defined(__VERSION__)
  const std::string compiler = __VERSION__;
#else
  const std::string compiler = "unknown compiler";
#endif
#if defined(__AVX512F__)
  const char* isa = "avx512";
#elif defined(__AVX2__)
  const char* isa = "avx2";
#else
  const char* isa = "baseline";
#endif
  return fmt::format("gcc {} | {} | {} | {} | physics {}", compiler, kBuildType, isa, cpu, kPhysicsVersion);
}

nlohmann::ordered_json collect_regress_values(const std::string& db) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  QueryOptions q;
  q.sql = "SELECT cj.label, j.job_id, j.kind, j.status FROM campaign_jobs cj JOIN jobs j ON j.job_id = cj.job_id "
          "ORDER BY cj.position";
  for (const auto& r : query_database(db, q)) {
    if (r["status"] != "done") continue;  // a failed case is missing: a regression
    nlohmann::ordered_json c;
    c["kind"] = r["kind"];
    c["job_id"] = r["job_id"];
    out[r["label"].get<std::string>()] = c;
  }
  std::map<std::string, std::string> label_of;
  for (const auto& [label, c] : out.items()) label_of[c["job_id"].get<std::string>()] = label;
  QueryOptions cuts;
  cuts.kind = "cut";
  for (const auto& r : query_database(db, cuts)) {
    const auto it = label_of.find(r["job_id"].get<std::string>());
    if (it == label_of.end()) continue;
    nlohmann::ordered_json v;
    for (const auto& [name, tol] : regress_quantities())
      if (r.contains(name)) v[name] = r[name];
    out[it->second]["passes"][fmt::format("{}", r["pass"].get<long long>())] = v;
  }
  QueryOptions lab;
  lab.kind = "lab";
  for (const auto& r : query_database(db, lab)) {
    const auto it = label_of.find(r["job_id"].get<std::string>());
    if (it == label_of.end()) continue;
    nlohmann::ordered_json v;
    for (const char* k : {"peak_stress_mpa", "young_modulus_gpa", "poisson_ratio"}) v[k] = r[k];
    v["lab_cracks_tension"] = r["cracks_tension"];
    v["lab_cracks_shear"] = r["cracks_shear"];
    out[it->second]["lab"] = v;
  }
  return out;
}

std::size_t RegressReport::regressions() const {
  std::size_t n = 0;
  for (const auto& c : changes) n += c.regression ? 1 : 0;
  return n;
}

namespace {

void compare_group(const std::string& label, const std::string& where, const nlohmann::ordered_json& base,
                   const nlohmann::ordered_json& now, bool exact, RegressReport& r) {
  for (const auto& [name, tol] : regress_quantities()) {
    if (!base.contains(name)) continue;
    ++r.compared;
    const auto& b = base[name];
    const auto& n = now.contains(name) ? now[name] : nlohmann::ordered_json();
    QuantityChange c{label, where, name, 0.0, 0.0, 0.0, false};
    if (b.is_null() || n.is_null()) {
      if (b.is_null() && n.is_null()) continue;  // both undefined (no window, no Ac): equal
      c.baseline = b.is_number() ? b.get<double>() : NAN;
      c.now = n.is_number() ? n.get<double>() : NAN;
      c.regression = true;
      r.changes.push_back(c);
      continue;
    }
    c.baseline = b.get<double>();
    c.now = n.get<double>();
    if (c.baseline == c.now) continue;
    c.allowed = exact ? 0.0 : tol.rel * std::abs(c.baseline) + tol.abs;
    c.regression = !(std::abs(c.now - c.baseline) <= c.allowed);
    r.changes.push_back(c);
  }
}

}  // namespace

RegressReport compare_with_baseline(const nlohmann::ordered_json& baseline, const nlohmann::ordered_json& values,
                                    const std::string& platform) {
  RegressReport r;
  r.platform = platform;
  r.baseline_platform = baseline.value("provenance", nlohmann::ordered_json::object()).value("platform", "");
  r.exact = r.baseline_platform == platform;
  const auto& cases = baseline.at("cases");
  for (const auto& [label, base] : cases.items()) {
    if (!values.contains(label)) {
      r.missing.push_back(label);
      continue;
    }
    ++r.cases;
    r.case_labels.push_back(label);
    const auto& now = values[label];
    if (base.contains("passes"))
      for (const auto& [pass, bv] : base["passes"].items()) {
        if (!now.contains("passes") || !now["passes"].contains(pass)) {
          r.missing.push_back(label + " pass " + pass);
          continue;
        }
        compare_group(label, "pass " + pass, bv, now["passes"][pass], r.exact, r);
      }
    if (base.contains("lab")) compare_group(label, "lab", base["lab"], now.value("lab", nlohmann::ordered_json::object()), r.exact, r);
  }
  for (const auto& [label, v] : values.items())
    if (!cases.contains(label)) r.unexpected.push_back(label);
  return r;
}

nlohmann::ordered_json make_baseline(const nlohmann::ordered_json& values, const std::string& study) {
  nlohmann::ordered_json b;
  b["study"] = study;
  b["provenance"] = {{"code_version", kVersion},
                     {"git_commit", git_commit()},
                     {"physics_version", kPhysicsVersion},
                     {"date", utc_now()},
                     {"host", host_name()},
                     {"platform", platform_signature()}};
  b["cases"] = values;
  return b;
}

namespace {

std::string xml(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

}  // namespace

void write_junit(const RegressReport& r, const std::string& suite, const std::string& path) {
  std::map<std::string, std::vector<const QuantityChange*>> by_case;
  for (const auto& c : r.changes) by_case[c.case_label].push_back(&c);
  std::ostringstream body;
  std::size_t tests = 0, failures = 0;
  auto testcase = [&](const std::string& name, const std::string& failure) {
    ++tests;
    body << fmt::format("  <testcase classname=\"{}\" name=\"{}\">\n", xml(suite), xml(name));
    if (!failure.empty()) {
      ++failures;
      body << fmt::format("    <failure message=\"regression\">{}</failure>\n", xml(failure));
    }
    body << "  </testcase>\n";
  };
  for (const auto& m : r.missing) testcase(m, "missing from this run (failed or removed)");
  for (const auto& u : r.unexpected) testcase(u, "not in the baseline (run with --update-baseline)");
  for (const auto& label : r.case_labels) {
    std::string failure;
    for (const auto* c : by_case[label])
      if (c->regression)
        failure += fmt::format("{} {}: baseline {} now {} (allowed difference {})\n", c->where, c->quantity,
                               c->baseline, c->now, c->allowed);
    testcase(label, failure);
  }
  std::ofstream out(path);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << fmt::format("<testsuites><testsuite name=\"{}\" tests=\"{}\" failures=\"{}\">\n", xml(suite), tests, failures);
  out << body.str() << "</testsuite></testsuites>\n";
  if (!out) throw std::runtime_error(path + ": cannot write the JUnit report");
}

}  // namespace rockcut
