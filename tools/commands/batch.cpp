// `sectornav batch`: a study of runs in worker processes (batch/study.hpp).
#include <CLI/CLI.hpp>

#include <memory>

#include "batch/study.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"

namespace sectornav::tools {

namespace {

const CommandRegistration kRegistered{
    {9, "batch", "Every scenario x strategy x seed run in parallel worker processes, with records",
     [](CLI::App& c) -> Action {
       auto o = std::make_shared<BatchOptions>();
       c.add_option("scenarios", o->scenarios, "Scenario files (YAML)");
       c.add_option("--resume", o->resume,
                    "A study folder: run only its tasks without a record (after an interruption "
                    "or a lost node), with the options it was made with");
       c.add_option("--seeds", o->seeds, "Seeds per scenario and strategy")->capture_default_str();
       c.add_option("--first-seed", o->first_seed, "The first seed")->capture_default_str();
       c.add_option("--jobs", o->jobs, "Worker processes")->capture_default_str();
       c.add_option("--shard", o->shard,
                    "K/M: run only the K-th of M slices (job arrays; outputs concatenate)");
       c.add_option("--strategies", o->strategies,
                    "sectors, fixed-interval, dead-reckoning (default: each scenario's)")
           ->delimiter(',');
       c.add_option("--set", o->sets,
                    "KEY=V1,V2,...: a parameter study, every value of the scenario key "
                    "(slip.friction, sonar.max_incidence, world.movers.0.speed) its own group; "
                    "repeat for every combination")
           ->take_all()
           ->expected(1)
           ->allow_extra_args(false);
       c.add_option("--start", o->start,
                    "unknown: every run localizes globally first (as run --start unknown)");
       c.add_option("--out", o->out, "Output directory (required unless --resume)");
       c.add_option("--video-every", o->video_every,
                    "Write a video of every N-th seed of each scenario and strategy (0: none)")
           ->capture_default_str();
       c.add_flag("--video-failures", o->video_failures,
                  "Write a video of every run that did not succeed (run again from its seed)");
       c.add_option("--success-error", o->success_error_m,
                    "A run succeeds within this true final error, metres (default 3 in)");
       c.add_flag(
           "--slurm", o->slurm,
           "Write DIR/batch.sbatch, a Slurm job array of --shards shards, instead of running");
       c.add_flag("--parallel", o->parallel,
                  "Write DIR/batch.parallel, one command line per shard for GNU parallel");
       c.add_flag("--submit", o->submit, "With --slurm: submit the script with sbatch");
       c.add_option("--shards", o->shards, "Shards of --slurm or --parallel");
       c.add_option("--time", o->time_limit, "--slurm: time limit of a shard")
           ->capture_default_str();
       c.add_option("--mem", o->mem, "--slurm: memory of a shard")->capture_default_str();
       c.add_option("--cpus-per-task", o->cpus_per_task,
                    "--slurm, --parallel: CPUs (worker processes) of a shard")
           ->capture_default_str();
       return [o](const std::vector<std::string>& argv) {
         o->command = argv;
         return run_batch(*o);
       };
     }}};

}  // namespace

}  // namespace sectornav::tools
