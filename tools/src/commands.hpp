#pragma once
// The subcommands of the sectornav program.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sectornav::tools {

/// Bad usage or input found after parsing (exit status 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SectorsOptions {
  std::string scenario;
  std::optional<double> max_range;
  std::string png, geojson, json;
  bool reference = false;
};
int run_sectors(const SectorsOptions& o);

struct SweepOptions {
  std::string scenario;
  std::vector<double> ranges;
  std::string csv, png, json;
};
int run_sweep(const SweepOptions& o);

struct ScanOptions {
  std::string scenario;
  std::vector<double> pose;  // x, y (scenario unit), heading (deg)
  int steps = 60;            // 0: continuous
  bool no_noise = false;
  std::optional<std::uint64_t> seed;
  std::string json;
};
int run_scan(const ScanOptions& o);

struct DriveOptions {
  std::string scenario;
  double square = 0.0;  // side, scenario unit
  int laps = 1;
  std::string direction = "both";  // cw, ccw or both
  bool no_noise = false;
  std::optional<std::uint64_t> seed;
  std::string json;
};
int run_drive(const DriveOptions& o);

/// Writes text to a file, or to standard output for "-". Throws UsageError.
void write_text(const std::string& path, const std::string& text);

}  // namespace sectornav::tools
