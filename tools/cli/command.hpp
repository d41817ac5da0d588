#pragma once
// The subcommands of `sectornav`: each file of tools/commands/ declares its
// options and registers itself with a CommandRegistration; main() builds the
// command line from the registry. The option groups that several
// subcommands share are written once here.

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "backends/robots.hpp"

namespace sectornav::tools {

/// What a parsed subcommand does; gets the whole command line (batch
/// records it). Returns the exit status.
using Action = std::function<int(const std::vector<std::string>& argv)>;

struct Command {
  int order = 0;        ///< Place in `sectornav --help`.
  std::string name;     ///< As typed: "eval-localize".
  std::string summary;  ///< One line for --help.
  /// Declares the options on the subcommand and returns its action.
  std::function<Action(CLI::App&)> setup;
};

/// Registers a subcommand; a static object in its file.
struct CommandRegistration {
  explicit CommandRegistration(Command c);
};

/// Every registered subcommand, in `order`.
std::vector<Command> registered_commands();

/// An output file checked when the command line is read, before any work:
/// its folder exists, and its extension is one the writer supports (any, if
/// `extensions` is empty); '-' is standard output where `stdout_ok`.
CLI::Validator output_file(std::vector<std::string> extensions, bool stdout_ok = false);

/// The positional scenario file.
void add_scenario(CLI::App& c, std::string& path);
/// --seed: overrides sim.seed (`what` says what else it seeds).
void add_seed(CLI::App& c, std::optional<std::uint64_t>& seed, const std::string& what);
/// --json FILE ('-': standard output).
void add_json(CLI::App& c, std::string& path, const std::string& what);
/// --no-noise: every random part of the simulation off.
void add_no_noise(CLI::App& c, bool& flag, const std::string& what);
/// --backend, --connect, --subtype, --place-robot.
void add_backend(CLI::App& c, BackendOptions& b);

}  // namespace sectornav::tools
