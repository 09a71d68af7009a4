#include "campaign/merge.h"

#include <SQLiteCpp/Statement.h>
#include <SQLiteCpp/Transaction.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <map>
#include <stdexcept>

#include "campaign/store.h"

namespace rockcut {

namespace {

namespace fs = std::filesystem;

// The tables that hold what a finished job produced, keyed by job_id.
const char* const kChildTables[] = {"cut_results", "lab_results", "job_runs", "job_files"};

std::vector<std::string> columns_of(SQLite::Database& db, const std::string& table) {
  SQLite::Statement q(
      db, fmt::format("SELECT name FROM pragma_table_info('{}', 'main') ORDER BY cid", table));
  std::vector<std::string> out;
  while (q.executeStep()) out.push_back(q.getColumn(0).getString());
  return out;
}

void bind_column(SQLite::Statement& q, int i, const SQLite::Column& c) {
  if (c.isNull())
    q.bind(i);
  else
    q.bind(i, c.getString());
}

std::string joined(const std::vector<std::string>& cols, const std::string& prefix = "") {
  std::string s;
  for (const auto& c : cols) s += (s.empty() ? "" : ", ") + prefix + c;
  return s;
}

// The shard is ATTACHed for the duration of its merge (ATTACH cannot happen inside a
// transaction, so each shard gets its own).
class Attached {
 public:
  Attached(SQLite::Database& db, const std::string& path) : db_(db) {
    SQLite::Statement a(db_, "ATTACH DATABASE ? AS shard");
    a.bind(1, path);
    a.exec();
  }
  ~Attached() {
    try {
      db_.exec("DETACH DATABASE shard");
    } catch (const std::exception& e) {
      spdlog::warn("merge: detaching a shard: {}", e.what());
    }
  }
  Attached(const Attached&) = delete;
  Attached& operator=(const Attached&) = delete;

 private:
  SQLite::Database& db_;
};

struct CampaignMap {
  int target_id = 0;
  bool take_design = false;  // the shard's campaign_jobs replace the target's
};

class Merger {
 public:
  explicit Merger(SQLite::Database& db) : db_(db) {
    job_cols_ = columns_of(db_, "jobs");
    for (const char* t : kChildTables) child_cols_[t] = columns_of(db_, t);
    std::vector<std::string> set_cols;
    for (const auto& c : job_cols_)
      if (c != "job_id") set_cols.push_back(c);
    insert_job_sql_ =
        fmt::format("INSERT INTO main.jobs ({0}) SELECT {0} FROM shard.jobs WHERE job_id = ?",
                    joined(job_cols_));
    replace_job_sql_ = fmt::format(
        "UPDATE main.jobs SET ({0}) = (SELECT {0} FROM shard.jobs WHERE job_id = ?1) WHERE job_id "
        "= ?1",
        joined(set_cols));
  }

  void merge_shard(MergeSummary& sum) {
    const std::map<int, CampaignMap> campaigns = merge_campaigns(sum);
    merge_jobs(sum);
    merge_links(campaigns, sum);
  }

 private:
  std::map<int, CampaignMap> merge_campaigns(MergeSummary& sum) {
    std::map<int, CampaignMap> out;
    SQLite::Statement q(db_,
                        "SELECT id, name, kind, study_file, study_json, created_at, updated_at "
                        "FROM shard.campaigns ORDER BY id");
    while (q.executeStep()) {
      const int shard_id = q.getColumn(0).getInt();
      const std::string name = q.getColumn(1).getString();
      const std::string updated = q.getColumn(6).getString();
      SQLite::Statement t(db_, "SELECT id, updated_at FROM main.campaigns WHERE name = ?");
      t.bind(1, name);
      CampaignMap m;
      if (!t.executeStep()) {
        SQLite::Statement ins(db_,
                              "INSERT INTO main.campaigns (name, kind, study_file, study_json, "
                              "created_at, updated_at) VALUES (?, ?, ?, ?, ?, ?)");
        for (int c = 1; c <= 6; ++c) bind_column(ins, c, q.getColumn(c));
        ins.exec();
        m.target_id = static_cast<int>(db_.getLastInsertRowid());
        m.take_design = true;
        ++sum.campaigns_added;
      } else {
        m.target_id = t.getColumn(0).getInt();
        // The study as it was registered last is the campaign's study (as for `rockcut run`).
        if (updated > t.getColumn(1).getString()) {
          SQLite::Statement up(
              db_,
              "UPDATE main.campaigns SET kind = ?, study_file = ?, study_json = ?, "
              "created_at = MIN(created_at, ?), updated_at = ? WHERE id = ?");
          for (int c = 2; c <= 6; ++c) bind_column(up, c - 1, q.getColumn(c));
          up.bind(6, m.target_id);
          up.exec();
          m.take_design = true;
          ++sum.campaigns_updated;
        }
      }
      out[shard_id] = m;
    }
    return out;
  }

