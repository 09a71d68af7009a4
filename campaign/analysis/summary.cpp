#include "campaign/analysis/summary.h"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "campaign/analysis/analysis.h"
#include "campaign/ensemble_stats.h"
#include "campaign/job.h"
#include "campaign/query.h"
#include "core/io/table_io.h"

namespace rockcut {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::vector<std::string> kWear = {"cutter_name", "edge", "wearflat_mm", "chamfer_angle_deg",
                                        "chamfer_length_mm"};

// Row indices bucketed by a label (rows without one are left out), buckets in order of
// first appearance.
template <class LabelOf>
std::vector<std::pair<std::string, std::vector<std::size_t>>> buckets(const Records& rows,
                                                                      LabelOf label_of) {
  std::vector<std::pair<std::string, std::vector<std::size_t>>> out;
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::optional<std::string> label = label_of(rows[i]);
    if (!label) continue;
    auto [it, fresh] = index.emplace(*label, out.size());
    if (fresh) out.emplace_back(*label, std::vector<std::size_t>{});
    out[it->second].second.push_back(i);
  }
  return out;
}

}  // namespace

double number_field(const Records& row, const std::string& key) {
  if (!row.contains(key) || !row.at(key).is_number()) return kNaN;
  return row.at(key).get<double>();
}

std::string label_text(const Records& v) {
  if (v.is_null()) return "-";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) return fmt::format("{:g}", v.get<double>());
  return v.dump();
}

const std::vector<std::string>& row_grouping_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k = cut_parameter_keys();
    k.push_back("physics_version");
    return k;
  }();
  return keys;
}

namespace {
// The grouping keys less the replicates' own (the seed, and the block width it sets) and
// `leave_out`.
std::vector<std::string> grouping_keys_less(const std::vector<std::string>& leave_out) {
  std::vector<std::string> keys;
  for (const auto& c : row_grouping_keys())
    if (std::find(leave_out.begin(), leave_out.end(), c) == leave_out.end() && c != "seed" &&
        c != "block_width_mm")
      keys.push_back(c);
  return keys;
}
}  // namespace

std::vector<std::string> keys_that_vary(const std::vector<RowGroup>& groups,
                                        const std::vector<std::string>& leave_out) {
  std::vector<std::string> varying;
  for (const auto& k : grouping_keys_less(leave_out)) {
    std::set<std::string> seen;
    for (const auto& g : groups) seen.insert(g.key.value(k, Records()).dump());
    if (seen.size() > 1) varying.push_back(k);
  }
  return varying;
}

std::vector<RowGroup> group_rows(const Records& rows, const std::vector<std::string>& free) {
  const std::vector<std::string> keys = grouping_keys_less(free);
  auto key_of = [&](const Records& r) {
    Records key = Records::object();
    for (const auto& k : keys) key[k] = r.contains(k) ? r.at(k) : Records();
    return key;
  };
  std::vector<RowGroup> groups;
  for (const auto& [id, idx] :
       buckets(rows, [&](const Records& r) { return std::optional(key_of(r).dump()); })) {
    RowGroup g{key_of(rows[idx.front()]), {}, "", ""};
    for (std::size_t i : idx) g.rows.push_back(&rows[i]);
    groups.push_back(std::move(g));
  }
  const std::vector<std::string> varying = keys_that_vary(groups, free);
  // The cutter's name stands for its edge and wear in a legend.
  const bool named_cutters =
      std::find(varying.begin(), varying.end(), "cutter_name") != varying.end();
  for (auto& g : groups) {
    for (const auto& k : varying) {
      g.label += (g.label.empty() ? "" : ", ") + k + "=" + label_text(g.key[k]);
      if (named_cutters && (k == "edge" || k == "wearflat_mm" || k == "chamfer_angle_deg" ||
                            k == "chamfer_length_mm" || k == "cutter"))
        continue;
      g.title += (g.title.empty() ? "" : ", ") + factor_words(k, g.key[k]);
    }
    if (g.label.empty()) g.label = "all";
    if (g.title.empty()) g.title = g.label;
  }
  return groups;
}

// A factor in a legend ("DOC 1 mm"), on an axis ("depth of cut d (mm)"; empty: the key),
// and its unit: one table for both.
struct FactorWords {
  std::string legend, axis, unit;
};
const std::map<std::string, FactorWords> kFactorWords = {
    {"doc_mm", {"DOC", "depth of cut d", "mm"}},
    {"confinement_mpa", {"p_m", "mud pressure p_m", "MPa"}},
    {"back_rake_deg", {"back rake", "back rake", "deg"}},
    {"side_rake_deg", {"side rake", "side rake", "deg"}},
    {"wearflat_mm", {"wear flat", "wear flat length", "mm"}},
    {"chamfer_angle_deg", {"chamfer", "chamfer angle", "deg"}},
    {"chamfer_length_mm", {"chamfer", "chamfer length", "mm"}},
    {"velocity_m_s", {"V", "cutting velocity V", "m/s"}},
    {"diameter_mm", {"diameter", "", "mm"}},
    {"cut_length_mm", {"cut", "cut length", "mm"}},
    {"block_length_mm", {"block", "block length", "mm"}},
    {"pass_count", {"passes", "", ""}},
    {"confinement_loads", {"mud loads:", "what the mud loads", ""}},
    {"pile_edge_mm", {"pile from", "pile edge above the surface", "mm"}},
    {"cutter_mud", {"mud on the cutter:", "mud on the cutter", ""}},
    {"precision_pct", {"stop at +-", "precision target", "%"}},
    {"min_steady_mm", {"steady", "steady travel before a stop", "mm"}},
    {"physics_version", {"physics", "physics version", ""}},
};

std::string axis_words(const std::string& key) {
  const auto it = kFactorWords.find(key);
  if (it == kFactorWords.end() || it->second.axis.empty()) return key;
  return it->second.axis + " (" + it->second.unit + ")";
}

std::string facet_words(const Records& row, const std::vector<std::string>& by) {
  std::string out;
  for (const auto& k : by)
    out += (out.empty() ? "" : ", ") + factor_words(k, row.contains(k) ? row.at(k) : Records());
  return out;
}

