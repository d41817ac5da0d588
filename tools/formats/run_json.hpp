#pragma once
// JSON of roadmaps and run records (metres, radians, seconds), shared by
// `run --json`, `plan --json` and the batch records.
#include <nlohmann/json.hpp>

#include <vector>

#include "scenario/scenario.hpp"
#include "sectornav/nav/navigator.hpp"
#include "sectornav/nav/roadmap.hpp"
#include "sectornav/sim/echo_truth.hpp"

namespace sectornav::tools {

nlohmann::json points_json(const std::vector<Vec2>& points);
nlohmann::json pose_json(const Pose2& p);
/// {"mean": [x, y, heading], "cov": 3x3 row-major, "ellipse": {...}} with the k-sigma ellipse.
nlohmann::json belief_json(const nav::Belief& b, double k);
nlohmann::json roadmap_json(const nav::Roadmap& rm);
/// The whole run: summary, iterations (with readings and localizations), trail.
nlohmann::json run_json(const Scenario& sc, const nav::RunRecord& rec, const nav::Roadmap& rm,
                        const sim::EchoLog* echoes = nullptr);

}  // namespace sectornav::tools
