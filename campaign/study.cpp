#include "campaign/study.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/cutting/cutter.h"
#include "core/rock/specimen_generation.h"

namespace rockcut {

namespace {

// The number-looking names Study::label prints without quotes.
std::string level_text(const Params& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array()) {
    std::string s;
    for (const auto& e : v) {
      std::string pass;
      for (const auto& [k, x] : e.items())
        pass += (pass.empty() ? "" : " ") + k + "=" + level_text(x);
      s += (s.empty() ? "" : "; ") + pass;
    }
    return "[" + s + "]";
  }
  return v.dump();
}

bool same_value(const Params& a, const Params& b) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    return std::abs(x - y) <= 1e-12 * std::max(1.0, std::abs(x));
  }
  return a == b;
}

// A rule matches when every key it names has (one of) its value(s).
bool matches(const Params& rule, const Params& point) {
  for (const auto& [k, v] : rule.items()) {
    if (!point.contains(k)) return false;
    const Params& x = point.at(k);
    if (v.is_array() && !x.is_array()) {
      if (std::none_of(v.begin(), v.end(), [&](const Params& e) { return same_value(e, x); }))
        return false;
    } else if (!same_value(v, x)) {
      return false;
    }
  }
  return true;
}

struct Unit {  // one factor, or a zip group varying together
  std::vector<std::string> names;
  std::vector<std::vector<Params>> rows;  // rows[i][k]: value of names[k]
};

class Expander {
 public:
  Expander(const YamlDocument& doc, const std::string& materials_dir)
      : doc_(doc), s_(doc.json), materials_dir_(materials_dir) {}

  Study run() {
    Study st;
    st.file = doc_.file;
    st.source = s_;
    st.name = s_.at("study").get<std::string>();
    st.kind = s_.at("kind").get<std::string>();
    st.description = s_.value("description", "");
    defaults_ = s_.value("defaults", Params::object());
    cutters_ = s_.value("cutters", Params::object());
    check_cutter_names();
    const std::vector<Unit> units = build_units(st);
    st.replicates = replicate_rule(st.kind);
    const int replicates = st.replicates.max;
    if (replicates > 1 && s_.value("factors", Params::object()).contains("seed"))
      fail("/replicates", "give replicates or a seed factor, not both");
    const std::uint64_t seed0 = defaults_.value("seed", 1ULL);
    const Params excludes = s_.value("exclude", Params::array());
    std::set<std::string> seen;
    auto add = [&](Params point, Params levels, const std::string& origin) {
      std::vector<JobSpec> point_jobs;
      for (int r = 0; r < replicates; ++r) {
        Params pt = point, lv = levels;
        if (replicates > 1)
          pt["seed"] = seed0 + static_cast<std::uint64_t>(r), lv["seed"] = pt["seed"];
        apply_cutter(pt);
        JobSpec job;
        try {
          static_cast<ResolvedJob&>(job) = resolve_job(st.kind, pt, materials_dir_);
        } catch (const std::exception& e) {
          fail(origin_of(e.what(), origin),
               fmt::format("job {} ({}): {}", st.jobs.size() + 1, levels_label(lv), e.what()));
        }
        job.levels = lv;
        if (seen.insert(job.id).second) point_jobs.push_back(std::move(job));
      }
      if (!st.replicates.adaptive()) {
        for (JobSpec& j : point_jobs) st.jobs.push_back(std::move(j));
        return;
      }
      if (point_jobs.empty()) return;  // the same point twice
      const std::size_t first = std::min(point_jobs.size(), std::size_t(st.replicates.min));
      st.jobs.insert(st.jobs.end(), point_jobs.begin(), point_jobs.begin() + first);
      st.point_replicates.push_back(std::move(point_jobs));
    };
    // Full factorial: the first factor varies slowest.
    std::vector<std::size_t> at(units.size(), 0);
    const bool any = !units.empty();
    for (bool more = true; more;) {
      Params point = defaults_, levels = Params::object();
      for (std::size_t u = 0; u < units.size(); ++u)
        for (std::size_t k = 0; k < units[u].names.size(); ++k) {
          point[units[u].names[k]] = units[u].rows[at[u]][k];
          levels[units[u].names[k]] = units[u].rows[at[u]][k];
        }
      const bool excluded = std::any_of(excludes.begin(), excludes.end(),
                                        [&](const Params& r) { return matches(r, point); });
      if (!excluded && (any || !s_.contains("points"))) add(point, levels, "/factors");
      more = false;
      for (std::size_t u = units.size(); u-- > 0;) {
        if (++at[u] < units[u].rows.size()) {
          more = true;
          break;
        }
        at[u] = 0;
      }
    }
    const Params points = s_.value("points", Params::array());
    for (std::size_t i = 0; i < points.size(); ++i) {
      Params point = defaults_;
      for (const auto& [k, v] : points[i].items()) point[k] = v;
      add(point, points[i], fmt::format("/points/{}", i));
    }
    if (st.jobs.empty()) fail("/exclude", "the design is empty: every point is excluded");
    return st;
  }