std::string factor_words(const std::string& key, const Records& value) {
  const std::string v = label_text(value);
  if (key == "cutter_name" || key == "material" || key == "fidelity" || key == "cutter" ||
      key == "edge" || key == "setup")
    return v;
  const auto it = kFactorWords.find(key);
  if (it == kFactorWords.end()) return key + " " + v;
  const FactorWords& w = it->second;
  if (value.is_null()) return "no " + w.legend;
  return w.legend + " " + v + (w.unit.empty() ? "" : " " + w.unit);
}

namespace {

// Columns of unequal length padded with NaN (gnuplot skips the gaps).
Table padded(std::vector<Column> cols) {
  std::size_t n = 0;
  for (const auto& c : cols) n = std::max(n, c.values.size());
  for (auto& c : cols) c.values.resize(n, kNaN);
  Table t;
  t.columns = std::move(cols);
  return t;
}

Records plot_files(const Table& t, const PlotSpec& p, const SummaryOptions& o,
                   const std::string& name) {
  Records files = Records::array();
  if (o.plots_dir.empty() || t.rows() == 0) return files;
  std::filesystem::create_directories(o.plots_dir);
  for (const char* ext : {".png", ".svg"}) {
    const std::string path = o.plots_dir + "/" + name + ext;
    if (write_plot(t, p, path)) files.push_back(path);
  }
  write_csv(t, o.plots_dir + "/" + name + ".csv");
  return files;
}

Records panel_files(const Table& t, const std::vector<PlotSpec>& panels, const SummaryOptions& o,
                    const std::string& name, const std::string& title) {
  Records files = Records::array();
  if (o.plots_dir.empty() || t.rows() == 0 || panels.empty()) return files;
  std::filesystem::create_directories(o.plots_dir);
  for (const char* ext : {".png", ".svg"}) {
    const std::string path = o.plots_dir + "/" + name + ext;
    if (write_panels(t, panels, path, title)) files.push_back(path);
  }
  write_csv(t, o.plots_dir + "/" + name + ".csv");
  return files;
}

std::string short_label(const std::string& s) {
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

// A mean over replicates and its 95 % Student t interval (NaN ends with fewer than two).
struct MeanInterval {
  double mean = kNaN, lo = kNaN, hi = kNaN;
  SampleSummary sample;
  Records json() const { return std::isfinite(lo) ? Records::array({lo, hi}) : Records(); }
};

MeanInterval mean_interval(const std::vector<const Records*>& rows, const std::string& key) {
  std::vector<double> v;
  for (const Records* r : rows)
    if (const double x = number_field(*r, key); std::isfinite(x)) v.push_back(x);
  const SampleSummary s = summarize(v);
  MeanInterval out;
  out.sample = s;
  if (s.n == 0) return out;
  out.mean = s.mean;
  if (s.n < 2) return out;
  const double half = t_interval_half_width(s);
  out.lo = s.mean - half, out.hi = s.mean + half;
  return out;
}

// The mean job cost of rows in core-seconds (wall_s x threads; rows without either are
// left out), NaN when none has it.
double mean_core_seconds(const std::vector<const Records*>& rows) {
  std::vector<double> v;
  for (const Records* r : rows) {
    const double wall = number_field(*r, "wall_s"), threads = number_field(*r, "threads");
    if (std::isfinite(wall) && std::isfinite(threads) && threads > 0) v.push_back(wall * threads);
  }
  return v.empty() ? kNaN : summarize(v).mean;
}

}  // namespace

Records load_cut_rows(const std::string& db) {
  QueryOptions q;
  q.kind = "cut";
  q.where = {"pass=1"};
  return query_database(db, q);
}

Records load_lab_rows(const std::string& db) {
  QueryOptions q;
  q.kind = "lab";
  return query_database(db, q);
}

// Why a fitted E-S line means nothing, or "" when it means something: at least three
// points, R^2 of 0.5 or more, a slope whose 95 % interval excludes 0, a friction in
// (0, 1) and a positive intercept (E0 = (1 - mu zeta) eps > 0 for any sharp cutter).
std::string es_fit_meaningless(const EsFit& f) {
  if (!f.ok) return f.note;
  if (f.points < 3) return fmt::format("{} cutters: a line through two is no test", f.points);
  if (f.r2 < kEsMinR2) return fmt::format("R^2 {:.2f} below {:.2f}", f.r2, kEsMinR2);
  const double t = boost::math::quantile(
      boost::math::complement(boost::math::students_t(static_cast<double>(f.points - 2)), 0.025));
  if (std::abs(f.mu) <= t * f.mu_se)
    return fmt::format("slope interval [{:.3f}, {:.3f}] holds 0", f.mu - t * f.mu_se,
                       f.mu + t * f.mu_se);
  if (!(f.mu > 0.0 && f.mu < 1.0)) return fmt::format("mu {:.3f} outside (0, 1)", f.mu);
  if (!(f.e0_mpa > 0.0)) return fmt::format("E0 {:.1f} MPa not positive", f.e0_mpa);
  return "";
}

// Why a fitted E(d) gives no optimum worth reporting, or "": a minimum inside the sampled
// depths, R^2 of kOptimalDocMinR2 or more, and a DOC_opt and a positive E_opt whose standard
// errors are finite and smaller than themselves (an optimum known only to within its own
// size is no optimum).
std::string optimal_doc_meaningless(const OptimalDocFit& f) {
  if (!f.ok) return f.note.empty() ? "no fit" : f.note;
  if (f.status != OptimumStatus::minimum) return describe(f.status);
  if (f.r2 < kOptimalDocMinR2)
    return fmt::format("R^2 {:.2f} below {:.2f}", f.r2, kOptimalDocMinR2);
  if (!std::isfinite(f.doc_opt_se_mm) || !(f.doc_opt_se_mm < f.doc_opt_mm))
    return fmt::format("DOC_opt {:.2f} mm +- {:.2f}: not determined", f.doc_opt_mm,
                       f.doc_opt_se_mm);
  if (!(f.e_opt_mpa > 0.0)) return fmt::format("E_opt {:.1f} MPa not positive", f.e_opt_mpa);
  if (!(f.e_opt_se_mpa < f.e_opt_mpa))
    return fmt::format("E_opt {:.1f} MPa +- {:.1f}: not determined", f.e_opt_mpa, f.e_opt_se_mpa);
  return "";
}

Records summarize_es(const Records& rows, const SummaryOptions& o) {
  const std::vector<std::string> vary = o.vary.empty() ? kWear : o.vary;
  Records out = Records::object();
  Records groups = Records::array();
  std::vector<Column> cols;
  std::vector<PlotSpec>
      panels;  // one per group: its points and, where it means something, its line
  int n = 0;
  for (const RowGroup& g : group_rows(rows, vary)) {
    // One point per cutter (wear state): the mean S and E over its replicates, with E's 95 %
    // interval; the line is fitted through those means, so its uncertainty carries the
    // specimens' scatter through the means' residuals.
    std::map<std::string, std::vector<const Records*>> by_cutter;
    std::vector<std::string> cutter_order;
    std::size_t specimens = 0;
    for (const Records* r : g.rows) {
      if (!std::isfinite(number_field(*r, "s_mpa")) || !std::isfinite(number_field(*r, "e_mpa")))
        continue;
      std::string id;
      for (const auto& k : vary) id += (r->contains(k) ? r->at(k).dump() : "null") + "|";
      if (!by_cutter.contains(id)) cutter_order.push_back(id);
      by_cutter[id].push_back(r);
      ++specimens;
    }
    std::vector<double> s, e, e_lo, e_hi;
    std::optional<std::size_t> sharp;
    for (const auto& id : cutter_order) {
      const auto& rs = by_cutter[id];
      if (rs.front()->value("edge", "") == "sharp" && !sharp) sharp = s.size();
      const MeanInterval ms = mean_interval(rs, "s_mpa"), me = mean_interval(rs, "e_mpa");
      s.push_back(ms.mean), e.push_back(me.mean);
      e_lo.push_back(std::isfinite(me.lo) ? me.lo : me.mean),
          e_hi.push_back(std::isfinite(me.hi) ? me.hi : me.mean);
    }
    const EsFit f = fit_es(s, e, sharp);
    const std::string why_not = es_fit_meaningless(f);
    Records j;
    j["group"] = g.label;
    j["points"] = s.size();
    j["specimens"] = specimens;
    // "ok": a line that means something (es_fit_meaningless); "fitted": a line was drawn.
    j["ok"] = f.ok && why_not.empty();
    j["fitted"] = f.ok;
    j["reason"] = f.ok ? Records(why_not) : Records(f.note);
    j["mu"] = f.ok ? Records(f.mu) : Records();
    j["mu_se"] = f.ok ? Records(f.mu_se) : Records();
    j["e0_mpa"] = f.ok ? Records(f.e0_mpa) : Records();
    j["r2"] = f.ok ? Records(f.r2) : Records();
    j["eps_mpa"] = f.eps_mpa ? Records(*f.eps_mpa) : Records();
    j["zeta"] = f.zeta ? Records(*f.zeta) : Records();
    j["eps_line_mpa"] = f.eps_line_mpa ? Records(*f.eps_line_mpa) : Records();
    j["note"] = f.note;
    groups.push_back(j);
    if (s.size() < 2) continue;  // one cutter: no E-S diagram to draw
    ++n;
    const std::string sx = fmt::format("s{}", n), ex = fmt::format("e{}", n);
    cols.push_back({sx, "MPa", s});
    cols.push_back({ex, "MPa", e});
    cols.push_back({ex + "lo", "MPa", e_lo});
    cols.push_back({ex + "hi", "MPa", e_hi});
    PlotSpec p;
    p.intervals[ex] = {ex + "lo", ex + "hi"};
    p.title = short_label(g.title);
    p.x_label = "drilling strength S (MPa)";
    p.y_label = "specific energy E (MPa)";
    p.series.push_back({sx, ex, "cutters: mean, 95 % interval of E", true, 1});
    if (f.ok && why_not.empty()) {
      const auto [lo, hi] = std::minmax_element(s.begin(), s.end());
      const std::string lx = fmt::format("ls{}", n), ly = fmt::format("le{}", n);
      cols.push_back({lx, "MPa", {*lo, *hi}});
      cols.push_back({ly, "MPa", {f.e0_mpa + f.mu * *lo, f.e0_mpa + f.mu * *hi}});
      const double t = boost::math::quantile(boost::math::complement(
          boost::math::students_t(static_cast<double>(f.points - 2)), 0.025));
      p.series.push_back(
          {lx, ly, fmt::format("mu = {:.2f} +- {:.2f} (95 %)", f.mu, t * f.mu_se), false, 2});
    } else {
      p.title += " (no line: " + why_not + ")";
    }
    panels.push_back(std::move(p));
  }
  out["summary"] = "es";
  out["vary"] = vary;
  out["groups"] = groups;
  if (panels.empty() && !groups.empty())
    out["note"] = "no group has two cutters differing only in wear: no E-S diagram to draw";
  out["plots"] = panel_files(padded(cols), panels, o, "es_diagram",
                             "E-S diagram: E = E0 + mu S, one panel per group");
  return out;
}

Records summarize_optimal_doc(const Records& rows, const SummaryOptions& o) {
  Records groups = Records::array();
  std::vector<Column> cols, opt_cols(4);
  opt_cols[0] = {"p", "MPa", {}}, opt_cols[1] = {"doc_opt", "mm", {}};
  opt_cols[2] = {"p_e", "MPa", {}}, opt_cols[3] = {"e_opt", "MPa", {}};
  // One panel per mud pressure: each group's cuts, its fitted curve and its optimum where
  // the fit means something.
  std::map<std::string, PlotSpec> panels;
  std::vector<std::string> panel_order;
  int n = 0;
  for (const RowGroup& g : group_rows(rows, {"doc_mm"})) {
    const Records p_m = g.key.value("confinement_mpa", Records());
    const std::string panel_key = p_m.dump();
    if (!panels.contains(panel_key)) {
      panel_order.push_back(panel_key);
      PlotSpec& p = panels[panel_key];
      p.title = factor_words("confinement_mpa", p_m);
      p.x_label = axis_words("doc_mm");
      p.y_label = "specific energy E (MPa)";
    }
    PlotSpec& plot = panels[panel_key];
    int colour = 1;
    for (const auto& series : plot.series)
      colour += series.points && series.title.rfind("optimum", 0) != 0;
    // The panel names the pressure; the legend names the rest.
    std::string title = g.title;
    const std::string pressure = factor_words("confinement_mpa", p_m);
    if (const auto at = title.find(", " + pressure); at != std::string::npos)
      title.erase(at, pressure.size() + 2);
    if (title == pressure) title = "cuts";
    std::vector<double> d, e;
    for (const Records* r : g.rows)
      if (std::isfinite(number_field(*r, "e_mpa")) && std::isfinite(number_field(*r, "doc_mm")))
        d.push_back(number_field(*r, "doc_mm")), e.push_back(number_field(*r, "e_mpa"));
    const OptimalDocFit f = fit_optimal_doc(d, e);
    const std::string why_not = optimal_doc_meaningless(f);
    Records j;
    j["group"] = g.label;
    j["confinement_mpa"] = g.key.value("confinement_mpa", Records());
    j["points"] = d.size();
    j["ok"] = why_not.empty();
    j["reason"] = why_not;
    j["status"] = describe(f.status);
    const bool min = f.status == OptimumStatus::minimum;
    j["doc_opt_mm"] = min ? Records(f.doc_opt_mm) : Records();
    j["doc_opt_se_mm"] = min ? Records(f.doc_opt_se_mm) : Records();
    j["e_opt_mpa"] = min ? Records(f.e_opt_mpa) : Records();
    j["e_opt_se_mpa"] = min ? Records(f.e_opt_se_mpa) : Records();
    j["r2"] = f.ok ? Records(f.r2) : Records();
    j["model"] = "E = a/d + b + c d";
    j["note"] = f.note;
    groups.push_back(j);
    if (d.empty()) continue;
    ++n;
    cols.push_back({fmt::format("d{}", n), "mm", d});
    cols.push_back({fmt::format("e{}", n), "MPa", e});
    plot.series.push_back(
        {fmt::format("d{}", n), fmt::format("e{}", n), short_label(title), true, colour});
    if (why_not.empty()) {  // a curve only where the optimum means something
      std::vector<double> cd, ce;
      const auto [lo, hi] = std::minmax_element(d.begin(), d.end());
      for (int k = 0; k <= 40; ++k) {
        const double x = *lo + (*hi - *lo) * k / 40.0;
        cd.push_back(x), ce.push_back(optimal_doc_curve(f, x));
      }
      cols.push_back({fmt::format("cd{}", n), "mm", cd});
      cols.push_back({fmt::format("ce{}", n), "MPa", ce});
      plot.series.push_back(
          {fmt::format("cd{}", n), fmt::format("ce{}", n), "", false, colour, false});
      cols.push_back({fmt::format("od{}", n), "mm", {f.doc_opt_mm}});
      cols.push_back({fmt::format("oe{}", n), "MPa", {f.e_opt_mpa}});
      plot.series.push_back(
          {fmt::format("od{}", n), fmt::format("oe{}", n),
           fmt::format("optimum {:.2f} mm, {:.0f} MPa", f.doc_opt_mm, f.e_opt_mpa), true, colour,
           true, 3});
    }
    if (why_not.empty() && j["confinement_mpa"].is_number()) {
      opt_cols[0].values.push_back(j["confinement_mpa"].get<double>());
      opt_cols[1].values.push_back(f.doc_opt_mm);
      opt_cols[2].values.push_back(j["confinement_mpa"].get<double>());
      opt_cols[3].values.push_back(f.e_opt_mpa);
    }
  }
  Records out;
  out["summary"] = "optimal-doc";
  out["groups"] = groups;
  std::vector<PlotSpec> by_pressure;
  for (const auto& k : panel_order) by_pressure.push_back(std::move(panels[k]));
  Records plots =
      panel_files(padded(cols), by_pressure, o, "e_vs_doc",
                  "E against depth of cut, fitted E = a/d + b + c d, one panel per mud pressure");
  PlotSpec vs_p;
  vs_p.title = "optimal depth of cut and E_opt against mud pressure";
  vs_p.x_label = axis_words("confinement_mpa");
  vs_p.y_label = "DOC_opt (mm)";
  vs_p.series = {{"p", "doc_opt", "DOC_opt", true}};
  vs_p.y2_label = "E_opt (MPa)";
  vs_p.series_y2 = {{"p_e", "e_opt", "E_opt", true}};
  for (const auto& f : plot_files(padded(opt_cols), vs_p, o, "optimum_vs_pressure"))
    plots.push_back(f);
  out["plots"] = plots;
  return out;
}

namespace {

struct EnvelopeSeries {
  std::string name;
  std::string material;  // the card; empty for the laboratory's
  std::vector<double> s3, s1;
};

// Lab rows per synthetic rock (dimension and card): two cards never share a fit.
std::vector<EnvelopeSeries> synthetic_series(const Records& lab) {
  auto name_of = [](const Records& r) -> std::optional<std::string> {
    if (!std::isfinite(number_field(r, "sigma3_mpa")) ||
        !std::isfinite(number_field(r, "peak_stress_mpa")))
      return std::nullopt;
    std::string name = r.value("material", std::string("synthetic rock"));
    if (r.contains("dim") && r.at("dim").is_string())
      name += " (" + r.at("dim").get<std::string>() + ")";
    return name;
  };
  std::vector<EnvelopeSeries> out;
  for (const auto& [name, idx] : buckets(lab, name_of)) {
    EnvelopeSeries s{name, lab[idx.front()].value("material", std::string()), {}, {}};
    for (std::size_t i : idx) {
      s.s3.push_back(number_field(lab[i], "sigma3_mpa"));
      s.s1.push_back(number_field(lab[i], "peak_stress_mpa"));
    }
    out.push_back(std::move(s));
  }
  return out;
}

// The laboratory's triaxial series: columns conf_mpa and peak_stress_mpa.
EnvelopeSeries lab_series(const std::string& path) {
  const Table t = read_csv(path);
  EnvelopeSeries s{"lab", "", {}, {}};
  try {
    s.s3 = t.col("conf_mpa").values;
    s.s1 = t.col("peak_stress_mpa").values;
  } catch (const std::out_of_range&) {
    throw std::invalid_argument(
        fmt::format("--lab-data {}: needs columns conf_mpa and peak_stress_mpa", path));
  }
  return s;
}

// Mean peak per confining stress (replicates pooled).
std::map<double, double> mean_peaks(const EnvelopeSeries& s) {
  std::map<double, std::pair<double, int>> acc;
  for (std::size_t i = 0; i < s.s3.size(); ++i) {
    auto& a = acc[std::round(s.s3[i] * 1e6) / 1e6];
    a.first += s.s1[i], ++a.second;
  }
  std::map<double, double> out;
  for (const auto& [p, a] : acc) out[p] = a.first / a.second;
  return out;
}

}  // namespace

Records summarize_envelope(const Records& lab, const SummaryOptions& o) {
  std::vector<EnvelopeSeries> series = synthetic_series(lab);
  const std::size_t synthetic = series.size();
  if (!o.lab_data.empty()) series.push_back(lab_series(o.lab_data));
  Records out;
  out["summary"] = "envelope";
  out["points"] = [&] {
    std::size_t n = 0;
    for (std::size_t k = 0; k < synthetic; ++k) n += series[k].s3.size();
    return n;
  }();
  if (!o.lab_data.empty()) out["lab_data"] = o.lab_data;
  Records segs = Records::array();
  std::vector<Column> cols;
  PlotSpec p;
  p.title = "Mohr-Coulomb envelope (piecewise fit, 0-5 / 5-30 / 30-70 MPa)";
  p.x_label = "confining stress sigma3 (MPa)";
  p.y_label = "peak axial stress sigma1 (MPa)";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const EnvelopeSeries& s = series[k];
    const std::string px = fmt::format("s3_{}", k), py = fmt::format("s1_{}", k);
    const std::string fx = fmt::format("fs3_{}", k), fy = fmt::format("fs1_{}", k);
    Column fit_x{fx, "MPa", {}}, fit_y{fy, "MPa", {}};
    for (const EnvelopeSegment& g : fit_envelope(s.s3, s.s1, {0.0, 5.0, 30.0, 70.0})) {
      Records j;
      j["series"] = s.name;
      j["sigma3_from_mpa"] = g.sigma3_lo_mpa;
      j["sigma3_to_mpa"] = g.sigma3_hi_mpa;
      j["points"] = g.points;
      j["cohesion_mpa"] = g.ok ? Records(g.cohesion_mpa) : Records();
      j["friction_angle_deg"] = g.ok ? Records(g.phi_deg) : Records();
      j["note"] = g.note;
      segs.push_back(j);
      if (g.ok)
        for (double x : {g.sigma3_lo_mpa, g.sigma3_hi_mpa})
          fit_x.values.push_back(x), fit_y.values.push_back(g.q_mpa + g.k * x);
    }
    const bool is_lab = k >= synthetic;
    cols.push_back({px, "MPa", s.s3});
    cols.push_back({py, "MPa", s.s1});
    const int colour = static_cast<int>(k) + 1;
    p.series.push_back(
        {px, py, is_lab ? "laboratory (Vosges sandstone)" : s.name + ": virtual triaxial tests",
         true, colour});
    if (!fit_x.values.empty()) {
      cols.push_back(fit_x), cols.push_back(fit_y);
      p.series.push_back(
          {fx, fy, (is_lab ? std::string("laboratory") : s.name) + ": piecewise Mohr-Coulomb",
           false, colour});
    }
  }
  out["segments"] = segs;
  if (synthetic == 0)
    out["note"] = "no lab results in the database: run a lab study (studies/lab-envelope-3d.yaml)";
  if (!o.lab_data.empty() && synthetic > 0) {
    const std::map<double, double> lab_peak = mean_peaks(series.back());
    Records cmp = Records::array();
    for (std::size_t k = 0; k < synthetic; ++k)
      for (const auto& [s3, peak] : mean_peaks(series[k])) {
        Records j;
        j["series"] = series[k].name;
        j["sigma3_mpa"] = s3;
        j["peak_stress_mpa"] = peak;
        const auto it = lab_peak.find(s3);
        j["lab_peak_stress_mpa"] = it != lab_peak.end() ? Records(it->second) : Records();
        j["difference_pct"] =
            it != lab_peak.end() ? Records(100.0 * (peak / it->second - 1.0)) : Records();
        cmp.push_back(j);
      }
    out["comparison"] = cmp;
  }
  out["plots"] = plot_files(padded(cols), p, o, "envelope");
  return out;
}

