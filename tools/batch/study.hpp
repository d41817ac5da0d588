#pragma once
// Studies: every scenario x strategy x seed run in worker processes, their
// records and tables, shards and their merge (docs/runs.md).

#include <cstdint>
#include <string>
#include <vector>

namespace sectornav::tools {

struct BatchOptions {
  std::vector<std::string> scenarios;
  int seeds = 10;
  std::uint64_t first_seed = 1;
  int jobs = 1;
  std::string shard;                    // K/M
  std::vector<std::string> strategies;  // empty: each scenario's navigator.strategy
  std::string out;
  int video_every = 0;
  bool video_failures = false;  // a video of every run that did not succeed
  double success_error_m = 3 * 0.0254;
  std::vector<std::string> sets;     // KEY=V1,V2,...: each value its own group (every combination)
  std::string start;                 // "unknown": every run localizes globally first
  std::vector<std::string> command;  // the command line, recorded in DIR/study.json
  std::string resume;                // a study folder: run only its tasks without a record
  // Instead of running: a job script of `shards` shards, each its own folder
  // DIR/shard-K (merge them with `sectornav merge`).
  bool slurm = false;     // DIR/batch.sbatch, a Slurm job array (with `submit`: sbatch it)
  bool parallel = false;  // DIR/batch.parallel, one command line per shard (GNU parallel)
  bool submit = false;
  int shards = 0;
  std::string time_limit = "01:00:00";  // #SBATCH --time
  std::string mem = "2G";               // #SBATCH --mem
  int cpus_per_task = 2;                // #SBATCH --cpus-per-task (and each shard's --jobs)
};
int run_batch(const BatchOptions& o);

struct MergeOptions {
  std::vector<std::string> dirs;  // shard folders of one study
  std::string out;
  bool quiet = false;  // no table on standard output
};
/// Shard folders of one study into one: records in task order, the CSVs
/// recomputed, videos linked; refuses (UsageError) what does not make one study.
int run_merge(const MergeOptions& o);

}  // namespace sectornav::tools
