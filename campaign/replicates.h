// Replicates chosen from the measured scatter: a study's `replicates: {min, max,
// precision_pct}`. Every design point runs `min` specimens first; then, round by round,
// each point whose 95 % Student t interval of E or of M (first pass) is wider than
// +-precision_pct of its mean gets the seeds its own spread says it needs
// (replicates_for_half_width), at most doubling a round (a spread from three specimens is
// known to within a factor of about two) and never beyond `max`. A round's decision depends
// only on stored results, so a killed run finds the rounds it had decided and resumes.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "campaign/runner.h"
#include "campaign/study.h"

namespace rockcut {

// E and M of a finished job's first pass.
struct ReplicateValues {
  double e_mpa = 0.0, m = 0.0;
};

// Where one design point stands: its replicates so far, the finished ones, the interval's
// half-width in % of the mean (the wider of E's and M's; NaN below 2 finished), and the
// count it asks for next (equal to `attempted` when it is done growing).
struct PointReplicates {
  std::string label;  // the point's factor values, seed left out
  std::size_t attempted = 0, finished = 0, next = 0;
  double e_ci95_pct = 0.0, m_ci95_pct = 0.0;
  bool at_max = false;  // stopped by `max` short of the precision
};

// The next round's replicate count of each point (Study::point_replicates), from the
// counts so far and the finished results (job id -> values; failed jobs are absent).
std::vector<PointReplicates> next_replicates(const Study& study,
                                             const std::vector<std::size_t>& counts,
                                             const std::map<std::string, ReplicateValues>& done);

// The settled jobs of the study in a database (empty: none yet): the finished ones with
// their first-pass E and M, the failed ones with NaN for both.
std::map<std::string, ReplicateValues> finished_values(const std::string& db_path,
                                                       const Study& study);

// Where an adaptive study stands in a database: the rounds its stored results have
// decided (each round's new jobs all finished), the counts they reached, and what each
// point asks for next. `rounds` is 0 while the first round's jobs are not all finished.
struct ReplicateState {
  int rounds = 0;
  std::vector<std::size_t> counts;    // the jobs decided so far, per point
  std::vector<PointReplicates> next;  // what each point asks for from those
  std::size_t jobs_next = 0;          // jobs the next round adds
  double core_s_next = 0.0;           // their estimated cost
};
ReplicateState replicate_state(const Study& study,
                               const std::map<std::string, ReplicateValues>& done);

// The study with each point's first counts[p] replicates as its jobs, point by point.
Study with_replicates(const Study& study, const std::vector<std::size_t>& counts);

// `rockcut run` for an adaptive study: rounds of run_study until no point asks for more.
// Shards are refused (a round depends on the one before).
RunSummary run_adaptive_study(const Study& study, const std::string& db_path,
                              const RunOptions& options);

}  // namespace rockcut
