#include "campaign/query.h"

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>
#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <stdexcept>

#include "campaign/store.h"

namespace rockcut {

namespace {

SQLite::Database open_readonly(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::invalid_argument(path + ": no such database");
  SQLite::Database db(path, SQLite::OPEN_READONLY, 10000);
  return db;
}

nlohmann::ordered_json rows_of(SQLite::Statement& q) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  while (q.executeStep()) {
    nlohmann::ordered_json row;
    for (int c = 0; c < q.getColumnCount(); ++c) {
      const SQLite::Column col = q.getColumn(c);
      const std::string name = q.getColumnName(c);
      if (col.isNull())
        row[name] = nullptr;
      else if (col.isInteger())
        row[name] = col.getInt64();
      else if (col.isFloat())
        row[name] = col.getDouble();
      else
        row[name] = col.getString();
    }
    out.push_back(row);
  }
  return out;
}

std::vector<std::string> columns_of(SQLite::Database& db, const std::string& view) {
  SQLite::Statement q(db, fmt::format("SELECT name FROM pragma_table_info('{}')", view));
  std::vector<std::string> out;
  while (q.executeStep()) out.push_back(q.getColumn(0).getString());
  return out;
}

struct Condition {
  std::string column, op, value;
};

Condition parse_condition(const std::string& s, const std::set<std::string>& known) {
  static const std::regex re(R"(^\s*([A-Za-z_][A-Za-z0-9_]*)\s*(<=|>=|!=|=|<|>|~)\s*(.*?)\s*$)");
  std::smatch m;
  if (!std::regex_match(s, m, re))
    throw std::invalid_argument(fmt::format(
        "--where '{}': expected COLUMN OP VALUE with OP one of = != < <= > >= ~ (LIKE)", s));
  Condition c{m[1].str(), m[2].str(), m[3].str()};
  if (!known.count(c.column)) {
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    throw std::invalid_argument(
        fmt::format("--where '{}': no column '{}' (columns: {})", s, c.column, list));
  }
  return c;
}

void bind_text_or_number(SQLite::Statement& q, int i, const std::string& v) {
  try {
    std::size_t used = 0;
    const double d = std::stod(v, &used);
    if (used == v.size()) {
      q.bind(i, d);
      return;
    }
  } catch (const std::exception&) {
  }
  q.bind(i, v);
}

}  // namespace

nlohmann::ordered_json query_database(const std::string& path, const QueryOptions& o) {
  SQLite::Database db = open_readonly(path);
  if (!o.sql.empty()) {
    SQLite::Statement q(db, o.sql);
    // The database is open read-only: a statement that writes fails.
    return rows_of(q);
  }
  std::string kind = o.kind;
  if (kind == "auto") {
    const int cuts = db.execAndGet("SELECT COUNT(*) FROM v_cut_results").getInt();
    kind = cuts > 0 ? "cut" : "lab";
  }
  const std::string view = kind == "cut"    ? "v_cut_results"
                           : kind == "lab"  ? "v_lab_results"
                           : kind == "jobs" ? "v_jobs"
                                            : "";
  if (view.empty()) throw std::invalid_argument("--kind must be cut, lab, jobs or auto");
  const std::vector<std::string> all = columns_of(db, view);
  const std::set<std::string> known(all.begin(), all.end());
  std::string select;
  for (const auto& c : o.columns.empty() ? all : o.columns) {
    if (!known.count(c))
      throw std::invalid_argument(fmt::format("--columns: no column '{}' in {}", c, view));
    select += (select.empty() ? "" : ", ") + std::string("v.") + c;
  }
  std::vector<Condition> conds;
  for (const auto& w : o.where) conds.push_back(parse_condition(w, known));
  std::string sql = fmt::format("SELECT {} FROM {} v", select, view);
  std::string order = "v.job_id";
  if (view != "v_jobs") {
    // The design order of the (first) study that planned each job.
    sql +=
        " LEFT JOIN (SELECT cj.job_id, MIN(cj.position) AS position FROM campaign_jobs cj JOIN "
        "campaigns c ON c.id = cj.campaign_id" +
        std::string(o.study.empty() ? "" : " WHERE c.name = ?") +
        " GROUP BY cj.job_id) d ON d.job_id = v.job_id";
    order = "d.position";
    if (view == "v_cut_results") order += ", v.pass";
  } else {
    order = "v.study, v.position";
  }
  std::string where;
  if (!o.study.empty()) where = view == "v_jobs" ? "v.study = ?" : "d.position IS NOT NULL";
  for (const auto& c : conds) {
    const std::string op = c.op == "~" ? "LIKE" : c.op;
    where += (where.empty() ? "" : " AND ") + fmt::format("v.{} {} ?", c.column, op);
  }
  if (!where.empty()) sql += " WHERE " + where;
  if (!o.order_by.empty()) {
    if (!known.count(o.order_by))
      throw std::invalid_argument(fmt::format("--order-by: no column '{}'", o.order_by));
    order = "v." + o.order_by;
  }
  sql += " ORDER BY " + order;
  SQLite::Statement q(db, sql);
  int i = 1;
  if (!o.study.empty()) q.bind(i++, o.study);
  for (const auto& c : conds) bind_text_or_number(q, i++, c.value);
  return rows_of(q);
}