 private:
  // `replicates: N`, or `{min, max, precision_pct}` (the schema has checked the types).
  ReplicateRule replicate_rule(const std::string& kind) const {
    ReplicateRule r;
    if (!s_.contains("replicates")) return r;
    const Params& v = s_["replicates"];
    if (v.is_number_integer()) {
      r.min = r.max = v.get<int>();
      return r;
    }
    r.min = v.at("min").get<int>();
    r.max = v.at("max").get<int>();
    r.precision_pct = v.at("precision_pct").get<double>();
    if (r.max < r.min)
      fail("/replicates/max", fmt::format("max ({}) is below min ({})", r.max, r.min));
    if (r.min < 2 && r.max > r.min)
      fail("/replicates/min", "a spread needs at least 2 replicates to start from");
    if (r.adaptive() && kind != "cut")
      fail("/replicates", "replicates chosen from the scatter of E and M need a cut study");
    return r;
  }

  [[noreturn]] void fail(const std::string& pointer, const std::string& why) const {
    throw InputError(fmt::format("{}: {}: {}", doc_.where(pointer), key_path(pointer), why));
  }

  // Points an expansion error at the factor (or default) it names, if it names one.
  std::string origin_of(const std::string& what, const std::string& origin) const {
    const std::string key = what.substr(0, what.find(':'));
    const std::string base = key.substr(0, key.find_first_of(".["));
    for (const std::string& where : {origin, std::string("/factors"), std::string("/defaults")}) {
      const std::string p = where + "/" + base;
      if (doc_.positions.count(p)) return p;
    }
    return origin;
  }

  void check_cutter_names() const {
    std::set<std::string> shapes;
    for (const auto& n : cutter_shape_names()) shapes.insert(n);
    const Params factors = s_.value("factors", Params::object());
    std::vector<std::pair<std::string, Params>> uses;
    if (factors.contains("cutter"))
      for (std::size_t i = 0; i < factors["cutter"].size(); ++i)
        uses.emplace_back(fmt::format("/factors/cutter/{}", i), factors["cutter"][i]);
    if (defaults_.contains("cutter")) uses.emplace_back("/defaults/cutter", defaults_["cutter"]);
    for (const auto& [ptr, v] : uses) {
      const std::string name = v.get<std::string>();
      if (!cutters_.contains(name) && !shapes.count(name)) {
        std::string known;
        for (const auto& [k, x] : cutters_.items()) known += (known.empty() ? "" : ", ") + k;
        for (const auto& n : shapes) known += (known.empty() ? "" : ", ") + n;
        fail(ptr, fmt::format("unknown cutter '{}' (named cutters and shapes: {})", name, known));
      }
    }
    for (const auto& [name, bundle] : cutters_.items()) {
      const std::string shape = bundle.at("cutter").get<std::string>();
      if (!shapes.count(shape))
        fail("/cutters/" + pointer_token(name) + "/cutter",
             fmt::format("unknown cutter shape '{}'", shape));
    }
  }

