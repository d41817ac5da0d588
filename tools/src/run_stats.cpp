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
  const bool contact = r.contains("collisions_known") && r["collisions_known"].is_number() &&
                       r["collisions_known"].get<int>() > 0;
  collided += contact;
  if (r.contains("final_true_error_m") && r["final_true_error_m"].is_number()) {
    const double e = r["final_true_error_m"].get<double>();
    error_m.push_back(e);
    succeeded += got_there && !contact && e <= success_error_m;
  }
  if (r.contains("localizations") && r["localizations"].is_object())
    localizations.push_back(r["localizations"].value("precise", 0.0) +
                            r["localizations"].value("relaxed", 0.0));
  if (r.contains("sim_time_s") && r["sim_time_s"].is_number())
    sim_s.push_back(r["sim_time_s"].get<double>());
}

}  // namespace sectornav::tools
