// rockcut query: result rows, job parameters and results together.
#include <memory>
#include <sstream>

#include "campaign/cli/commands.h"
#include "campaign/output.h"
#include "campaign/query.h"

namespace rockcut::cli {

namespace {

struct QueryArgs {
  std::string db;
  QueryOptions q;
  std::string columns;
  std::string format = "table";
};

void query(QueryArgs a) {
  const OutputFormat f = parse_format(a.format);
  std::stringstream ss(a.columns);
  for (std::string c; std::getline(ss, c, ',');)
    if (!c.empty()) a.q.columns.push_back(c);
  nlohmann::ordered_json rows;
  try {
    rows = query_database(a.db, a.q);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  print_records(rows, f);
}

}  // namespace

void add_query_command(CLI::App& app) {
  auto q = std::make_shared<QueryArgs>();
  CLI::App* query_cmd =
      app.add_subcommand("query", "result rows: job parameters and results together");
  query_cmd->add_option("db", q->db, "database")->required();
  query_cmd->add_option("--where", q->q.where,
                        "COLUMN OP VALUE (= != < <= > >= ~), repeatable, ANDed");
  query_cmd->add_option("--columns", q->columns, "comma-separated columns (default: all)");
  query_cmd->add_option("--kind", q->q.kind, "cut | lab | jobs | auto")->capture_default_str();
  query_cmd->add_option("--study", q->q.study, "only this study's jobs");
  query_cmd->add_option("--order-by", q->q.order_by, "a column (default: design order)");
  query_cmd->add_option("--sql", q->q.sql,
                        "any read-only SQL (views: v_cut_results, v_lab_results, v_jobs)");
  query_cmd->add_option("--format", q->format, "table | json | csv")->capture_default_str();
  query_cmd->callback([q] { query(*q); });
}

}  // namespace rockcut::cli