  // A named cutter sets its shape and geometry unless the job sets them itself.
  void apply_cutter(Params& point) const {
    if (!point.contains("cutter")) return;
    const std::string name = point["cutter"].get<std::string>();
    if (!cutters_.contains(name)) return;
    const Params factors = s_.value("factors", Params::object());
    for (const auto& [k, v] : cutters_[name].items())
      if (k == "cutter" || !factors.contains(k)) point[k] = v;
    point["cutter_name"] = name;
  }

  std::vector<Unit> build_units(Study& st) const {
    const Params factors = s_.value("factors", Params::object());
    const Params zips = s_.value("zip", Params::array());
    std::map<std::string, std::size_t> group_of;
    for (std::size_t g = 0; g < zips.size(); ++g)
      for (std::size_t k = 0; k < zips[g].size(); ++k) {
        const std::string n = zips[g][k].get<std::string>();
        const std::string ptr = fmt::format("/zip/{}/{}", g, k);
        if (!factors.contains(n)) fail(ptr, fmt::format("'{}' is not a factor", n));
        if (group_of.count(n)) fail(ptr, fmt::format("factor '{}' is in two zip groups", n));
        group_of[n] = g;
        if (factors[n].size() != factors[zips[g][0].get<std::string>()].size())
          fail(ptr, fmt::format("zipped factors need lists of one length: '{}' has {}, '{}' has {}",
                                n, factors[n].size(), zips[g][0].get<std::string>(),
                                factors[zips[g][0].get<std::string>()].size()));
      }
    std::vector<Unit> units;
    std::set<std::size_t> done;
    for (const auto& [name, values] : factors.items()) {
      st.factor_names.push_back(name);
      if (!group_of.count(name)) {
        Unit u{{name}, {}};
        for (const auto& v : values) u.rows.push_back({v});
        units.push_back(std::move(u));
        continue;
      }
      const std::size_t g = group_of[name];
      if (!done.insert(g).second) continue;
      Unit u;
      for (const auto& n : zips[g]) u.names.push_back(n.get<std::string>());
      for (std::size_t i = 0; i < values.size(); ++i) {
        std::vector<Params> row;
        for (const auto& n : u.names) row.push_back(factors[n][i]);
        u.rows.push_back(row);
      }
      units.push_back(std::move(u));
    }
    return units;
  }

  const YamlDocument& doc_;
  const Params& s_;
  std::string materials_dir_;
  Params defaults_, cutters_;
};

}  // namespace

std::string levels_label(const Params& levels) {
  std::string s;
  for (const auto& [k, v] : levels.items()) s += (s.empty() ? "" : ", ") + k + "=" + level_text(v);
  return s.empty() ? "defaults" : s;
}

namespace {

// A suite runs several studies as one campaign (the nightly regression: cuts and lab
// tests together); each job's label starts with the member study it comes from.
Study expand_suite(const YamlDocument& doc, const std::string& materials_dir,
                   const std::vector<std::string>& set) {
  Study st;
  st.file = doc.file;
  st.source = doc.json;
  st.name = doc.json.at("study").get<std::string>();
  st.kind = "suite";
  st.description = doc.json.value("description", "");
  const std::filesystem::path here = std::filesystem::path(doc.file).parent_path();
  std::set<std::string> seen;
  const Params& members = doc.json.at("studies");
  for (std::size_t i = 0; i < members.size(); ++i) {
    const std::filesystem::path member = here / members[i].get<std::string>();
    if (!std::filesystem::exists(member))
      throw InputError(fmt::format("{}: studies[{}]: no such study file '{}'",
                                   doc.where(fmt::format("/studies/{}", i)), i, member.string()));
    const Study m = load_study(member.string(), materials_dir, set);
    if (m.kind == "suite")
      throw InputError(fmt::format("{}: studies[{}]: a suite cannot hold another suite",
                                   doc.where(fmt::format("/studies/{}", i)), i));
    if (m.replicates.adaptive())  // its later rounds would be lost in the suite's one list
      throw InputError(fmt::format(
          "{}: studies[{}]: {} chooses its replicates from the scatter; a suite runs fixed "
          "counts (replicates: N), or run that study on its own",
          doc.where(fmt::format("/studies/{}", i)), i, member.string()));
    for (const std::string& f : m.factor_names)
      if (std::find(st.factor_names.begin(), st.factor_names.end(), f) == st.factor_names.end())
        st.factor_names.push_back(f);
    for (JobSpec job : m.jobs) {
      Params levels = {{"study", m.name}};
      for (const auto& [k, v] : job.levels.items()) levels[k] = v;
      job.levels = levels;
      if (seen.insert(job.id).second) st.jobs.push_back(std::move(job));
    }
  }
  return st;
}

}  // namespace

