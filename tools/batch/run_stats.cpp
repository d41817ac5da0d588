#include "batch/run_stats.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace sectornav::tools {

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}

namespace {
double number(const nlohmann::json& r, const char* key) {
  return r.contains(key) && r[key].is_number() ? r[key].get<double>() : 0.0;
}
}  // namespace

bool run_succeeded(const nlohmann::json& r, double success_error_m) {
  const bool brief =
      number(r, "collisions_unknown") <= 1 && number(r, "contact_unknown_s") <= kBriefContactS;
  return r.value("reached", false) && number(r, "collisions_known") == 0 && brief &&
         r.contains("final_true_error_m") && r["final_true_error_m"].is_number() &&
         r["final_true_error_m"].get<double>() <= success_error_m;
}

void RunGroup::add(const nlohmann::json& r, double success_error_m) {
  ++runs;
  reached += r.value("reached", false);
  const double unknown = number(r, "collisions_unknown");
  collided += number(r, "collisions_known") > 0;
  collided_unknown += unknown > 0;
  if (r.contains("contact_known_s") && r["contact_known_s"].is_number())
    contact_known_s.push_back(number(r, "contact_known_s"));
  if (r.contains("contact_unknown_s") && r["contact_unknown_s"].is_number())
    contact_unknown_s.push_back(number(r, "contact_unknown_s"));
  if (r.contains("final_true_error_m") && r["final_true_error_m"].is_number())
    error_m.push_back(r["final_true_error_m"].get<double>());
  succeeded += run_succeeded(r, success_error_m);
  if (r.contains("localizations") && r["localizations"].is_object())
    localizations.push_back(r["localizations"].value("precise", 0.0) +
                            r["localizations"].value("relaxed", 0.0));
  if (r.contains("sim_time_s") && r["sim_time_s"].is_number())
    sim_s.push_back(r["sim_time_s"].get<double>());
}

std::pair<double, double> wilson_interval(int successes, int n) {
  if (n <= 0) return {std::nan(""), std::nan("")};
  constexpr double z = 1.959963984540054;  // the normal's 97.5 % quantile
  const double p = static_cast<double>(successes) / n, z2n = z * z / n;
  const double centre = (p + z2n / 2) / (1 + z2n);
  const double half = z / (1 + z2n) * std::sqrt(p * (1 - p) / n + z2n / (4.0 * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double mcnemar_exact_p(int only_a, int only_b) {
  const int n = only_a + only_b, k = std::min(only_a, only_b);
  if (n == 0) return 1.0;
  // 2 * P(X <= k) for X ~ Binomial(n, 1/2), in logs for large n.
  double tail = 0.0;
  for (int i = 0; i <= k; ++i)
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) -
                     n * std::log(2.0));
  return std::min(1.0, 2.0 * tail);
}

LengthUnit study_unit(const std::vector<nlohmann::json>& records) {
  std::set<std::string> names;
  for (const nlohmann::json& r : records)
    names.insert(r.contains("units") && r["units"].is_string() ? r["units"].get<std::string>()
                                                               : "m");
  if (names.size() != 1) return LengthUnit::Metre;
  return parse_length_unit(*names.begin()).value_or(LengthUnit::Metre);
}

std::string set_label(const nlohmann::json& record) {
  std::string label;
  if (!record.contains("set") || !record["set"].is_object()) return label;
  for (const auto& [key, value] : record["set"].items())
    label += (label.empty() ? "" : " ") + key + "=" +
             (value.is_string() ? value.get<std::string>() : value.dump());
  return label;
}

std::size_t GroupedRuns::add(const nlohmann::json& r, double success_error_m) {
  const std::string set = set_label(r);
  set_rank_.emplace(set, set_rank_.size());
  const auto key =
      std::make_tuple(r.value("scenario", std::string()), r.value("strategy", std::string()), set);
  auto [it, fresh] = index_.emplace(key, groups_.size());
  if (fresh) {
    Group g;
    g.scenario = std::get<0>(key);
    g.strategy = std::get<1>(key);
    g.set = set;
    g.values = r.contains("set") ? r["set"] : nlohmann::json();
    groups_.push_back(std::move(g));
  }
  groups_[it->second].stats.add(r, success_error_m);
  return it->second;
}

std::vector<std::size_t> GroupedRuns::order() const {
  std::vector<std::size_t> out(groups_.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = i;
  std::sort(out.begin(), out.end(), [&](std::size_t a, std::size_t b) {
    const Group &x = groups_[a], &y = groups_[b];
    return std::tie(x.scenario, x.strategy, set_rank_.at(x.set)) <
           std::tie(y.scenario, y.strategy, set_rank_.at(y.set));
  });
  return out;
}

std::vector<std::string> GroupedRuns::set_keys() const {
  std::set<std::string> keys;
  for (const Group& g : groups_)
    if (g.values.is_object())
      for (const auto& [k, v] : g.values.items()) keys.insert(k);
  return {keys.begin(), keys.end()};
}

}  // namespace sectornav::tools
