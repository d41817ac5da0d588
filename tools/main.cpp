// sectornav: the command line (DESIGN.md, "The sectornav command line").
// Exit status: 0 success, 1 failed run, 2 bad usage or input, 3 an output
// that cannot be written, 130 interrupted (batch; cli/common.hpp). The
// subcommands are the files of tools/commands/, each registering itself
// (cli/command.hpp).

#include <CLI/CLI.hpp>

#include <algorithm>
#include <csignal>
#include <iostream>
#include <map>
#include <stdexcept>

#include "cli/command.hpp"
#include "cli/common.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/arcos/transport.hpp"
#include "sectornav/robot/robot.hpp"

extern "C" void on_signal(int) {
  sectornav::tools::interrupted().store(true);
}

namespace {

// Levenshtein distance, for the nearest subcommand to a mistyped one.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sectornav::tools;
  // SIGINT and SIGTERM stop commands cleanly (a robot is stopped and closed).
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  CLI::App app{"sectornav: a testbed for sonar-based indoor navigation with scannable sectors"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("sectornav ") + program_version());
  app.set_help_all_flag("--help-all", "Help for every subcommand");
  std::map<const CLI::App*, Action> actions;
  for (const Command& c : registered_commands()) {
    CLI::App* sub = app.add_subcommand(c.name, c.summary);
    actions[sub] = c.setup(*sub);
  }

  // A mistyped subcommand is told the nearest one, not "a subcommand is required".
  if (argc > 1 && argv[1][0] != '-') {
    const std::string given = argv[1];
    std::string nearest;
    std::size_t best = std::string::npos;
    for (const CLI::App* s : app.get_subcommands([](CLI::App*) { return true; })) {
      if (s->get_name() == given) {
        best = 0;
        nearest.clear();
        break;
      }
      const std::size_t d = edit_distance(given, s->get_name());
      if (d < best) best = d, nearest = s->get_name();
    }
    if (!nearest.empty()) {
      std::cerr << "sectornav: unknown subcommand '" << given << "'";
      if (best <= 3) std::cerr << "; did you mean '" << nearest << "'?";
      std::cerr << " ('sectornav --help' lists them)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    const std::vector<std::string> command_line(argv, argv + argc);
    for (const auto& [sub, action] : actions)
      if (sub->parsed()) return action(command_line);
  } catch (const sectornav::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "sectornav: " << e.what() << "\n";
    return 2;
  } catch (const IoError& e) {
    std::cerr << "sectornav: " << e.what() << "\n";
    return kExitIo;
  } catch (const sectornav::robot::RobotError& e) {
    std::cerr << "sectornav: robot: " << e.what() << "\n";
    return 1;
  } catch (const sectornav::robot::TransportError& e) {
    std::cerr << "sectornav: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "sectornav: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