Study parse_study(const std::string& yaml_text, const std::string& file,
                  const std::string& materials_dir, const std::vector<std::string>& set) {
  YamlDocument doc = parse_yaml_document(yaml_text, file);
  if (!doc.json.is_object())
    throw InputError(file + ": a study file is a map (study, kind, factors, ...)");
  for (const std::string& kv : set) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(fmt::format("--set '{}': expected KEY=VALUE", kv));
    const std::string key = kv.substr(0, eq);
    const YamlDocument value = parse_yaml_document(kv.substr(eq + 1), "--set " + key);
    // A factor takes the levels given (one value or a list): the study's other factors
    // and replicates stay, so the jobs are those of the whole study at these levels.
    // In a zip group its lists would no longer pair: the study is to be edited there.
    if (doc.json.contains("factors") && doc.json["factors"].contains(key)) {
      for (const auto& group : doc.json.value("zip", Params::array()))
        for (const auto& name : group)
          if (name == key)
            throw InputError(fmt::format(
                "--set {}: '{}' is zipped with other factors of {}; edit the study instead", kv,
                key, file));
      doc.json["factors"][key] = value.json.is_array() ? value.json : Params::array({value.json});
      continue;
    }
    // A suite has no defaults of its own: it passes every override to its members.
    if (doc.json.value("kind", "") == "suite") continue;
    // The replicates are the study's, not a default of its jobs: the same seeds 1..N, so
    // fewer replicates are the first jobs of more.
    if (key == "replicates")
      doc.json["replicates"] = value.json;
    else
      doc.json["defaults"][key] = value.json;
  }
  const std::vector<std::string> errors = schema_errors(doc);
  if (!errors.empty()) {
    std::string msg = fmt::format("{} does not follow schemas/study.schema.json:", file);
    for (const auto& e : errors) msg += "\n  " + e;
    throw InputError(msg);
  }
  if (doc.json.at("kind") == "suite") return expand_suite(doc, materials_dir, set);
  return Expander(doc, materials_dir).run();
}

Study load_study(const std::string& path, const std::string& materials_dir,
                 const std::vector<std::string>& set) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the study file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_study(ss.str(), path, materials_dir, set);
}

SpecimenBuild specimens_to_build(const std::vector<JobSpec>& jobs,
                                 const std::vector<std::size_t>& positions,
                                 const std::string& cache_dir) {
  const std::string dir = cache_dir.empty() ? default_specimen_cache_dir() : cache_dir;
  SpecimenBuild b;
  std::set<std::string> seen;
  for (std::size_t i : positions) {
    const JobSpec& j = jobs.at(i);
    if (j.specimen_key.empty() || !seen.insert(j.specimen_key).second) continue;
    if (specimen_in_cache(dir, j.specimen_key)) continue;
    ++b.count;
    b.seconds += j.estimate.specimen_seconds;
  }
  return b;
}

}  // namespace rockcut
