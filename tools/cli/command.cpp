#include "cli/command.hpp"
#include "backends/robots.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace sectornav::tools {

namespace {

std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}

}  // namespace

CommandRegistration::CommandRegistration(Command c) {
  registry().push_back(std::move(c));
}

std::vector<Command> registered_commands() {
  std::vector<Command> out = registry();
  std::stable_sort(out.begin(), out.end(),
                   [](const Command& a, const Command& b) { return a.order < b.order; });
  return out;
}

// An output file checked when the command line is read, before any work:
// its folder exists, and its extension is one the writer supports (any, if
// `extensions` is empty); '-' is standard output where `stdout_ok`.
CLI::Validator output_file(std::vector<std::string> extensions, bool stdout_ok) {
  std::string desc = "FILE";
  return CLI::Validator(
      [extensions, stdout_ok](std::string& value) -> std::string {
        if (stdout_ok && value == "-") return {};
        const std::filesystem::path p(value);
        if (p.filename().empty()) return "'" + value + "' names a folder, not a file";
        std::error_code ec;
        if (std::filesystem::is_directory(p, ec)) return "'" + value + "' is a folder, not a file";
        const std::filesystem::path dir = p.parent_path();
        if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
          return "cannot write '" + value + "': the folder '" + dir.string() + "' does not exist";
        if (extensions.empty()) return {};
        std::string ext = p.extension().string();
        for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        for (const std::string& e : extensions)
          if (ext == e) return {};
        std::string list;
        for (const std::string& e : extensions) list += (list.empty() ? "" : ", ") + e;
        return "cannot write '" + value + "': the extension must be " + list;
      },
      desc);
}

void add_scenario(CLI::App& c, std::string& path) {
  c.add_option("scenario", path, "Scenario file (YAML)")->required();
}

void add_seed(CLI::App& c, std::optional<std::uint64_t>& seed, const std::string& what) {
  c.add_option("--seed", seed, what);
}

void add_json(CLI::App& c, std::string& path, const std::string& what) {
  c.add_option("--json", path, what)->check(output_file({}, true));
}

void add_no_noise(CLI::App& c, bool& flag, const std::string& what) {
  c.add_flag("--no-noise", flag, what);
}

void add_backend(CLI::App& c, BackendOptions& b) {
  c.add_option("--backend", b.backend, "sim (in-process simulator) or arcos")
      ->capture_default_str();
  c.add_option("--connect", b.connect, "ARCOS robot: tcp:HOST:PORT or serial:DEVICE[:BAUD]");
  c.add_option("--subtype", b.subtype,
               "ARCOS robot subtype, amigo or amigo-sh (default: as the robot reports)");
  c.add_flag("--place-robot", b.place_robot,
             "ARCOS simulator: move the simulated robot to the start (SIM_SET_POSE) first");
}

}  // namespace sectornav::tools
