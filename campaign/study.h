// Study files: a campaign's defaults, factors and design, validated against
// schemas/study.schema.json before anything runs, and expanded into jobs.
#pragma once

#include <string>
#include <vector>

#include "campaign/job.h"
#include "campaign/yaml_json.h"

namespace rockcut {

// The label of a job made from these factor values: "doc_mm=1, confinement_mpa=20".
std::string levels_label(const Params& levels);

// One job of a study: the job resolved once (campaign/job.h), and the factor values that
// made it.
struct JobSpec : ResolvedJob {
  Params levels;  // the factor values (and point keys) that made it: its label
  std::string label() const { return levels_label(levels); }
};

// How many specimens (seeds) each design point gets. `replicates: N` fixes the count;
// `replicates: {min, max, precision_pct}` chooses it from the measured scatter: every point
// starts with min, and `rockcut run` adds seeds (campaign/replicates.h) to each point whose
// 95 % interval of E or M is wider than +-precision_pct of its mean, up to max.
struct ReplicateRule {
  int min = 1, max = 1;
  double precision_pct = 0.0;  // 0: a fixed count
  bool adaptive() const { return max > min; }
};

struct Study {
  std::string name;
  std::string kind;  // cut | lab
  std::string file;
  std::string description;
  Params source;                          // the validated document
  std::vector<std::string> factor_names;  // in the file's order, zip groups included
  std::vector<JobSpec> jobs;              // full design, exclusions applied, extra points last
  ReplicateRule replicates;
  // Adaptive replicates: each design point's jobs for all `max` seeds, in seed order;
  // `jobs` holds the first `min` of each, point by point.
  std::vector<std::vector<JobSpec>> point_replicates;
};

// Every error names the file, line, column and key; nothing is half-expanded.
// `set` holds KEY=VALUE overrides of the study's defaults (values read as YAML scalars),
// e.g. "fidelity=quick" to try a thesis-resolution protocol cheaply.
Study load_study(const std::string& path, const std::string& materials_dir = "",
                 const std::vector<std::string>& set = {});
Study parse_study(const std::string& yaml_text, const std::string& file,
                  const std::string& materials_dir = "", const std::vector<std::string>& set = {});

// The specimens that the jobs at `positions` need and `cache_dir` (empty: the default)
// does not hold yet: how many, and one core's seconds to build them, each key once.
struct SpecimenBuild {
  std::size_t count = 0;
  double seconds = 0.0;
};
SpecimenBuild specimens_to_build(const std::vector<JobSpec>& jobs,
                                 const std::vector<std::size_t>& positions,
                                 const std::string& cache_dir = "");

// Schema errors of a document (file:line:col: key: message), empty when valid.
std::vector<std::string> schema_errors(const YamlDocument& doc);

}  // namespace rockcut
