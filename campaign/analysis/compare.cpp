#include "campaign/analysis/compare.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "campaign/analysis/summary.h"
#include "campaign/ensemble_stats.h"
#include "campaign/job.h"
#include "campaign/output.h"
#include "core/cutting/cut_signal.h"
#include "core/io/table_io.h"

namespace rockcut {

namespace {

using Json = nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A reference column that says which point a row is: its model parameter column.
struct ParameterColumn {
  const char* reference;
  const char* model;
};
const std::vector<ParameterColumn> kParameters = {{"conf_mpa", "confinement_mpa"},
                                                  {"confinement_mpa", "confinement_mpa"},
                                                  {"side_rake_deg", "side_rake_deg"},
                                                  {"back_rake_deg", "back_rake_deg"},
                                                  {"doc_mm", "doc_mm"},
                                                  {"cutter", "cutter"},
                                                  {"shape", "edge"},
                                                  {"edge", "edge"},
                                                  {"chamfer_angle_deg", "chamfer_angle_deg"},
                                                  {"chamfer_len_mm", "chamfer_length_mm"},
                                                  {"chamfer_length_mm", "chamfer_length_mm"},
                                                  {"wearflat_len_mm", "wearflat_mm"},
                                                  {"wearflat_mm", "wearflat_mm"},
                                                  {"diameter_mm", "diameter_mm"},
                                                  {"velocity_m_s", "velocity_m_s"},
                                                  {"cutter_name", "cutter_name"},
                                                  {"material", "material"},
                                                  {"fidelity", "fidelity"},
                                                  {"dim", "dim"},
                                                  {"setup", "setup"}};

// A measured reference column, the model result it is compared with, and the names of
// the output keys: <base>[_<unit>]_mean, <base>_ref[_<unit>], <base>_ratio.
struct Quantity {
  const char* reference;
  const char* model;
  const char* base;
  const char* unit;
};
const std::vector<Quantity> kQuantities = {
    {"e_mpa", "e_mpa", "e", "mpa"},   {"m", "m", "m", ""},
    {"s_mpa", "s_mpa", "s", "mpa"},   {"ft_n", "ft_mean_n", "ft", "n"},
    {"fn_n", "fn_mean_n", "fn", "n"}, {"ac_mm2", "ac_mm2", "ac", "mm2"}};

// Spreads of a force over the steady window: compared as the coefficient of variation
// (std / mean), the scatter brief section 8 speaks of.
struct Spread {
  const char* reference;  // std column
  const char* mean_reference;
  const char* model_std;
  const char* model_mean;
  const char* base;
};
const std::vector<Spread> kSpreads = {{"ft_std_n", "ft_n", "ft_std_n", "ft_mean_n", "ft_cv"},
                                      {"fn_std_n", "fn_n", "fn_std_n", "fn_mean_n", "fn_cv"}};

// Text carried along, never matched on.
const std::set<std::string> kAnnotations = {"source_section", "source", "note", "comment"};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::optional<double> number(const std::string& s) { return parse_number(s); }

bool same_value(const Json& model, const std::string& ref) {
  if (model.is_null()) return false;
  if (model.is_number()) {
    const auto v = number(ref);
    if (!v) return false;
    const double a = model.get<double>();
    return std::abs(a - *v) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(*v)});
  }
  if (model.is_string()) return lower(model.get<std::string>()) == lower(ref);
  return false;
}

struct Layout {
  std::vector<std::pair<std::size_t, std::string>> parameters;  // column index, model column
  std::vector<std::pair<std::size_t, const Quantity*>> quantities;
  std::vector<std::tuple<std::size_t, std::size_t, const Spread*>> spreads;  // std, mean columns
  std::vector<std::size_t> annotations;
};

