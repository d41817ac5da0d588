#include "run_stats.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace sectornav::tools {

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}

void RunGroup::add(const nlohmann::json& r, double success_error_m) {
  ++runs;
  const bool got_there = r.value("reached", false);
  reached += got_there;
  auto number = [&](const char* key) {
    return r.contains(key) && r[key].is_number() ? r[key].get<double>() : 0.0;
  };
  const bool contact = number("collisions_known") > 0;
  const double unknown = number("collisions_unknown");
  collided += contact;
  collided_unknown += unknown > 0;
  if (r.contains("contact_known_s") && r["contact_known_s"].is_number())
    contact_known_s.push_back(number("contact_known_s"));
  if (r.contains("contact_unknown_s") && r["contact_unknown_s"].is_number())
    contact_unknown_s.push_back(number("contact_unknown_s"));
  const bool brief = unknown <= 1 && number("contact_unknown_s") <= kBriefContactS;
  if (r.contains("final_true_error_m") && r["final_true_error_m"].is_number()) {
    const double e = r["final_true_error_m"].get<double>();
    error_m.push_back(e);
    succeeded += got_there && !contact && brief && e <= success_error_m;
  }
  if (r.contains("localizations") && r["localizations"].is_object())
    localizations.push_back(r["localizations"].value("precise", 0.0) +
                            r["localizations"].value("relaxed", 0.0));
  if (r.contains("sim_time_s") && r["sim_time_s"].is_number())
    sim_s.push_back(r["sim_time_s"].get<double>());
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
