// A campaign's cuts against a reference table (the study's Appendix-C layout, or a user's
// own bench data in it): matched on the parameters both have, each point the mean of its
// replicates with a 95 % interval, the reference value, their ratio, and whether the
// reference lies inside the interval.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rockcut {

struct CompareOptions {
  std::string reference;          // CSV path
  std::vector<std::string> skip;  // reference columns left out on purpose
  std::string plots_dir;          // empty: no plots
  double level = 0.95;            // of the intervals
  // Each point's interval as a % of its mean, and the replicates its measured spread needs
  // for +-precision_pct at `level`.
  double precision_pct = 10.0;
};

// The reference columns the comparison understands, as "reference name -> model column
// (role)", for the error that names an unknown one and for the docs.
std::vector<std::string> reference_column_help();

// Bad reference table (unknown column, not a number where one is needed): names the
// file, the column and the line.
class ReferenceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Comparison {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();  // one per matched point
  nlohmann::ordered_json plots = nlohmann::ordered_json::array();
  std::vector<std::string> matched_on;  // model parameter columns used for matching
  std::size_t model_groups = 0, unmatched_groups = 0, reference_rows = 0;
};

// `cut_rows`: the first-pass result rows of a campaign (load_cut_rows).
Comparison compare_with_reference(const nlohmann::ordered_json& cut_rows, const CompareOptions& o);

}  // namespace rockcut