nlohmann::ordered_json database_status(const std::string& path) {
  SQLite::Database db = open_readonly(path);
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  SQLite::Statement studies(
      db, "SELECT id, name, kind, study_file, updated_at FROM campaigns ORDER BY id");
  while (studies.executeStep()) {
    nlohmann::ordered_json s;
    const int id = studies.getColumn(0).getInt();
    s["study"] = studies.getColumn(1).getString();
    s["kind"] = studies.getColumn(2).getString();
    s["study_file"] = studies.getColumn(3).getString();
    s["updated_at"] = studies.getColumn(4).getString();
    std::map<std::string, long long> counts{
        {"pending", 0}, {"running", 0}, {"interrupted", 0}, {"done", 0}, {"failed", 0}};
    SQLite::Statement c(db,
                        "SELECT j.status, COUNT(*) FROM campaign_jobs cj JOIN jobs j ON j.job_id = "
                        "cj.job_id WHERE cj.campaign_id = ? GROUP BY j.status");
    c.bind(1, id);
    long long total = 0;
    while (c.executeStep()) {
      counts[c.getColumn(0).getString()] = c.getColumn(1).getInt64();
      total += c.getColumn(1).getInt64();
    }
    s["total"] = total;
    SQLite::Statement f(
        db,
        "SELECT j.job_id, cj.label, j.status, j.error_kind, j.error, j.started_at, j.host, "
        "j.pid FROM campaign_jobs cj JOIN jobs j ON j.job_id = cj.job_id WHERE "
        "cj.campaign_id = ? AND j.status IN ('failed', 'running') ORDER BY cj.position");
    f.bind(1, id);
    nlohmann::ordered_json failed = nlohmann::ordered_json::array(),
                           running = nlohmann::ordered_json::array(),
                           interrupted = nlohmann::ordered_json::array();
    while (f.executeStep()) {
      nlohmann::ordered_json j;
      j["job_id"] = f.getColumn(0).getString();
      j["label"] = f.getColumn(1).getString();
      if (f.getColumn(2).getString() == "failed") {
        j["error_kind"] = f.getColumn(3).isNull() ? "" : f.getColumn(3).getString();
        j["error"] = f.getColumn(4).isNull() ? "" : f.getColumn(4).getString();
        failed.push_back(j);
      } else {
        j["since"] = f.getColumn(5).isNull() ? "" : f.getColumn(5).getString();
        j["host"] = f.getColumn(6).isNull() ? "" : f.getColumn(6).getString();
        const long long pid = f.getColumn(7).isNull() ? 0 : f.getColumn(7).getInt64();
        if (pid > 0) j["pid"] = pid;
        // Its process died (kill -9, a crash, a node reboot): the next run resets it.
        if (process_is_gone(j["host"].get<std::string>(), pid)) {
          --counts["running"], ++counts["interrupted"];
          interrupted.push_back(j);
        } else {
          running.push_back(j);
        }
      }
    }
    for (const char* k : {"done", "running", "interrupted", "pending", "failed"}) s[k] = counts[k];
    s["failed_jobs"] = failed;
    s["running_jobs"] = running;
    s["interrupted_jobs"] = interrupted;
    out.push_back(s);
  }
  return out;
}

nlohmann::ordered_json status_problems(const nlohmann::ordered_json& st) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  auto add = [&](const nlohmann::ordered_json& j, const char* status, const std::string& why) {
    rows.push_back(
        {{"job_id", j["job_id"]}, {"status", status}, {"label", j["label"]}, {"why", why}});
  };
  for (const auto& j : st["failed_jobs"])
    add(j, "failed", j["error_kind"].get<std::string>() + ": " + j["error"].get<std::string>());
  for (const auto& j : st["running_jobs"])
    add(j, "running",
        fmt::format("since {} on {}", j["since"].get<std::string>(), j["host"].get<std::string>()));
  for (const auto& j : st["interrupted_jobs"])
    add(j, "interrupted",
        fmt::format(
            "running since {} on {}, but its process ({}) is gone; `rockcut run` runs it again",
            j["since"].get<std::string>(), j["host"].get<std::string>(),
            j["pid"].get<long long>()));
  return rows;
}

}  // namespace rockcut
