#include "cli/common.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace sectornav::tools {

namespace fs = std::filesystem;

namespace {

// The Python with matplotlib: $SECTORNAV_PYTHON, else the system's.
std::string python() {
  if (const char* p = std::getenv("SECTORNAV_PYTHON")) return p;
  return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

}  // namespace

std::string fixed(double v, int precision) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

void write_text(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text;
    return;
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) throw UsageError(path + ": cannot open for writing");
  out << text;
  if (!out) throw UsageError(path + ": write failed");
}

std::atomic<bool>& interrupted() {
  static std::atomic<bool> flag{false};
  return flag;
}

// Runs a command without a shell; returns its exit status.
int run_command(const std::vector<std::string>& argv) {
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int run_python(const std::string& script, const std::vector<std::string>& args) {
  std::vector<std::string> argv{python(), (fs::path(SECTORNAV_TOOLS_DIR) / script).string()};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_command(argv);
}

// A word for the shell, in single quotes where it needs them.
std::string shell_word(const std::string& w) {
  if (!w.empty() && w.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-./:=,+@%") == std::string::npos)
    return w;
  std::string out = "'";
  for (const char c : w) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string histogram_text(const std::vector<std::size_t>& h) {
  std::string s;
  for (std::size_t k = 0; k < h.size(); ++k)
    s += (k ? " " : "") + std::to_string(k) + ":" + std::to_string(h[k]);
  return s;
}

}  // namespace sectornav::tools