Layout layout_of(const TextTable& t, const CompareOptions& o) {
  Layout l;
  std::vector<std::string> unknown;
  auto index_of = [&](const std::string& name) -> std::optional<std::size_t> {
    for (std::size_t k = 0; k < t.header.size(); ++k)
      if (t.header[k] == name) return k;
    return std::nullopt;
  };
  for (const std::string& s : o.skip)
    if (!index_of(s))
      throw ReferenceError(
          fmt::format("{}: --skip {}: the table has no such column", o.reference, s));
  for (std::size_t k = 0; k < t.header.size(); ++k) {
    const std::string& h = t.header[k];
    if (std::find(o.skip.begin(), o.skip.end(), h) != o.skip.end()) continue;
    if (kAnnotations.count(h)) {
      l.annotations.push_back(k);
      continue;
    }
    bool known = false;
    for (const auto& p : kParameters)
      if (h == p.reference) l.parameters.emplace_back(k, p.model), known = true;
    for (const auto& q : kQuantities)
      if (h == q.reference) l.quantities.emplace_back(k, &q), known = true;
    for (const auto& s : kSpreads)
      if (h == s.reference) {
        known = true;
        if (const auto mean = index_of(s.mean_reference)) l.spreads.emplace_back(k, *mean, &s);
      }
    if (!known) unknown.push_back(h);
  }
  if (!unknown.empty()) {
    std::string list;
    for (const auto& u : unknown) list += (list.empty() ? "" : ", ") + u;
    throw ReferenceError(fmt::format(
        "{}: column{} {} cannot be mapped onto a model parameter or result (rockcut compare "
        "--help lists the columns it knows); leave {} out on purpose with --skip",
        o.reference, unknown.size() > 1 ? "s" : "", list, unknown.size() > 1 ? "them" : "it"));
  }
  if (l.parameters.empty())
    throw ReferenceError(
        fmt::format("{}: no column names a cut parameter (e.g. conf_mpa, doc_mm)", o.reference));
  if (l.quantities.empty())
    throw ReferenceError(
        fmt::format("{}: no column holds a result to compare (e.g. e_mpa, m)", o.reference));
  // Every measured cell must be a number (or empty): a typo is named, not compared.
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    for (const auto& [k, q] : l.quantities)
      if (!t.rows[r][k].empty() && !number(t.rows[r][k]))
        throw ReferenceError(fmt::format("{}:{}: column '{}': '{}' is not a number", o.reference,
                                         t.lines[r], t.header[k], t.rows[r][k]));
  return l;
}

Json interval(double lo, double hi) {
  return std::isfinite(lo) && std::isfinite(hi) ? Json::array({lo, hi}) : Json();
}

void add_quantity(Json& row, const std::vector<double>& values, double ref, const std::string& base,
                  const std::string& unit, const CompareOptions& o, bool plan_replicates) {
  const double level = o.level;
  std::vector<double> v;
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  const std::string u = unit.empty() ? "" : "_" + unit;
  const SampleSummary s = summarize(v);
  const double half = s.n >= 2 ? t_interval_half_width(s, level) : kNaN;
  const double mean = s.n > 0 ? s.mean : kNaN;
  row[base + u + "_mean"] = finite_or_null(mean);
  row[base + u + "_sd"] = s.n >= 2 ? Json(s.sd) : Json();
  row[base + u + "_ci95"] = interval(mean - half, mean + half);
  if (plan_replicates) {  // what the spread says: the interval in % and the n for the target
    const PrecisionPlan plan = precision_plan(s, o.precision_pct, level);
    row[base + u + "_ci95_pct"] = finite_or_null(plan.half_width_pct);
    row[base + u + "_replicates_needed"] =
        plan.replicates_needed > 0 ? Json(plan.replicates_needed) : Json();
  }
  row[base + "_ref" + u] = finite_or_null(ref);
  const bool ratio_ok = std::isfinite(ref) && ref != 0.0;
  row[base + "_ratio"] = ratio_ok ? finite_or_null(mean / ref) : Json();
  row[base + "_ratio_ci95"] =
      ratio_ok ? interval((mean - half) / ref, (mean + half) / ref) : Json();
  row[base + "_ref_inside"] =
      std::isfinite(half) && std::isfinite(ref) ? Json(std::abs(ref - mean) <= half) : Json();
}

