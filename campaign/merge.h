// Merging campaign databases: the shard databases of a sharded run (`rockcut run
// --shard I/N`, one per Slurm array task) into the campaign's database. Idempotent: a
// second merge of the same shards changes nothing.
//
// Rules, per shard (one transaction each, the shard ATTACHed to the target):
//   * campaigns by name: a new one is added; an existing one takes the shard's study
//     and design (its campaign_jobs) only when the shard registered it later.
//   * jobs by job_id: a missing job is added as the shard has it; a shard's 'done' row
//     replaces a pending, running or failed one, with its results, provenance and
//     files; a shard's 'failed' row replaces a pending or running one (or an older
//     failure). A 'done' row of the target is never replaced.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace rockcut {

struct MergeSummary {
  std::size_t shards = 0;
  std::size_t campaigns_added = 0, campaigns_updated = 0;
  std::size_t jobs_added = 0;      // new in the target
  std::size_t jobs_replaced = 0;   // the target's row replaced by the shard's
  std::size_t jobs_kept = 0;       // the target's row kept (the shard's is not newer news)
  std::size_t results_copied = 0;  // done jobs whose results were copied
  std::size_t links_changed = 0;   // campaign_jobs rows added, replaced or removed
  // What the target holds after the merge, over all its campaigns.
  std::size_t done = 0, failed = 0, pending = 0, running = 0;
  bool changed() const {
    return campaigns_added + campaigns_updated + jobs_added + jobs_replaced + links_changed > 0;
  }
};

// Merges each shard into `into` (created if missing) under its writer lock. Throws
// std::invalid_argument for a missing shard, a shard that is the target, or a shard
// of another schema version.
MergeSummary merge_databases(const std::vector<std::string>& shards, const std::string& into);

}  // namespace rockcut
