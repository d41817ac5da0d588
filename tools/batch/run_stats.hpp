#pragma once
// Statistics of groups of run records (one scenario and strategy), shared by
// the batch table and the report.
#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "scenario/scenario.hpp"
#include "sectornav/core/stats.hpp"

namespace sectornav::tools {

/// The mean; NaN for no values.
double mean(const std::vector<double>& v);

/// The longest contact with an unknown obstacle that a successful run may
/// have (one, at most): a bump that the navigator backs off from.
inline constexpr double kBriefContactS = 1.0;

/// Whether a run record (runs.jsonl line) is a success: it reached the goal,
/// touched no known wall, had at most one contact with an unknown obstacle
/// lasting at most kBriefContactS, and its true final error is at most
/// `success_error_m`. Records without contact fields (hardware) count as
/// without contacts; without a true final error, as no success.
bool run_succeeded(const nlohmann::json& record, double success_error_m);

/// The 95 % Wilson score interval of `successes` in `n` trials, as fractions
/// (Wilson 1927); {NaN, NaN} for n = 0.
std::pair<double, double> wilson_interval(int successes, int n);

/// The two-sided exact McNemar test of paired outcomes: `only_a` pairs where
/// only A succeeded, `only_b` where only B did; the binomial probability of
/// a split at least this uneven if both were equally likely (1 for none).
double mcnemar_exact_p(int only_a, int only_b);

/// The unit to print a study's lengths in: the scenarios' own when every
/// record names the same (`units`), metres otherwise.
LengthUnit study_unit(const std::vector<nlohmann::json>& records);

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
  /// Adds one record; success as run_succeeded() says.
  void add(const nlohmann::json& record, double success_error_m);
};

/// "KEY=VALUE KEY=VALUE" of a record's parameter values (its `set`, written
/// by `batch --set`), keys in alphabetical order; "" for none.
std::string set_label(const nlohmann::json& record);

/// Run records in groups of one scenario, strategy and parameter values.
class GroupedRuns {
 public:
  struct Group {
    std::string scenario, strategy;
    std::string set;        ///< set_label() of its records.
    nlohmann::json values;  ///< Its parameter values: key -> value (null if none).
    RunGroup stats;
  };
  /// Adds a record to its group; returns the group's index in groups().
  std::size_t add(const nlohmann::json& record, double success_error_m);
  /// Every group, in insertion order.
  const std::vector<Group>& groups() const { return groups_; }
  /// Indices into groups() sorted by scenario, then strategy, then the
  /// parameter values in the order their first record came (task order:
  /// the order of the values of --set).
  std::vector<std::size_t> order() const;
  /// The parameter keys of every record, alphabetical.
  std::vector<std::string> set_keys() const;

 private:
  std::vector<Group> groups_;
  std::map<std::tuple<std::string, std::string, std::string>, std::size_t> index_;
  std::map<std::string, std::size_t> set_rank_;  // label -> when first seen
};

}  // namespace sectornav::tools
