// `sectornav merge`: shard folders of one study into one (batch/study.hpp).
#include <CLI/CLI.hpp>

#include <memory>

#include "batch/study.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"

namespace sectornav::tools {

namespace {

const CommandRegistration kRegistered{
    {12, "merge", "Shard folders of one study (batch --shard K/M) into one study folder",
     [](CLI::App& c) -> Action {
       auto o = std::make_shared<MergeOptions>();
       c.add_option("dirs", o->dirs, "Shard folders")->required();
       c.add_option("--out", o->out, "Output directory")->required();
       return [o](const std::vector<std::string>&) { return run_merge(*o); };
     }}};

}  // namespace

}  // namespace sectornav::tools
