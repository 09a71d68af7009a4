// rockcut status: what is done, running, pending and failed in a database, and why.
#include <fmt/format.h>

#include <memory>

#include "campaign/cli/commands.h"
#include "campaign/output.h"
#include "campaign/query.h"
#include "campaign/slurm.h"

namespace rockcut::cli {

namespace {

struct StatusArgs {
  std::string db;
  std::string format = "table";
};

void status(const StatusArgs& a) {
  const OutputFormat f = parse_format(a.format);
  nlohmann::ordered_json st;
  try {
    st = database_status(a.db);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (f == OutputFormat::Json) {
    print_records(st, f);
    return;
  }
  nlohmann::ordered_json counts = nlohmann::ordered_json::array(),
                         problems = nlohmann::ordered_json::array();
  for (const auto& s : st) {
    counts.push_back({{"study", s["study"]},
                      {"total", s["total"]},
                      {"done", s["done"]},
                      {"running", s["running"]},
                      {"interrupted", s["interrupted"]},
                      {"pending", s["pending"]},
                      {"failed", s["failed"]}});
    for (const auto& p : status_problems(s)) {
      nlohmann::ordered_json row = {{"study", s["study"]}};
      row.update(p);
      problems.push_back(row);
    }
  }
  print_records(counts, f);
  if (!problems.empty()) {
    fmt::print("\n");
    print_records(problems, f);
  }
}

}  // namespace

void add_status_command(CLI::App& app) {
  auto s = std::make_shared<StatusArgs>();
  CLI::App* status_cmd =
      app.add_subcommand("status", "what is done, running, pending and failed (and why)");
  status_cmd->add_option("db", s->db, "database")->required();
  status_cmd->add_option("--format", s->format, "table | json | csv")->capture_default_str();
  status_cmd->callback([s] { status(*s); });
}

}  // namespace rockcut::cli