// Whether a point's cuts had settled. One cut's drift test (core/cutting/cut_signal.h) is weak:
// its ten batch means scatter by 10-20 % in a chipping or crushing cut. The replicates'
// drifts pin a common trend down far better: the point is "drifting" when their mean
// drift's interval excludes 0 and the mean exceeds WindowPrecision::kSteadyDriftPct (one
// cut: its own test). Its E then depends on how far the cut went.
void add_drift(Json& row, const std::vector<const Json*>& cuts, double level) {
  std::vector<double> v;
  std::size_t flagged = 0;
  for (const Json* m : cuts) {
    const double d = number_field(*m, "ft_drift_pct");
    if (std::isfinite(d)) v.push_back(d);
    flagged += m->value("steady_state", Json()) == "drifting";
  }
  const SampleSummary s = summarize(v);
  const double half = s.n >= 2 ? t_interval_half_width(s, level) : kNaN;
  row["ft_drift_pct_mean"] = s.n > 0 ? Json(s.mean) : Json();
  row["ft_drift_pct_ci95"] = s.n >= 2 ? interval(s.mean - half, s.mean + half) : Json();
  row["drifting_cuts"] = flagged;
  std::string state = "unknown";
  if (s.n >= 2)
    state = std::abs(s.mean) > half && std::abs(s.mean) > WindowPrecision::kSteadyDriftPct
                ? "drifting"
                : "steady";
  else if (cuts.size() == 1 && cuts.front()->contains("steady_state") &&
           (*cuts.front())["steady_state"].is_string())
    state = (*cuts.front())["steady_state"].get<std::string>();
  row["steady_state"] = state;
}

Json plot_comparison(const Json& rows, const std::string& base, const std::string& unit,
                     const std::string& label, const std::string& split_by,
                     const CompareOptions& o) {
  Json files = Json::array();
  if (o.plots_dir.empty() || rows.empty()) return files;
  const std::string u = unit.empty() ? "" : "_" + unit;
  std::map<std::string, std::vector<const Json*>> series;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& r : rows) {
    const double ref = number_field(r, base + "_ref" + u),
                 mean = number_field(r, base + u + "_mean");
    if (!std::isfinite(ref) || !std::isfinite(mean)) continue;
    std::string name = r.value("group", std::string());
    if (!split_by.empty() && r.contains(split_by))
      name += (name.empty() ? "" : ", ") + split_by + " " + label_text(r.at(split_by));
    series[name.empty() ? "model" : name].push_back(&r);
    lo = std::min({lo, ref, mean}), hi = std::max({hi, ref, mean});
  }
  if (series.empty()) return files;
  std::vector<Column> cols;
  PlotSpec p;
  p.title = fmt::format("{}: model (mean, {:g} % interval over replicates) against reference",
                        label, 100.0 * o.level);
  p.x_label = "reference " + label;
  p.y_label = "model " + label;
  int n = 0;
  for (const auto& [name, rs] : series) {
    ++n;
    Column x{fmt::format("ref{}", n), "", {}}, y{fmt::format("mean{}", n), "", {}},
        ylo{fmt::format("lo{}", n), "", {}}, yhi{fmt::format("hi{}", n), "", {}};
    for (const Json* r : rs) {
      const double mean = number_field(*r, base + u + "_mean");
      x.values.push_back(number_field(*r, base + "_ref" + u));
      y.values.push_back(mean);
      const Json& ci = r->at(base + u + "_ci95");
      ylo.values.push_back(ci.is_array() ? ci[0].get<double>() : mean);
      yhi.values.push_back(ci.is_array() ? ci[1].get<double>() : mean);
    }
    p.series.push_back({x.name, y.name, name, true, n});
    p.intervals[y.name] = {ylo.name, yhi.name};
    cols.insert(cols.end(), {x, y, ylo, yhi});
  }
  Column lx{"diag_x", "", {0.0, 1.05 * hi}}, ly{"diag_y", "", {0.0, 1.05 * hi}};
  cols.insert(cols.end(), {lx, ly});
  p.series.push_back({lx.name, ly.name, "model = reference", false, 0});
  std::size_t len = 0;
  for (const auto& c : cols) len = std::max(len, c.values.size());
  Table t;
  for (auto& c : cols) c.values.resize(len, kNaN);
  t.columns = cols;
  std::filesystem::create_directories(o.plots_dir);
  const std::string stem = o.plots_dir + "/compare_" + base;
  for (const char* ext : {".png", ".svg"})
    if (write_plot(t, p, stem + ext)) files.push_back(stem + ext);
  write_csv(t, stem + ".csv");
  (void)lo;
  return files;
}

}  // namespace