  void merge_jobs(MergeSummary& sum) {
    struct Row {
      std::string id, status, finished, target_status, target_finished;
      bool in_target = false;
    };
    std::vector<Row> rows;
    {
      SQLite::Statement q(
          db_,
          "SELECT s.job_id, s.status, COALESCE(s.finished_at, ''), t.job_id IS NOT NULL, "
          "COALESCE(t.status, ''), COALESCE(t.finished_at, '') FROM shard.jobs s "
          "LEFT JOIN main.jobs t ON t.job_id = s.job_id ORDER BY s.job_id");
      while (q.executeStep())
        rows.push_back({q.getColumn(0).getString(), q.getColumn(1).getString(),
                        q.getColumn(2).getString(), q.getColumn(4).getString(),
                        q.getColumn(5).getString(), q.getColumn(3).getInt() != 0});
    }
    SQLite::Statement insert(db_, insert_job_sql_);
    SQLite::Statement replace(db_, replace_job_sql_);
    for (const Row& r : rows) {
      if (!r.in_target) {
        insert.reset();
        insert.bind(1, r.id);
        insert.exec();
        ++sum.jobs_added;
        if (r.status == "done") copy_results(r.id, sum);
        continue;
      }
      const bool target_open = r.target_status == "pending" || r.target_status == "running";
      const bool take =
          r.target_status != "done" &&
          (r.status == "done" ||
           (r.status == "failed" &&
            (target_open || (r.target_status == "failed" && r.finished > r.target_finished))));
      if (!take) {
        ++sum.jobs_kept;
        continue;
      }
      replace.reset();
      replace.bind(1, r.id);
      replace.exec();
      ++sum.jobs_replaced;
      delete_results(r.id);
      if (r.status == "done") copy_results(r.id, sum);
    }
  }

  void delete_results(const std::string& id) {
    for (const char* t : kChildTables) {
      SQLite::Statement d(db_, fmt::format("DELETE FROM main.{} WHERE job_id = ?", t));
      d.bind(1, id);
      d.exec();
    }
  }

  void copy_results(const std::string& id, MergeSummary& sum) {
    delete_results(id);
    for (const char* t : kChildTables) {
      const std::string cols = joined(child_cols_.at(t));
      SQLite::Statement c(
          db_, fmt::format("INSERT INTO main.{0} ({1}) SELECT {1} FROM shard.{0} WHERE job_id = ?",
                           t, cols));
      c.bind(1, id);
      c.exec();
    }
    ++sum.results_copied;
  }

  void merge_links(const std::map<int, CampaignMap>& campaigns, MergeSummary& sum) {
    for (const auto& [shard_id, m] : campaigns) {
      if (m.take_design) {
        // The campaign's job list becomes the shard's: rows it no longer plans go.
        SQLite::Statement del(
            db_,
            "DELETE FROM main.campaign_jobs WHERE campaign_id = ? AND job_id NOT IN "
            "(SELECT job_id FROM shard.campaign_jobs WHERE campaign_id = ?)");
        del.bind(1, m.target_id);
        del.bind(2, shard_id);
        sum.links_changed += static_cast<std::size_t>(del.exec());
        SQLite::Statement up(
            db_,
            "INSERT INTO main.campaign_jobs (campaign_id, job_id, position, label, levels_json) "
            "SELECT ?, job_id, position, label, levels_json FROM shard.campaign_jobs "
            "WHERE campaign_id = ? ON CONFLICT (campaign_id, job_id) DO UPDATE SET "
            "position = excluded.position, label = excluded.label, levels_json = "
            "excluded.levels_json WHERE position IS NOT excluded.position OR label IS NOT "
            "excluded.label OR levels_json IS NOT excluded.levels_json");
        up.bind(1, m.target_id);
        up.bind(2, shard_id);
        sum.links_changed += static_cast<std::size_t>(up.exec());
      } else {
        SQLite::Statement ins(
            db_,
            "INSERT INTO main.campaign_jobs (campaign_id, job_id, position, label, levels_json) "
            "SELECT ?, job_id, position, label, levels_json FROM shard.campaign_jobs "
            "WHERE campaign_id = ? ON CONFLICT (campaign_id, job_id) DO NOTHING");
        ins.bind(1, m.target_id);
        ins.bind(2, shard_id);
        sum.links_changed += static_cast<std::size_t>(ins.exec());
      }
    }
  }

  SQLite::Database& db_;
  std::vector<std::string> job_cols_;
  std::map<std::string, std::vector<std::string>> child_cols_;
  std::string insert_job_sql_, replace_job_sql_;
};

}  // namespace

MergeSummary merge_databases(const std::vector<std::string>& shards, const std::string& into) {
  for (const auto& s : shards) {
    if (!fs::is_regular_file(s)) throw std::invalid_argument(s + ": no such database");
    if (fs::exists(into) && fs::equivalent(s, into))
      throw std::invalid_argument(fmt::format("{}: a shard cannot be merged into itself", s));
  }
  WriterLock lock(into);
  CampaignStore store(into);
  SQLite::Database& db = store.db();
  Merger merger(db);
  MergeSummary sum;
  for (const auto& s : shards) {
    // An older shard is migrated in place first, as opening it with this rockcut would
    // (the migrations only add); a newer one is refused by the store.
    CampaignStore{s};
    Attached shard(db, s);
    SQLite::Transaction t(db);
    merger.merge_shard(sum);
    t.commit();
    ++sum.shards;
  }
  SQLite::Statement q(db, "SELECT status, COUNT(*) FROM main.jobs GROUP BY status");
  while (q.executeStep()) {
    const std::string st = q.getColumn(0).getString();
    const auto n = static_cast<std::size_t>(q.getColumn(1).getInt64());
    if (st == "done")
      sum.done = n;
    else if (st == "failed")
      sum.failed = n;
    else if (st == "pending")
      sum.pending = n;
    else if (st == "running")
      sum.running = n;
  }
  return sum;
}

}  // namespace rockcut
