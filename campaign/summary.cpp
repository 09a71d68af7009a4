#include "campaign/summary.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "campaign/analysis.h"
#include "campaign/query.h"
#include "core/table_io.h"

namespace rockcut {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::vector<std::string> kWear = {"cutter_name", "edge", "wearflat_mm", "chamfer_angle_deg",
                                        "chamfer_length_mm"};

double num(const Records& r, const std::string& k) {
  if (!r.contains(k) || !r.at(k).is_number()) return kNaN;
  return r.at(k).get<double>();
}

std::string text_of(const Records& v) {
  if (v.is_null()) return "-";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) return fmt::format("{:g}", v.get<double>());
  return v.dump();
}

struct Group {
  Records key = Records::object();  // the fixed parameters
  std::vector<const Records*> rows;
  std::string label;
};

// Groups rows by every parameter column except `free` (and the seed: replicates pool).
// The label names only the fixed parameters that differ between groups.
std::vector<Group> group_rows(const Records& rows, const std::vector<std::string>& free) {
  std::vector<std::string> keys;
  for (const auto& c : cut_parameter_columns())
    if (std::find(free.begin(), free.end(), c) == free.end() && c != "seed") keys.push_back(c);
  std::map<std::string, std::size_t> index;
  std::vector<Group> groups;
  for (const auto& r : rows) {
    Records key = Records::object();
    for (const auto& k : keys) key[k] = r.contains(k) ? r.at(k) : Records();
    const std::string id = key.dump();
    auto [it, fresh] = index.emplace(id, groups.size());
    if (fresh) groups.push_back({key, {}, ""});
    groups[it->second].rows.push_back(&r);
  }
  std::vector<std::string> varying;
  for (const auto& k : keys) {
    std::set<std::string> seen;
    for (const auto& g : groups) seen.insert(g.key[k].dump());
    if (seen.size() > 1) varying.push_back(k);
  }
  for (auto& g : groups) {
    for (const auto& k : varying) g.label += (g.label.empty() ? "" : ", ") + k + "=" + text_of(g.key[k]);
    if (g.label.empty()) g.label = "all";
  }
  return groups;
}

// Columns of unequal length padded with NaN (gnuplot skips the gaps).
Table padded(std::vector<Column> cols) {
  std::size_t n = 0;
  for (const auto& c : cols) n = std::max(n, c.values.size());
  for (auto& c : cols) c.values.resize(n, kNaN);
  Table t;
  t.columns = std::move(cols);
  return t;
}

Records plot_files(const Table& t, const PlotSpec& p, const SummaryOptions& o, const std::string& name) {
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

std::string short_label(const std::string& s) { return s.size() > 60 ? s.substr(0, 57) + "..." : s; }

}  // namespace

const std::vector<std::string>& cut_parameter_columns() {
  static const std::vector<std::string> cols = {
      "dim", "material", "fidelity", "seed", "cutter", "cutter_name", "edge", "diameter_mm",
      "chamfer_angle_deg", "chamfer_length_mm", "wearflat_mm", "back_rake_deg", "side_rake_deg",
      "doc_mm", "velocity_m_s", "confinement_mpa", "cut_length_mm", "block_width_mm"};
  return cols;
}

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