std::vector<std::string> reference_column_help() {
  std::vector<std::string> out;
  for (const auto& p : kParameters)
    out.push_back(fmt::format("{} -> {} (matched)", p.reference, p.model));
  for (const auto& q : kQuantities)
    out.push_back(fmt::format("{} -> {} (compared)", q.reference, q.model));
  for (const auto& s : kSpreads)
    out.push_back(fmt::format("{} -> {} / {} (compared as {})", s.reference, s.model_std,
                              s.model_mean, s.base));
  for (const auto& a : kAnnotations) out.push_back(fmt::format("{} (carried along)", a));
  return out;
}

Comparison compare_with_reference(const Json& cut_rows, const CompareOptions& o) {
  TextTable t;
  try {
    t = read_csv_text(o.reference);
  } catch (const std::runtime_error& e) {
    throw ReferenceError(e.what());
  }
  const Layout l = layout_of(t, o);
  const std::vector<RowGroup> groups = group_rows(cut_rows, {});
  Comparison c;
  c.model_groups = groups.size();
  c.reference_rows = t.rows.size();
  for (const auto& [k, model] : l.parameters)
    if (std::find(c.matched_on.begin(), c.matched_on.end(), model) == c.matched_on.end())
      c.matched_on.push_back(model);
  // Parameters outside the reference that still tell model groups apart (a material, a
  // fidelity): they label the rows.
  const std::vector<std::string> label_keys = keys_that_vary(groups, c.matched_on);
  std::vector<bool> used(groups.size(), false);
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const auto& ref = t.rows[r];
    for (std::size_t gi = 0; gi < groups.size(); ++gi) {
      const RowGroup& g = groups[gi];
      bool match = true;
      for (const auto& [k, model] : l.parameters)
        if (!ref[k].empty() && !same_value(g.key.value(model, Json()), ref[k])) match = false;
      if (!match) continue;
      used[gi] = true;
      Json row;
      for (const auto& [k, model] : l.parameters)
        if (!ref[k].empty()) row[model] = g.key.value(model, Json());
      std::string label;
      for (const auto& key : label_keys)
        label += (label.empty() ? "" : ", ") + key + "=" + label_text(g.key[key]);
      if (!label.empty()) row["group"] = label;
      row["n"] = g.rows.size();
      Json seeds = Json::array();
      for (const Json* m : g.rows) seeds.push_back(m->value("seed", Json()));
      row["seeds"] = seeds;
      for (const auto& [k, q] : l.quantities) {
        std::vector<double> v;
        for (const Json* m : g.rows) v.push_back(number_field(*m, q->model));
        add_quantity(row, v, number(ref[k]).value_or(kNaN), q->base, q->unit, o, true);
      }
      for (const auto& [k, km, s] : l.spreads) {
        std::vector<double> v;
        for (const Json* m : g.rows)
          v.push_back(number_field(*m, s->model_std) / std::abs(number_field(*m, s->model_mean)));
        const double ref_cv = number(ref[k]).value_or(kNaN) / number(ref[km]).value_or(kNaN);
        add_quantity(row, v, ref_cv, s->base, "", o, false);
      }
      row["window_found"] = [&] {
        std::size_t found = 0;
        for (const Json* m : g.rows) found += m->value("window_found", 0) != 0 ? 1 : 0;
        return found;
      }();
      add_drift(row, g.rows, o.level);
      row["reference_line"] = t.lines[r];
      for (std::size_t k : l.annotations)
        if (!ref[k].empty()) row["reference_" + t.header[k]] = ref[k];
      c.rows.push_back(row);
    }
  }
  c.unmatched_groups = static_cast<std::size_t>(std::count(used.begin(), used.end(), false));
  // One series per DOC when the table varies it: the reader sees the depth trend.
  std::string split;
  for (const char* s : {"doc_mm", "confinement_mpa"})
    if (std::find(c.matched_on.begin(), c.matched_on.end(), s) != c.matched_on.end()) {
      split = s;
      break;
    }
  for (const auto& [base, unit, label] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"e", "mpa", "specific energy E (MPa)"}, {"m", "", "aggressiveness M (-)"}}) {
    bool any = false;
    for (const auto& [k, q] : l.quantities) any = any || q->base == base;
    if (!any) continue;
    for (const auto& f : plot_comparison(c.rows, base, unit, label, split, o)) c.plots.push_back(f);
  }
  return c;
}

}  // namespace rockcut
