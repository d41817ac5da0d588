// `sectornav report`: the HTML report of a study (batch/report.hpp).
#include <CLI/CLI.hpp>

#include <memory>

#include "batch/report.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"

namespace sectornav::tools {

namespace {

const CommandRegistration kRegistered{
    {13, "report", "A self-contained HTML page of a batch: summary, success, errors, videos",
     [](CLI::App& c) -> Action {
       auto o = std::make_shared<ReportOptions>();
       c.add_option("dir", o->dir, "Batch output directory (with runs.jsonl)")->required();
       c.add_option("more", o->more_dirs,
                    "More shard folders: DIR and these are the shards of one study, merged");
       c.add_option("--out", o->out, "HTML file to write")
           ->check(output_file({".html", ".htm"}))
           ->capture_default_str();
       c.add_option("--success-error", o->success_error_m,
                    "A run succeeds within this true final error, metres (default 3 in)");
       return [o](const std::vector<std::string>&) { return run_report(*o); };
     }}};

}  // namespace

}  // namespace sectornav::tools
