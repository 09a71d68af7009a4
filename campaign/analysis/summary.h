// What a campaign's results mean (brief section 6): E-S lines per wear group, the
// optimal depth of cut per pressure, the optimal-specific-energy model beside the
// fitted E_opt and the analytical predictors, the Mohr-Coulomb envelope of the lab
// series, E/S/M against any factor, and a two-factor response surface. Each summary
// returns JSON records and, given a folder, writes its plots there (PNG and SVG).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rockcut {

using Records = nlohmann::ordered_json;

struct SummaryOptions {
  std::vector<std::string> vary;  // factors that change inside a group (E-S default: wear)
  std::string plots_dir;          // empty: no plots
  std::vector<double> phi_deg;    // E_opt model: Mohr-Coulomb angles 0-5/5-30/30-70 MPa
                                  // when the database has no lab series
  std::string x;                  // factor summary: the x axis
  std::vector<std::string> by;    // factor summary: one facet (table block, plot) per value
  std::string surface_x, surface_y;
  std::string lab_data;  // envelope: laboratory CSV (conf_mpa, peak_stress_mpa) drawn beside
  // Factor summary: each point's interval as a % of its mean, and the replicates that its
  // measured spread needs for +-precision_pct (95 %).
  double precision_pct = 10.0;
};

// Result rows of the first pass of every finished cut (v_cut_results), lab rows.
Records load_cut_rows(const std::string& db_path);
Records load_lab_rows(const std::string& db_path);

Records summarize_es(const Records& cut_rows, const SummaryOptions& o);
Records summarize_optimal_doc(const Records& cut_rows, const SummaryOptions& o);
Records summarize_envelope(const Records& lab_rows, const SummaryOptions& o);
Records summarize_eopt_model(const Records& cut_rows, const Records& lab_rows,
                             const SummaryOptions& o);
Records summarize_factor(const Records& cut_rows, const SummaryOptions& o);
Records summarize_surface(const Records& cut_rows, const SummaryOptions& o);

// A number field of a result row; NaN when it is absent or not a number.
double number_field(const Records& row, const std::string& key);
// A parameter value as a label shows it ("-" for none, %g for numbers).
std::string label_text(const Records& v);

// Result rows that share every parameter column except `free`, the seed (replicates pool)
// and the 3D block width (it follows the groove, so the DOC and the cutter), in order of
// first appearance. The label names only the fixed parameters that differ between groups.
// The floors below which a fit explains too little to be reported as ok (R^2): an E-S line
// and an E(d) curve for the optimal depth of cut.
inline constexpr double kEsMinR2 = 0.5;
inline constexpr double kOptimalDocMinR2 = 0.5;
// Series a panel of a factor summary holds before the facet goes on in a next panel.
inline constexpr std::size_t kSeriesPerPanel = 6;

struct RowGroup {
  Records key = Records::object();  // the fixed parameters
  std::vector<const Records*> rows;
  std::string label;  // the full key of what varies between groups: "doc_mm=1, cutter_name=sharp"
  std::string title;  // the same in words, for legends: "DOC 1 mm, sharp"
};
// Rows grouped by what tells one model point from another (row_grouping_keys()), less
// the `free` keys, the seed and the block width.
std::vector<RowGroup> group_rows(const Records& rows, const std::vector<std::string>& free);
// The job's parameters and the physics version it ran on: a study rerun after a model
// change has the same parameters and other numbers, and its rows are not pooled with the old.
const std::vector<std::string>& row_grouping_keys();
// The grouping keys (less the seed, the block width and `leave_out`) whose values differ
// between the groups: what a group's label must name.
std::vector<std::string> keys_that_vary(const std::vector<RowGroup>& groups,
                                        const std::vector<std::string>& leave_out);

// A factor's value in words for a legend: "DOC 1 mm", "p 20 MPa", "wear flat 0.5 mm", a
// cutter by its name.
std::string factor_words(const std::string& key, const Records& value);
// An axis label in words and units: "depth of cut d (mm)", "mud pressure p_m (MPa)".
std::string axis_words(const std::string& key);
// A facet's title: its factors in words ("p 20 MPa, DOC 1 mm") from one of its rows.
std::string facet_words(const Records& row, const std::vector<std::string>& by);

}  // namespace rockcut
