// Reading a campaign database back: result rows (parameters and results together)
// filtered by simple conditions, or any SQL, as JSON records.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rockcut {

struct QueryOptions {
  std::string kind = "auto";         // cut | lab | jobs | auto (cut if any, else lab)
  std::vector<std::string> where;    // "doc_mm=1", "e_mpa>100", "edge!=blunt", "material~vosges%"
  std::vector<std::string> columns;  // empty = all
  std::string study;                 // only this study's jobs
  std::string sql;                   // anything else (read-only)
  std::string order_by;              // a column; default: the design order
};

// One object per row. Throws std::invalid_argument for an unknown column or a bad condition.
nlohmann::ordered_json query_database(const std::string& db_path, const QueryOptions& q);

// Counts per status and the failed jobs with their reasons, per study. A 'running' job
// whose process on this host is gone counts as 'interrupted' (interrupted_jobs).
nlohmann::ordered_json database_status(const std::string& db_path);

// The failed, running and interrupted jobs of one study of database_status, one row each
// (job_id, status, label, why), for the tables of `rockcut status` and `submit --wait`.
nlohmann::ordered_json status_problems(const nlohmann::ordered_json& study_status);

}  // namespace rockcut
