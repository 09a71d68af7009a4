// `rockcut compare DB --reference FILE.csv`: a campaign's cuts against a reference table
// (the study's Appendix-C columns, or a user's bench data in that layout).
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <sstream>

#include "campaign/analysis/compare.h"
#include "campaign/analysis/summary.h"
#include "campaign/cli/commands.h"
#include "campaign/output.h"
#include "core/cutting/cut_signal.h"

namespace rockcut::cli {

namespace {

struct CompareArgs {
  std::string db, reference, out;
  std::vector<std::string> skip;
  bool no_plots = false;
  std::string format = "table";
  double precision_pct = 10.0;
};

std::string fixed(const nlohmann::ordered_json& v, int digits) {
  if (!v.is_number()) return "-";
  return fmt::format("{:.{}f}", v.get<double>(), digits);
}

std::string ci(const nlohmann::ordered_json& v, int digits) {
  if (!v.is_array()) return "-";
  return fmt::format("[{:.{}f}, {:.{}f}]", v[0].get<double>(), digits, v[1].get<double>(), digits);
}

std::string inside(const nlohmann::ordered_json& v) {
  return v.is_boolean() ? (v.get<bool>() ? "yes" : "no") : "-";
}

// The human table: the point, n, then E and M (mean, interval, reference, ratio, inside).
nlohmann::ordered_json readable(const Comparison& c, double precision_pct) {
  const std::string n_e = fmt::format("n for E +-{:g}%", precision_pct),
                    n_m = fmt::format("n for M +-{:g}%", precision_pct);
  nlohmann::ordered_json t = nlohmann::ordered_json::array();
  for (const auto& r : c.rows) {
    nlohmann::ordered_json o;
    if (r.contains("group")) o["group"] = r["group"];
    for (const auto& k : c.matched_on)
      if (r.contains(k) && k != "cutter" && k != "edge" && k != "back_rake_deg" &&
          k != "side_rake_deg")
        o[k] = r[k];
    o["n"] = r["n"];
    if (r.contains("e_mpa_mean")) {
      o["E (MPa)"] = fixed(r["e_mpa_mean"], 0);
      o["E 95% CI"] = ci(r["e_mpa_ci95"], 0);
      o["E ref"] = fixed(r["e_ref_mpa"], 0);
      o["E ratio"] = fixed(r["e_ratio"], 2);
      o["ref in CI"] = inside(r["e_ref_inside"]);
      o[n_e] = r.value("e_mpa_replicates_needed", nlohmann::ordered_json());
    }
    if (r.contains("m_mean")) {
      o["M"] = fixed(r["m_mean"], 2);
      o["M 95% CI"] = ci(r["m_ci95"], 2);
      o["M ref"] = fixed(r["m_ref"], 2);
      o["M ratio"] = fixed(r["m_ratio"], 2);
      o["M ref in CI"] = inside(r["m_ref_inside"]);
      o[n_m] = r.value("m_replicates_needed", nlohmann::ordered_json());
    }
    if (r.contains("ft_cv_mean")) {
      o["CV(Ft)"] = fixed(r["ft_cv_mean"], 2);
      o["CV ref"] = fixed(r["ft_cv_ref"], 2);
    }
    o["drift %"] = ci(r["ft_drift_pct_ci95"], 0);
    o["steady"] = r.value("steady_state", "unknown");
    t.push_back(o);
  }
  return t;
}

std::string default_out(const std::string& db) {
  const std::filesystem::path p(db);
  return (p.parent_path() / (p.stem().string() + "-compare")).string();
}

void compare(const CompareArgs& a) {
  const OutputFormat f = parse_format(a.format);
  CompareOptions o;
  o.reference = a.reference;
  for (const auto& s : a.skip) {
    std::stringstream ss(s);
    for (std::string t; std::getline(ss, t, ',');)
      if (!t.empty()) o.skip.push_back(t);
  }
  if (!(a.precision_pct > 0.0 && a.precision_pct < 100.0))
    throw UsageError("--precision-pct takes a half-width between 0 and 100 % of the mean");
  o.precision_pct = a.precision_pct;
  o.plots_dir = a.no_plots ? "" : (a.out.empty() ? default_out(a.db) : a.out);
  nlohmann::ordered_json rows;
  try {
    rows = load_cut_rows(a.db);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  Comparison c;
  try {
    c = compare_with_reference(rows, o);
  } catch (const ReferenceError& e) {
    throw UsageError(e.what());
  }
  if (f == OutputFormat::Json) return print_records(c.rows, f);
  if (f == OutputFormat::Csv) return print_records(c.rows, f);
  if (c.rows.empty())
    fmt::print("no point of {} matches a row of {} (matched on", a.db, a.reference);
  else
    print_records(readable(c, o.precision_pct), f);
  if (c.rows.empty()) {
    for (const auto& k : c.matched_on) fmt::print(" {}", k);
    fmt::print(")\n");
  }
  fmt::print(
      "\n{} points matched of {} model groups ({} without a reference row); {} reference rows\n",
      c.rows.size(), c.model_groups, c.unmatched_groups, c.reference_rows);
  fmt::print(
      "intervals: 95 % Student t over the replicates (seeds) of each point; ratio = model mean / "
      "reference\n"
      "drift %: the change of Ft across the steady window, 95 % interval over the replicates; "
      "steady = drifting when it excludes 0 and its mean exceeds {:g} %: E then depends on the "
      "cut length\n"
      "n for +-{:g}%: the replicates that each point's measured spread needs for a 95 % interval "
      "of +-{:g} % of its mean (--precision-pct)\n",
      WindowPrecision::kSteadyDriftPct, o.precision_pct, o.precision_pct);
  for (const auto& p : c.plots) fmt::print("plot: {}\n", p.get<std::string>());
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto a = std::make_shared<CompareArgs>();
  std::string known;
  for (const auto& k : reference_column_help()) known += "\n  " + k;
  CLI::App* c = app.add_subcommand(
      "compare",
      "a campaign's cuts against a reference table: mean, 95 % interval, reference, ratio");
  c->footer("Reference columns it knows:" + known);
  c->add_option("db", a->db, "campaign database")->required()->check(CLI::ExistingFile);
  c->add_option("--reference", a->reference,
                "reference CSV (e.g. ../shared/reference/sharp_circular_sr0_br15.csv)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--skip", a->skip, "reference columns to leave out on purpose (comma-separated)");
  c->add_option("--out", a->out,
                "folder for the model-against-reference plots (default: <db>-compare)");
  c->add_flag("--no-plots", a->no_plots, "draw no plots");
  c->add_option("--precision-pct", a->precision_pct,
                "the 95 % half-width, in % of the mean, that the replicates needed are sized for")
      ->capture_default_str();
  c->add_option("--format", a->format, "table | json | csv")->capture_default_str();
  c->callback([a] { compare(*a); });
}

}  // namespace rockcut::cli