Records summarize_es(const Records& rows, const SummaryOptions& o) {
  const std::vector<std::string> vary = o.vary.empty() ? kWear : o.vary;
  Records out = Records::object();
  Records groups = Records::array();
  std::vector<Column> cols;
  PlotSpec plot;
  plot.title = "E-S diagram: E = E0 + mu S per group";
  plot.x_label = "drilling strength S (MPa)";
  plot.y_label = "specific energy E (MPa)";
  int n = 0;
  for (const Group& g : group_rows(rows, vary)) {
    std::vector<double> s, e;
    std::optional<std::size_t> sharp;
    for (const Records* r : g.rows) {
      if (!std::isfinite(num(*r, "s_mpa")) || !std::isfinite(num(*r, "e_mpa"))) continue;
      if (r->value("edge", "") == "sharp" && !sharp) sharp = s.size();
      s.push_back(num(*r, "s_mpa"));
      e.push_back(num(*r, "e_mpa"));
    }
    const EsFit f = fit_es(s, e, sharp);
    Records j;
    j["group"] = g.label;
    j["points"] = s.size();
    j["ok"] = f.ok;
    j["mu"] = f.ok ? Records(f.mu) : Records();
    j["mu_se"] = f.ok ? Records(f.mu_se) : Records();
    j["e0_mpa"] = f.ok ? Records(f.e0_mpa) : Records();
    j["r2"] = f.ok ? Records(f.r2) : Records();
    j["eps_mpa"] = f.eps_mpa ? Records(*f.eps_mpa) : Records();
    j["zeta"] = f.zeta ? Records(*f.zeta) : Records();
    j["eps_line_mpa"] = f.eps_line_mpa ? Records(*f.eps_line_mpa) : Records();
    j["note"] = f.note;
    groups.push_back(j);
    if (s.empty()) continue;
    ++n;
    const std::string sx = fmt::format("s{}", n), ex = fmt::format("e{}", n);
    cols.push_back({sx, "MPa", s});
    cols.push_back({ex, "MPa", e});
    plot.series.push_back({sx, ex, short_label(g.label), true});
    if (f.ok) {
      const auto [lo, hi] = std::minmax_element(s.begin(), s.end());
      const std::string lx = fmt::format("ls{}", n), ly = fmt::format("le{}", n);
      cols.push_back({lx, "MPa", {*lo, *hi}});
      cols.push_back({ly, "MPa", {f.e0_mpa + f.mu * *lo, f.e0_mpa + f.mu * *hi}});
      plot.series.push_back({lx, ly, fmt::format("mu = {:.2f}", f.mu), false});
    }
  }
  out["summary"] = "es";
  out["vary"] = vary;
  out["groups"] = groups;
  out["plots"] = plot_files(padded(cols), plot, o, "es_diagram");
  return out;
}

Records summarize_optimal_doc(const Records& rows, const SummaryOptions& o) {
  Records groups = Records::array();
  std::vector<Column> cols, opt_cols(4);
  opt_cols[0] = {"p", "MPa", {}}, opt_cols[1] = {"doc_opt", "mm", {}};
  opt_cols[2] = {"p_e", "MPa", {}}, opt_cols[3] = {"e_opt", "MPa", {}};
  PlotSpec plot;
  plot.title = "E against DOC, fitted E = a/d + b + c d";
  plot.x_label = "depth of cut (mm)";
  plot.y_label = "specific energy E (MPa)";
  int n = 0;
  for (const Group& g : group_rows(rows, {"doc_mm"})) {
    std::vector<double> d, e;
    for (const Records* r : g.rows)
      if (std::isfinite(num(*r, "e_mpa")) && std::isfinite(num(*r, "doc_mm")))
        d.push_back(num(*r, "doc_mm")), e.push_back(num(*r, "e_mpa"));
    const OptimalDocFit f = fit_optimal_doc(d, e);
    Records j;
    j["group"] = g.label;
    j["confinement_mpa"] = g.key.value("confinement_mpa", Records());
    j["points"] = d.size();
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
    plot.series.push_back({fmt::format("d{}", n), fmt::format("e{}", n), short_label(g.label), true});
    if (f.ok) {
      std::vector<double> cd, ce;
      const auto [lo, hi] = std::minmax_element(d.begin(), d.end());
      for (int k = 0; k <= 40; ++k) {
        const double x = *lo + (*hi - *lo) * k / 40.0;
        cd.push_back(x), ce.push_back(optimal_doc_curve(f, x));
      }
      cols.push_back({fmt::format("cd{}", n), "mm", cd});
      cols.push_back({fmt::format("ce{}", n), "MPa", ce});
      plot.series.push_back({fmt::format("cd{}", n), fmt::format("ce{}", n), "fit", false});
    }
    if (min && j["confinement_mpa"].is_number()) {
      opt_cols[0].values.push_back(j["confinement_mpa"].get<double>());
      opt_cols[1].values.push_back(f.doc_opt_mm);
      opt_cols[2].values.push_back(j["confinement_mpa"].get<double>());
      opt_cols[3].values.push_back(f.e_opt_mpa);
    }
  }
  Records out;
  out["summary"] = "optimal-doc";
  out["groups"] = groups;
  Records plots = plot_files(padded(cols), plot, o, "e_vs_doc");
  PlotSpec vs_p;
  vs_p.title = "optimal depth of cut and E_opt against mud pressure";
  vs_p.x_label = "mud pressure (MPa)";
  vs_p.y_label = "DOC_opt (mm)";
  vs_p.series = {{"p", "doc_opt", "DOC_opt", true}};
  vs_p.y2_label = "E_opt (MPa)";
  vs_p.series_y2 = {{"p_e", "e_opt", "E_opt", true}};
  for (const auto& f : plot_files(padded(opt_cols), vs_p, o, "optimum_vs_pressure")) plots.push_back(f);
  out["plots"] = plots;
  return out;
}