Records summarize_eopt_model(const Records& rows, const Records& lab, const SummaryOptions& o) {
  Records out;
  out["summary"] = "eopt-model";
  // Fitted optima, per pressure (sharp cutters).
  Records sharp = Records::array();
  for (const auto& r : rows)
    if (r.value("edge", "") == "sharp") sharp.push_back(r);
  SummaryOptions quiet = o;
  quiet.plots_dir.clear();
  const Records fitted = summarize_optimal_doc(sharp, quiet)["groups"];
  std::map<double, double> eopt;  // p -> E_opt
  std::map<double, double> dopt;
  for (const auto& g : fitted)
    if (g["e_opt_mpa"].is_number() && g["confinement_mpa"].is_number()) {
      eopt[g["confinement_mpa"].get<double>()] = g["e_opt_mpa"].get<double>();
      dopt[g["confinement_mpa"].get<double>()] = g["doc_opt_mm"].get<double>();
    }
  // Mohr-Coulomb of the synthetic rock: its own lab series, or angles given.
  // The lab series of the cuts' own card when the database has one, else all of them.
  std::vector<EnvelopeSegment> env;
  const std::vector<EnvelopeSeries> series = synthetic_series(lab);
  if (!series.empty()) {
    const std::string card = sharp.empty() ? "" : sharp[0].value("material", std::string());
    const auto own = std::find_if(series.begin(), series.end(),
                                  [&](const EnvelopeSeries& s) { return s.material == card; });
    std::vector<double> s3, s1;
    for (const EnvelopeSeries& s : series)
      if (own == series.end() || &s == &*own) {
        s3.insert(s3.end(), s.s3.begin(), s.s3.end());
        s1.insert(s1.end(), s.s1.begin(), s.s1.end());
      }
    env = fit_envelope(s3, s1, {0.0, 5.0, 30.0, 70.0});
    out["lab_series"] = own != series.end() ? card : "all lab rows";
  }
  std::vector<double> phi = o.phi_deg;
  if (phi.empty())
    for (const auto& s : env) phi.push_back(s.ok ? s.phi_deg : kNaN);
  const bool phi_ok = phi.size() == 3 && std::all_of(phi.begin(), phi.end(),
                                                     [](double v) { return std::isfinite(v); });
  if (eopt.empty() || eopt.begin()->first > 0.1 || !phi_ok) {
    out["note"] = fmt::format(
        "the model needs E_opt at 0 MPa (fitted: {}) and three Mohr-Coulomb angles (lab series in "
        "the "
        "database or --phi; have {})",
        eopt.empty() || eopt.begin()->first > 0.1 ? "none" : "yes", phi_ok ? "yes" : "no");
    out["table"] = Records::array();
    return out;
  }
  // theta_f from the mean aggressiveness of the sharp cuts near each optimum.
  double m_sum = 0.0;
  int m_n = 0;
  for (const auto& r : sharp) {
    const auto it = dopt.find(number_field(r, "confinement_mpa"));
    if (it != dopt.end() && std::abs(number_field(r, "doc_mm") - it->second) <= 0.3 &&
        std::isfinite(number_field(r, "m")))
      m_sum += number_field(r, "m"), ++m_n;
  }
  if (m_n == 0)
    for (const auto& r : sharp)
      if (std::isfinite(number_field(r, "m"))) m_sum += number_field(r, "m"), ++m_n;
  const double m_mean = m_sum / m_n;
  const double back_rake = number_field(sharp[0], "back_rake_deg");
  EoptModel model{eopt.begin()->second,
                  {{0, 5, phi[0]}, {5, 30, phi[1]}, {30, 70, phi[2]}},
                  theta_f_deg(m_mean, back_rake)};
  out["e0_mpa"] = model.e0_mpa;
  out["phi_deg"] = phi;
  out["m_mean"] = m_mean;
  out["theta_f_deg"] = model.theta_f_deg;
  Records table = Records::array();
  std::vector<Column> cols = {{"p", "MPa", {}},      {"model", "MPa", {}}, {"pf", "MPa", {}},
                              {"fitted", "MPa", {}}, {"da", "MPa", {}},    {"cd", "MPa", {}}};
  for (double p = 0.0; p <= 40.0 + 1e-9; p += 1.0) {
    cols[0].values.push_back(p);
    cols[1].values.push_back(eopt_model(model, p));
    if (!env.empty()) {
      const CuttingPrediction da = detournay_atkinson(env, back_rake, model.theta_f_deg, p);
      const CuttingPrediction cd = cheatham_daniels(env, back_rake, model.theta_f_deg, p, 1.0);
      cols[4].values.push_back(da.ok ? da.e_mpa : kNaN);
      cols[5].values.push_back(cd.ok ? cd.e_mpa : kNaN);
    }
  }
  std::set<double> pressures = {0, 5, 10, 20, 30, 40};
  for (const auto& [p, e] : eopt) pressures.insert(p);
  for (double p : pressures) {
    Records j;
    j["confinement_mpa"] = p;
    j["e_opt_model_mpa"] = eopt_model(model, p);
    j["e_opt_fitted_mpa"] = eopt.count(p) ? Records(eopt[p]) : Records();
    if (!env.empty()) {
      const CuttingPrediction da = detournay_atkinson(env, back_rake, model.theta_f_deg, p);
      const CuttingPrediction cd = cheatham_daniels(env, back_rake, model.theta_f_deg, p, 1.0);
      j["e_detournay_atkinson_mpa"] = da.ok ? Records(da.e_mpa) : Records();
      j["e_cheatham_daniels_mpa"] = cd.ok ? Records(cd.e_mpa) : Records();
    }
    table.push_back(j);
    if (eopt.count(p)) cols[2].values.push_back(p), cols[3].values.push_back(eopt[p]);
  }
  out["table"] = table;
  PlotSpec plot;
  plot.title = fmt::format("E_opt model (E0 {:.0f} MPa, theta_f {:.1f} deg) and fitted optima",
                           model.e0_mpa, model.theta_f_deg);
  plot.x_label = "mud pressure (MPa)";
  plot.y_label = "optimal specific energy (MPa)";
  plot.series = {{"p", "model", "E_opt model", false},
                 {"pf", "fitted", "fitted E_opt (DEM)", true}};
  if (!env.empty()) {
    plot.series.push_back({"p", "da", "Detournay-Atkinson", false});
    plot.series.push_back({"p", "cd", "Cheatham-Daniels", false});
  }
  out["plots"] = plot_files(padded(cols), plot, o, "eopt_model");
  return out;
}

