#pragma once
// Statistics of groups of run records (one scenario and strategy), shared by
// the batch table and the report.
#include <nlohmann/json.hpp>

#include <vector>

#include "sectornav/core/stats.hpp"

namespace sectornav::tools {

/// The mean; NaN for no values.
double mean(const std::vector<double>& v);

/// The longest contact with an unknown obstacle that a successful run may
/// have (one, at most): a bump that the navigator backs off from.
inline constexpr double kBriefContactS = 1.0;

/// What a group of batch records (runs.jsonl lines) adds up to.
struct RunGroup {
  int runs = 0, reached = 0, succeeded = 0;
  int collided = 0;  ///< Runs with a contact with a known wall.
  int collided_unknown =
      0;  ///< Runs with a contact with an unknown obstacle (movers' own excluded).
  std::vector<double> contact_known_s, contact_unknown_s;  ///< Time touching, per run.
  std::vector<double> error_m;                             ///< True final errors, where known.
  std::vector<double> localizations;                       ///< Precise + relaxed per run.
  std::vector<double> sim_s;                               ///< Simulated time per run.
  /// Adds one record. A run succeeds when it reached the goal, touched no
  /// known wall, had at most one contact with an unknown obstacle lasting at
  /// most kBriefContactS, and its true final error is at most
  /// `success_error_m`. Records without contact fields (hardware) count as
  /// without contacts.
  void add(const nlohmann::json& record, double success_error_m);
};

}  // namespace sectornav::tools