Records summarize_envelope(const Records& lab, const SummaryOptions& o) {
  std::vector<double> s3, s1;
  for (const auto& r : lab)
    if (std::isfinite(num(r, "sigma3_mpa")) && std::isfinite(num(r, "peak_stress_mpa")))
      s3.push_back(num(r, "sigma3_mpa")), s1.push_back(num(r, "peak_stress_mpa"));
  Records out;
  out["summary"] = "envelope";
  out["points"] = s3.size();
  Records segs = Records::array();
  std::vector<Column> cols = {{"sigma3", "MPa", s3}, {"sigma1", "MPa", s1}, {"fs3", "MPa", {}}, {"fs1", "MPa", {}}};
  for (const EnvelopeSegment& s : fit_envelope(s3, s1, {0.0, 5.0, 30.0, 70.0})) {
    Records j;
    j["sigma3_from_mpa"] = s.sigma3_lo_mpa;
    j["sigma3_to_mpa"] = s.sigma3_hi_mpa;
    j["points"] = s.points;
    j["cohesion_mpa"] = s.ok ? Records(s.cohesion_mpa) : Records();
    j["friction_angle_deg"] = s.ok ? Records(s.phi_deg) : Records();
    j["note"] = s.note;
    segs.push_back(j);
    if (s.ok)
      for (double x : {s.sigma3_lo_mpa, s.sigma3_hi_mpa}) {
        cols[2].values.push_back(x);
        cols[3].values.push_back(s.q_mpa + s.k * x);
      }
  }
  out["segments"] = segs;
  if (s3.empty()) out["note"] = "no lab results in the database: run a lab study (studies/lab-envelope-3d.yaml)";
  PlotSpec p;
  p.title = "Mohr-Coulomb envelope of the synthetic rock (piecewise fit)";
  p.x_label = "confining stress sigma3 (MPa)";
  p.y_label = "peak axial stress sigma1 (MPa)";
  p.series = {{"sigma3", "sigma1", "virtual triaxial tests", true}, {"fs3", "fs1", "piecewise Mohr-Coulomb", false}};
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
  std::vector<EnvelopeSegment> env;
  if (!lab.empty()) {
    std::vector<double> s3, s1;
    for (const auto& r : lab) s3.push_back(num(r, "sigma3_mpa")), s1.push_back(num(r, "peak_stress_mpa"));
    env = fit_envelope(s3, s1, {0.0, 5.0, 30.0, 70.0});
  }
  std::vector<double> phi = o.phi_deg;
  if (phi.empty())
    for (const auto& s : env) phi.push_back(s.ok ? s.phi_deg : kNaN);
  const bool phi_ok = phi.size() == 3 && std::all_of(phi.begin(), phi.end(), [](double v) { return std::isfinite(v); });
  if (eopt.empty() || eopt.begin()->first > 0.1 || !phi_ok) {
    out["note"] = fmt::format(
        "the model needs E_opt at 0 MPa (fitted: {}) and three Mohr-Coulomb angles (lab series in the "
        "database or --phi; have {})",
        eopt.empty() || eopt.begin()->first > 0.1 ? "none" : "yes", phi_ok ? "yes" : "no");
    out["table"] = Records::array();
    return out;
  }
  // theta_f from the mean aggressiveness of the sharp cuts near each optimum.
  double m_sum = 0.0;
  int m_n = 0;
  for (const auto& r : sharp) {
    const auto it = dopt.find(num(r, "confinement_mpa"));
    if (it != dopt.end() && std::abs(num(r, "doc_mm") - it->second) <= 0.3 && std::isfinite(num(r, "m")))
      m_sum += num(r, "m"), ++m_n;
  }
  if (m_n == 0)
    for (const auto& r : sharp)
      if (std::isfinite(num(r, "m"))) m_sum += num(r, "m"), ++m_n;
  const double m_mean = m_sum / m_n;
  const double back_rake = num(sharp[0], "back_rake_deg");
  EoptModel model{eopt.begin()->second, {{0, 5, phi[0]}, {5, 30, phi[1]}, {30, 70, phi[2]}},
                  theta_f_deg(m_mean, back_rake)};
  out["e0_mpa"] = model.e0_mpa;
  out["phi_deg"] = phi;
  out["m_mean"] = m_mean;
  out["theta_f_deg"] = model.theta_f_deg;
  Records table = Records::array();
  std::vector<Column> cols = {{"p", "MPa", {}}, {"model", "MPa", {}}, {"pf", "MPa", {}}, {"fitted", "MPa", {}},
                              {"da", "MPa", {}}, {"cd", "MPa", {}}};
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
  plot.title = fmt::format("E_opt model (E0 {:.0f} MPa, theta_f {:.1f} deg) and fitted optima", model.e0_mpa,
                           model.theta_f_deg);
  plot.x_label = "mud pressure (MPa)";
  plot.y_label = "optimal specific energy (MPa)";
  plot.series = {{"p", "model", "E_opt model", false}, {"pf", "fitted", "fitted E_opt (DEM)", true}};
  if (!env.empty()) {
    plot.series.push_back({"p", "da", "Detournay-Atkinson", false});
    plot.series.push_back({"p", "cd", "Cheatham-Daniels", false});
  }
  out["plots"] = plot_files(padded(cols), plot, o, "eopt_model");
  return out;
}

