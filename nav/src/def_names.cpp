// The names of the definitions' choices, as scenario files and records spell
// them (kept apart from the planner and the navigator so that the scenario
// loader needs none of their code).
#include <string_view>

#include "sectornav/nav/localizer.hpp"
#include "sectornav/nav/navigator.hpp"
#include "sectornav/nav/roadmap.hpp"

namespace sectornav::nav {

const char* sampler_name(PlannerDef::Sampler s) {
  switch (s) {
    case PlannerDef::Sampler::MedialAxis:
      return "medial-axis";
    case PlannerDef::Sampler::Uniform:
      return "uniform";
    case PlannerDef::Sampler::MaxClearance:
      return "max-clearance";
  }
  return "medial-axis";
}

const char* strategy_name(NavigatorDef::Strategy s) {
  switch (s) {
    case NavigatorDef::Strategy::Sectors:
      return "sectors";
    case NavigatorDef::Strategy::FixedInterval:
      return "fixed-interval";
    case NavigatorDef::Strategy::DeadReckoning:
      return "dead-reckoning";
  }
  return "sectors";
}

std::optional<NavigatorDef::Strategy> parse_strategy(std::string_view t) {
  if (t == "sectors") return NavigatorDef::Strategy::Sectors;
  if (t == "fixed-interval") return NavigatorDef::Strategy::FixedInterval;
  if (t == "dead-reckoning") return NavigatorDef::Strategy::DeadReckoning;
  return std::nullopt;
}

const std::vector<std::string>& localizer_names() {
  static const std::vector<std::string> names{"sectors", "ekf", "mcl", "mcl-raycast", "mcl-field"};
  return names;
}

}  // namespace sectornav::nav