namespace {

// A factor of names (fidelity, cutter, edge...) on the x axis: its values at positions 1,
// 2, ... in the order the rows first have them (the study's order), with their names as
// tics. Empty where every value is a number.
std::vector<std::pair<double, std::string>> named_positions(const Records& rows,
                                                            const std::string& x) {
  std::vector<std::pair<double, std::string>> out;
  bool named = false;
  for (const auto& r : rows) named = named || (r.contains(x) && r.at(x).is_string());
  if (!named) return out;
  for (const auto& r : rows) {
    const std::string v = label_text(r.contains(x) ? r.at(x) : Records());
    if (std::none_of(out.begin(), out.end(), [&](const auto& p) { return p.second == v; }))
      out.emplace_back(static_cast<double>(out.size() + 1), v);
  }
  return out;
}

// The parameters that follow the x factor in these rows: one value at each value of x
// (a fidelity profile's cut length, say). They would split every x value into a group
// of its own, so they are not groups.
std::vector<std::string> following(const Records& rows, const std::string& x) {
  std::vector<std::string> out;
  for (const auto& k : cut_parameter_keys()) {
    if (k == x) continue;
    std::map<std::string, std::string> at;
    std::set<std::string> values;
    bool follows = true;
    for (const auto& r : rows) {
      const std::string xv = r.contains(x) ? r.at(x).dump() : "null";
      const std::string kv = r.contains(k) ? r.at(k).dump() : "null";
      values.insert(kv);
      const auto [it, fresh] = at.emplace(xv, kv);
      if (!fresh && it->second != kv) follows = false;
    }
    if (follows && values.size() > 1) out.push_back(k);
  }
  return out;
}

// Rows split by the values of the `by` factors, in order of first appearance.
std::vector<std::pair<std::string, Records>> facets(const Records& rows,
                                                    const std::vector<std::string>& by) {
  auto label_of = [&](const Records& r) {
    std::string label;
    for (const auto& k : by)
      label +=
          (label.empty() ? "" : ", ") + k + "=" + label_text(r.contains(k) ? r.at(k) : Records());
    return std::optional(label);
  };
  std::vector<std::pair<std::string, Records>> out;
  for (const auto& [label, idx] : buckets(rows, label_of)) {
    Records part = Records::array();
    for (std::size_t i : idx) part.push_back(rows[i]);
    out.emplace_back(label, std::move(part));
  }
  return out;
}

}  // namespace

