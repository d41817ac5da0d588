#pragma once
// What every subcommand shares: the errors and exit statuses, the interrupt
// flag, and small helpers for text, files and child processes.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sectornav::tools {

/// Bad usage or input found after parsing (exit status 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// An output that cannot be written (exit status kExitIo).
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Exit statuses (docs/runs.md): 0 every run reached its goal; 1 a run did
/// not (or a robot link failed); 2 bad usage or input; 3 an output could not
/// be written or a batch worker died; 130 interrupted (SIGINT, SIGTERM).
inline constexpr int kExitFailedRun = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitIo = 3;
inline constexpr int kExitInterrupted = 130;

/// "0.1.0 (COMMIT)": the project's version and the git commit it was built
/// from ("-dirty" with uncommitted changes; "no git" outside a clone).
const char* program_version();

/// Runs one of the Python scripts of tools/ ($SECTORNAV_PYTHON, else the
/// system's python3, which has matplotlib); returns its exit status.
int run_python(const std::string& script, const std::vector<std::string>& args);

/// Runs a program (searched in PATH) without a shell; returns its exit
/// status, 127 when it cannot be started, -1 when it was killed by a signal.
int run_command(const std::vector<std::string>& argv);

/// Set by SIGINT and SIGTERM; long-running commands stop cleanly when it is.
std::atomic<bool>& interrupted();

/// A number as short as it reads exactly (%g), for messages.
std::string number_text(double v);
/// "0:12 1:40 ...": a visibility histogram, number:sectors.
std::string histogram_text(const std::vector<std::size_t>& h);
/// A number with `precision` digits after the point, for text meant for people.
std::string fixed(double v, int precision);
/// A word for the shell, in single quotes where it needs them.
std::string shell_word(const std::string& w);

/// Writes text to a file, or to standard output for "-". Throws UsageError.
void write_text(const std::string& path, const std::string& text);

}  // namespace sectornav::tools
