// `rockcut summary DB --es|--optimal-doc|--eopt-model|--envelope|--x F|--surface X,Y`:
// what a campaign's results mean, as tables and plots.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include "campaign/analysis/compare.h"
#include "campaign/analysis/report_html.h"
#include "campaign/analysis/summary.h"
#include "campaign/cli/commands.h"
#include "campaign/cli/summary_tables.h"
#include "campaign/output.h"
#include "campaign/query.h"
#include "campaign/store.h"
#include "core/base/data_paths.h"
#include "core/base/version.h"
#include "core/io/file_publish.h"

namespace rockcut::cli {

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string t; std::getline(ss, t, ',');)
    if (!t.empty()) out.push_back(t);
  return out;
}

struct SummaryArgs {
  std::string db;
  bool es = false, optimal_doc = false, eopt = false, envelope = false;
  std::string x, by, surface, vary, phi, plots;
  std::string lab_data = default_lab_data();
  std::string format = "table";
  double precision_pct = 10.0;
};

std::string default_plots_dir(const std::string& db) {
  const std::filesystem::path p(db);
  return (p.parent_path() / (p.stem().string() + "-summary")).string();
}

SummaryOptions options_of(const SummaryArgs& a) {
  SummaryOptions o;
  o.vary = split(a.vary);
  for (const auto& v : split(a.phi)) {
    try {
      o.phi_deg.push_back(std::stod(v));
    } catch (const std::exception&) {
      throw UsageError("--phi takes three angles in degrees, e.g. 46.2,31.6,24.1");
    }
  }
  if (!o.phi_deg.empty() && o.phi_deg.size() != 3)
    throw UsageError("--phi takes three angles (0-5, 5-30, 30-70 MPa)");
  o.plots_dir = a.plots.empty() ? default_plots_dir(a.db) : a.plots;
  o.x = a.x;
  o.by = split(a.by);
  if (!(a.precision_pct > 0.0 && a.precision_pct < 100.0))
    throw UsageError("--precision-pct takes a half-width between 0 and 100 % of the mean");
  o.precision_pct = a.precision_pct;
  if (!o.by.empty() && o.x.empty()) throw UsageError("--by facets a factor summary: give --x too");
  o.lab_data = lab_data_of(a.lab_data);
  if (!a.surface.empty()) {
    const auto xy = split(a.surface);
    if (xy.size() != 2) throw UsageError("--surface takes two factors, e.g. doc_mm,side_rake_deg");
    o.surface_x = xy[0], o.surface_y = xy[1];
  }
  return o;
}

void print_summary(const Records& s, OutputFormat f) {
  if (f == OutputFormat::Json) return print_records(s, f);
  const Records& t = main_table(s);
  if (t.empty())
    fmt::print("{}: nothing to summarise{}\n", s.value("summary", ""),
               s.contains("note") ? ": " + s["note"].get<std::string>() : "");
  else
    print_records(t, f);
  if (s.contains("comparison") && !s["comparison"].empty()) {
    if (f == OutputFormat::Table) fmt::print("\nagainst the laboratory:\n");
    print_records(s["comparison"], f);
  }
  if (f == OutputFormat::Table) {
    for (const char* k : {"e0_mpa", "theta_f_deg", "m_mean"})
      if (s.contains(k)) fmt::print("{} = {}\n", k, s[k].dump());
    for (const auto& p : s.value("plots", Records::array()))
      fmt::print("plot: {}\n", p.get<std::string>());
  }
}

void summary(const SummaryArgs& a) {
  const OutputFormat f = parse_format(a.format);
  const SummaryOptions o = options_of(a);
  Records cut, lab;
  try {
    cut = load_cut_rows(a.db);
    lab = load_lab_rows(a.db);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  Records out = Records::object();
  try {
    if (a.es) out["es"] = summarize_es(cut, o);
    if (a.optimal_doc) out["optimal_doc"] = summarize_optimal_doc(cut, o);
    if (a.eopt) out["eopt_model"] = summarize_eopt_model(cut, lab, o);
    if (a.envelope) out["envelope"] = summarize_envelope(lab, o);
    if (!a.x.empty()) out["factor"] = summarize_factor(cut, o);
    if (!a.surface.empty()) out["surface"] = summarize_surface(cut, o);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (out.empty())
    throw UsageError(
        "say which summary: --es, --optimal-doc, --eopt-model, --envelope, --x F or --surface X,Y");
  if (out.size() == 1) return print_summary(out.begin().value(), f);
  if (f == OutputFormat::Json) return print_records(out, f);
  for (const auto& [k, s] : out.items()) {
    fmt::print("== {}\n", k);
    print_summary(s, f);
    fmt::print("\n");
  }
}

}  // namespace

void add_summary_command(CLI::App& app) {
  auto a = std::make_shared<SummaryArgs>();
  CLI::App* c = app.add_subcommand(
      "summary", "what a campaign's results mean: E-S, optimal DOC, E_opt model, envelope");
  c->add_option("db", a->db, "campaign database")->required();
  c->add_flag("--es", a->es,
              "E-S diagram: E = E0 + mu S per group differing only in wear (or --vary)");
  c->add_flag("--optimal-doc", a->optimal_doc, "fit E(DOC) per group: DOC_opt and E_opt");
  c->add_flag("--eopt-model", a->eopt,
              "the piecewise optimal-specific-energy model beside the fitted E_opt");
  c->add_flag("--envelope", a->envelope, "Mohr-Coulomb envelope of the lab series in the database");
  c->add_option("--x", a->x, "E, S, M against this factor, one line per group of the others");
  c->add_option("--by", a->by,
                "F[,G]: with --x, one facet (table block and plot) per value of these factors");
  c->add_option("--precision-pct", a->precision_pct,
                "with --x: the replicates each point's spread needs for a 95 % interval of "
                "+-P % of its mean (columns *_replicates_needed)")
      ->capture_default_str();
  c->add_option(
       "--lab-data", a->lab_data,
       "envelope: laboratory CSV (conf_mpa, peak_stress_mpa) drawn beside; 'none' for none")
      ->capture_default_str();
  c->add_option("--surface", a->surface, "X,Y: quadratic response surface of E and its minimum");
  c->add_option("--vary", a->vary,
                "factors that change inside an E-S group (default: the cutter's wear)");
  c->add_option("--phi", a->phi,
                "E_opt model angles phi(0-5),phi(5-30),phi(30-70) when the db has no lab series");
  c->add_option("--plots", a->plots,
                "folder for plots (default <db>-summary/ beside the database)");
  c->add_option("--format", a->format, "table | json | csv")->capture_default_str();
  c->callback([a] { summary(*a); });
}

}  // namespace rockcut::cli
