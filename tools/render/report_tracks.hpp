#pragma once
// The report's overlay of every run of a group on its map: the ways the runs
// took (their records' `track`), successes and failures apart, where each
// ended, start and goal.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace sectornav::tools {

/// PNG bytes of the tracks of `runs` over `sc`'s map (null: no map, the
/// tracks' own extent), `width_px` wide, with a title and a legend.
std::string tracks_png(const Scenario* sc, const std::vector<const nlohmann::json*>& runs,
                       double success_error_m, const std::string& title, int width_px = 570);

}  // namespace sectornav::tools