Records summarize_factor(const Records& rows, const SummaryOptions& o) {
  const auto& params = row_grouping_keys();
  if (o.x.empty()) throw std::invalid_argument("--x: name the factor for the x axis (e.g. doc_mm)");
  for (const auto& f : [&] {
         auto v = o.by;
         v.push_back(o.x);
         return v;
       }())
    if (std::find(params.begin(), params.end(), f) == params.end())
      throw std::invalid_argument(
          fmt::format("--{} {}: not a job parameter", f == o.x ? "x" : "by", f));
  Records table = Records::array();
  // One figure for E and one for M, a panel per facet (small multiples), every facet's
  // columns in one table (named by facet and group).
  std::vector<Column> cols;
  std::vector<PlotSpec> e_panels, m_panels;
  // A factor of names sits at the same positions in every facet.
  const std::vector<std::pair<double, std::string>> names = named_positions(rows, o.x);
  auto x_of = [&](const Records& r) {
    if (names.empty()) return number_field(r, o.x);
    const std::string v = label_text(r.contains(o.x) ? r.at(o.x) : Records());
    for (const auto& [at, name] : names)
      if (name == v) return at;
    return kNaN;
  };
  int facet_no = 0;
  for (const auto& [facet, facet_rows] : facets(rows, o.by)) {
    ++facet_no;
    PlotSpec pe;
    pe.title = facet.empty() ? "" : facet_words(facet_rows.front(), o.by);
    pe.x_label = axis_words(o.x);
    pe.y_label = "specific energy E (MPa)";
    PlotSpec pm = pe;
    pm.y_label = "aggressiveness M (-)";
    std::vector<std::string> free = o.by;
    free.push_back(o.x);
    for (const std::string& k : following(facet_rows, o.x))
      if (std::find(free.begin(), free.end(), k) == free.end()) free.push_back(k);
    pe.x_tics = pm.x_tics = names;
    int n = 0;
    const std::vector<RowGroup> groups = group_rows(facet_rows, free);
    // At most kSeriesPerPanel groups a panel: more go to the facet's next panel.
    const std::size_t parts = (groups.size() + kSeriesPerPanel - 1) / kSeriesPerPanel;
    const std::string facet_title = pe.title;
    for (const RowGroup& g : groups) {
      std::map<double, std::vector<const Records*>> by_x;
      for (const Records* r : g.rows) by_x[x_of(*r)].push_back(r);
      if (n > 0 && n % static_cast<int>(kSeriesPerPanel) == 0) {
        e_panels.push_back(std::move(pe));
        m_panels.push_back(std::move(pm));
        pe = e_panels.back(), pm = m_panels.back();
        pe.series.clear(), pm.series.clear(), pe.intervals.clear(), pm.intervals.clear();
      }
      if (parts > 1) {
        const std::string part =
            fmt::format("{}{}({} of {})", facet_title, facet_title.empty() ? "" : " ",
                        n / static_cast<int>(kSeriesPerPanel) + 1, parts);
        pe.title = pm.title = part;
      }
      ++n;
      const std::string id = fmt::format("{}_{}", facet_no, n);
      Column cx{"x" + id, "", {}}, ce{"e" + id, "MPa", {}}, cm{"m" + id, "", {}};
      Column elo{"elo" + id, "MPa", {}}, ehi{"ehi" + id, "MPa", {}}, mlo{"mlo" + id, "", {}},
          mhi{"mhi" + id, "", {}};
      for (const auto& [x, rs] : by_x) {
        Records j;
        if (!o.by.empty()) j["facet"] = facet;
        j["group"] = g.label;
        j[o.x] = names.empty() || !std::isfinite(x)
                     ? Records(x)
                     : Records(names[static_cast<std::size_t>(x) - 1].second);
        j["replicates"] = rs.size();
        // The mean over replicates (seeds) with its 95 % Student t interval.
        const MeanInterval e = mean_interval(rs, "e_mpa"), s = mean_interval(rs, "s_mpa"),
                           m = mean_interval(rs, "m");
        j["e_mpa"] = e.mean, j["s_mpa"] = s.mean, j["m"] = m.mean;
        j["e_mpa_ci95"] = e.json(), j["s_mpa_ci95"] = s.json(), j["m_ci95"] = m.json();
        // What the spread says: how wide the interval is, and how many replicates would
        // bring it to +-precision_pct (the replicate count chosen from measured scatter).
        std::size_t needed = 0;  // for E and M both, as replicates: {precision_pct} asks
        for (const auto& [key, q] : {std::pair{"e_mpa", &e}, {"m", &m}}) {
          const PrecisionPlan plan = precision_plan(q->sample, o.precision_pct);
          j[std::string(key) + "_ci95_pct"] =
              std::isfinite(plan.half_width_pct) ? Records(plan.half_width_pct) : Records();
          needed = std::max(needed, plan.replicates_needed);
        }
        // What one replicate cost (its job's wall time x threads) and what the point
        // would cost at the replicates it needs.
        const double cost = mean_core_seconds(rs);
        j["replicates_needed"] = needed > 0 ? Records(needed) : Records();
        j["core_s_per_replicate"] = std::isfinite(cost) ? Records(cost) : Records();
        j["core_s_for_precision"] = needed > 0 && std::isfinite(cost)
                                        ? Records(static_cast<double>(needed) * cost)
                                        : Records();
        table.push_back(j);
        cx.values.push_back(x), ce.values.push_back(e.mean), cm.values.push_back(m.mean);
        // A single specimen has no interval: its bar is the point itself.
        elo.values.push_back(std::isfinite(e.lo) ? e.lo : e.mean),
            ehi.values.push_back(std::isfinite(e.hi) ? e.hi : e.mean);
        mlo.values.push_back(std::isfinite(m.lo) ? m.lo : m.mean),
            mhi.values.push_back(std::isfinite(m.hi) ? m.hi : m.mean);
      }
      // The mean with its 95 % interval bar (the legend entry), joined by a thin line.
      const int colour = (n - 1) % static_cast<int>(kSeriesPerPanel) + 1;
      pe.series.push_back({cx.name, ce.name + "b", short_label(g.title), true, colour});
      pm.series.push_back({cx.name, cm.name + "b", short_label(g.title), true, colour});
      pe.series.push_back({cx.name, ce.name, "", false, colour, false});
      pm.series.push_back({cx.name, cm.name, "", false, colour, false});
      pe.intervals[ce.name + "b"] = {elo.name, ehi.name};
      pm.intervals[cm.name + "b"] = {mlo.name, mhi.name};
      Column ceb = ce, cmb = cm;
      ceb.name += "b", cmb.name += "b";
      cols.insert(cols.end(), {cx, ce, cm, ceb, cmb, elo, ehi, mlo, mhi});
    }
    e_panels.push_back(std::move(pe));
    m_panels.push_back(std::move(pm));
  }
  Records plots = Records::array();
  const std::string over = o.by.empty() ? "" : " per " + axis_words(o.by.front());
  for (const auto& f : panel_files(padded(cols), e_panels, o, "e_vs_" + o.x,
                                   "mean E with its 95 % interval over replicates" + over))
    plots.push_back(f);
  for (const auto& f : panel_files(padded(cols), m_panels, o, "m_vs_" + o.x,
                                   "mean M with its 95 % interval over replicates" + over))
    plots.push_back(f);
  Records out;
  out["summary"] = "factor";
  out["x"] = o.x;
  out["by"] = o.by;
  out["panels"] = e_panels.size();
  out["precision_pct"] = o.precision_pct;
  out["table"] = table;
  out["plots"] = plots;
  return out;
}