Records summarize_factor(const Records& rows, const SummaryOptions& o) {
  if (o.x.empty()) throw std::invalid_argument("--x: name the factor for the x axis (e.g. doc_mm)");
  const auto& params = cut_parameter_columns();
  if (std::find(params.begin(), params.end(), o.x) == params.end())
    throw std::invalid_argument(fmt::format("--x {}: not a job parameter", o.x));
  Records table = Records::array();
  std::vector<Column> cols;
  PlotSpec pe;
  pe.title = fmt::format("E against {}", o.x);
  pe.x_label = o.x;
  pe.y_label = "specific energy E (MPa)";
  PlotSpec pm = pe;
  pm.title = fmt::format("M against {}", o.x);
  pm.y_label = "aggressiveness M (-)";
  int n = 0;
  for (const Group& g : group_rows(rows, {o.x})) {
    std::map<double, std::vector<const Records*>> by_x;
    for (const Records* r : g.rows) by_x[num(*r, o.x)].push_back(r);
    ++n;
    Column cx{fmt::format("x{}", n), "", {}}, ce{fmt::format("e{}", n), "MPa", {}}, cm{fmt::format("m{}", n), "", {}};
    for (const auto& [x, rs] : by_x) {
      double e = 0, s = 0, m = 0;
      for (const Records* r : rs) e += num(*r, "e_mpa"), s += num(*r, "s_mpa"), m += num(*r, "m");
      const double k = static_cast<double>(rs.size());
      table.push_back({{"group", g.label}, {o.x, x}, {"replicates", rs.size()}, {"e_mpa", e / k},
                       {"s_mpa", s / k}, {"m", m / k}});
      cx.values.push_back(x), ce.values.push_back(e / k), cm.values.push_back(m / k);
    }
    pe.series.push_back({cx.name, ce.name, short_label(g.label), false});
    pm.series.push_back({cx.name, cm.name, short_label(g.label), false});
    cols.push_back(cx), cols.push_back(ce), cols.push_back(cm);
  }
  Records out;
  out["summary"] = "factor";
  out["x"] = o.x;
  out["table"] = table;
  Records plots = plot_files(padded(cols), pe, o, "e_vs_" + o.x);
  for (const auto& f : plot_files(padded(cols), pm, o, "m_vs_" + o.x)) plots.push_back(f);
  out["plots"] = plots;
  return out;
}

Records summarize_surface(const Records& rows, const SummaryOptions& o) {
  Records groups = Records::array();
  for (const Group& g : group_rows(rows, {o.surface_x, o.surface_y})) {
    std::vector<double> x, y, e;
    for (const Records* r : g.rows)
      if (std::isfinite(num(*r, "e_mpa")))
        x.push_back(num(*r, o.surface_x)), y.push_back(num(*r, o.surface_y)), e.push_back(num(*r, "e_mpa"));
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
  }
  Records out;
  out["summary"] = "surface";
  out["x"] = o.surface_x;
  out["y"] = o.surface_y;
  out["groups"] = groups;
  return out;
}

}  // namespace rockcut
