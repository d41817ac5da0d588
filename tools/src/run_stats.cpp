#include "run_stats.hpp"

#include <algorithm>
#include <cmath>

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

}  // namespace sectornav::tools