namespace {

// A surface read as gnuplot draws it best in 2D: E against x, one colour per y level
// (measured points and the fitted surface's section), and the fitted minimum marked.
Records plot_surface(const QuadraticSurfaceFit& f, const std::vector<double>& x,
                     const std::vector<double>& y, const std::vector<double>& e,
                     const SummaryOptions& o, const std::string& name) {
  std::map<double, std::vector<std::size_t>> levels;
  for (std::size_t i = 0; i < y.size(); ++i) levels[y[i]].push_back(i);
  std::vector<Column> cols;
  PlotSpec p;
  p.title = fmt::format("E over {} x {}: measured and fitted quadratic surface", o.surface_x,
                        o.surface_y);
  p.x_label = o.surface_x;
  p.y_label = "specific energy E (MPa)";
  int n = 0;
  for (const auto& [level, idx] : levels) {
    ++n;
    Column px{fmt::format("x{}", n), "", {}}, pe{fmt::format("e{}", n), "MPa", {}};
    for (std::size_t i : idx) px.values.push_back(x[i]), pe.values.push_back(e[i]);
    cols.push_back(px), cols.push_back(pe);
    p.series.push_back({px.name, pe.name, fmt::format("{} = {:g}", o.surface_y, level), true, n});
    if (!f.ok) continue;
    Column cx{fmt::format("cx{}", n), "", {}}, ce{fmt::format("ce{}", n), "MPa", {}};
    for (int k = 0; k <= 40; ++k) {
      const double xv = f.x_min + (f.x_max - f.x_min) * k / 40.0;
      cx.values.push_back(xv), ce.values.push_back(quadratic_surface(f, xv, level));
    }
    cols.push_back(cx), cols.push_back(ce);
    p.series.push_back(
        {cx.name, ce.name, fmt::format("fit at {} = {:g}", o.surface_y, level), false, n});
  }
  if (f.ok) {
    cols.push_back({"xmin", "", {f.x_opt}});
    cols.push_back({"emin", "MPa", {f.e_opt}});
    p.series.push_back({"xmin", "emin",
                        fmt::format("fitted minimum ({} = {:.3g}, {} = {:.3g})", o.surface_x,
                                    f.x_opt, o.surface_y, f.y_opt),
                        true});
  }
  return plot_files(padded(cols), p, o, name);
}

}  // namespace

