#pragma once
// Statistics of groups of run records (one scenario and strategy), shared by
// the batch table and the report.
#include <nlohmann/json.hpp>

#include <vector>

#include "sectornav/core/stats.hpp"

namespace sectornav::tools {

/// The mean; NaN for no values.
double mean(const std::vector<double>& v);

/// What a group of batch records (runs.jsonl lines) adds up to.
struct RunGroup {
  int runs = 0, reached = 0, succeeded = 0, collided = 0;
  std::vector<double> error_m;        ///< True final errors, where known.
  std::vector<double> localizations;  ///< Precise + relaxed per run.
  std::vector<double> sim_s;          ///< Simulated time per run.
  /// Adds one record. A run succeeds when it reached the goal, touched no
  /// known wall and its true final error is at most `success_error_m`.
  void add(const nlohmann::json& record, double success_error_m);
};

}  // namespace sectornav::tools