Records summarize_surface(const Records& rows, const SummaryOptions& o) {
  const auto& params = cut_parameter_keys();
  for (const auto& f : {o.surface_x, o.surface_y})
    if (std::find(params.begin(), params.end(), f) == params.end())
      throw std::invalid_argument(fmt::format("--surface: '{}' is not a job parameter", f));
  Records groups = Records::array();
  Records plots = Records::array();
  int n = 0;
  for (const RowGroup& g : group_rows(rows, {o.surface_x, o.surface_y})) {
    std::vector<double> x, y, e;
    for (const Records* r : g.rows)
      if (std::isfinite(number_field(*r, "e_mpa")))
        x.push_back(number_field(*r, o.surface_x)), y.push_back(number_field(*r, o.surface_y)),
            e.push_back(number_field(*r, "e_mpa"));
    const QuadraticSurfaceFit f = fit_quadratic_surface(x, y, e);
    Records j;
    j["group"] = g.label;
    j["points"] = x.size();
    j["ok"] = f.ok;
    j[o.surface_x + "_at_min"] = f.ok ? Records(f.x_opt) : Records();
    j[o.surface_y + "_at_min"] = f.ok ? Records(f.y_opt) : Records();
    j["e_min_mpa"] = f.ok ? Records(f.e_opt) : Records();
    j["interior"] = f.interior;
    j["r2"] = f.ok ? Records(f.r2) : Records();
    j["note"] = f.note;
    groups.push_back(j);
    if (x.empty()) continue;
    const std::string name = fmt::format("surface_{}_{}{}", o.surface_x, o.surface_y,
                                         ++n == 1 ? "" : fmt::format("_{}", n));
    for (const auto& file : plot_surface(f, x, y, e, o, name)) plots.push_back(file);
  }
  Records out;
  out["summary"] = "surface";
  out["plots"] = plots;
  out["x"] = o.surface_x;
  out["y"] = o.surface_y;
  out["groups"] = groups;
  return out;
}

}  // namespace rockcut
