#include "backends/global_trial.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include "cli/common.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/core/rng.hpp"
#include "sectornav/core/stats.hpp"
#include "sectornav/nav/global_localizer.hpp"
#include "sectornav/nav/localizer.hpp"
#include "sectornav/nav/mcl.hpp"
#include "sectornav/robot/scan.hpp"
#include "sectornav/sectors/line_of_sight.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::tools {

namespace {
// An exploring drive's step between firings of the transducers: the
// AmigoBot's 8 fire in about 0.3 s, 6 cm at a probe move's 0.2 m/s.
constexpr double kExploreStep_m = 0.06;
}  // namespace

// --true must be where the robot can stand.
void check_truth(const Scenario& sc, const sim::SimRobot& robot, const Pose2& truth) {
  if (!sc.map.in_free_space(truth.position()))
    throw UsageError("--true lies outside the free space of " + sc.source);
  if (robot.world().collides(truth))
    throw UsageError("--true: the robot's footprint there overlaps a wall or an obstacle of " +
                     sc.source);
}

// Global localization of the simulated robot standing at `truth`: a scan,
// then up to max_scans - 1 probe moves and scans until one hypothesis is
// decided. A move is made by placing the robot at the moved pose, with the
// slip a short move has (2 % of the distance, 1 degree); the localizer gets
// the commanded move as odometry.
GlobalTrial localize_globally(sim::SimRobot& robot, const nav::GlobalLocalizer& g, Pose2 truth,
                              int max_scans, Rng& rng, const nav::MotionModelDef& motion) {
  GlobalTrial t;
  robot.place(truth);
  robot::Scan scan = robot::scan(robot);
  auto t0 = std::chrono::steady_clock::now();
  nav::GlobalSearch search(g, motion, std::move(scan));
  t.hypotheses = search.first_proposals();
  while (static_cast<int>(search.scans().size()) < max_scans && !search.decided()) {
    const std::vector<nav::ProbeMove> moves = search.moves();
    t.compute_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // The first move the robot can make (where the best hypothesis is wrong,
    // its move may lead into a wall: the robot's bumper or sonar would stop
    // it; here the next move is taken).
    std::optional<nav::ProbeMove> made;
    Pose2 next;
    for (const nav::ProbeMove& move : moves) {
      const double heading = wrap_angle(truth.heading_rad + move.turn_rad + kDeg * rng.normal());
      const double scale = 1.0 + 0.02 * rng.normal();
      const auto at = [&](double s) {
        return Pose2{truth.x_m + s * scale * std::cos(heading),
                     truth.y_m + s * scale * std::sin(heading), heading};
      };
      if (move.until_echo_m > 0.0) {
        // An exploring drive: on, every transducer firing each step, until
        // one hears an echo that near, or the next step would touch
        // something (the sonar or a bump stops it); the odometry says how
        // far it went.
        double s = 0.0;
        for (; s + kExploreStep_m <= move.forward_m; s += kExploreStep_m) {
          if (robot.world().collides(at(s + 2.0 * kExploreStep_m))) break;
          robot.place(at(s));
          bool heard = false;
          for (std::size_t i = 0; i < robot.description().sonars.size(); ++i) {
            const sim::Echo e = robot.world().fire(static_cast<int>(i));
            const bool counts =
                !move.until_ahead ||
                std::abs(robot.description().sonars[i].heading_rad) <= nav::ProbeMove::kAhead_rad;
            heard = heard || (counts && e.range_m && *e.range_m <= move.until_echo_m);
          }
          if (heard) break;
        }
        if (s < kExploreStep_m) continue;
        next = at(s);
        made = nav::ProbeMove{move.turn_rad, s};
        break;
      }
      const double forward = move.forward_m * scale;
      bool blocked = false;
      for (double s = 0.0; s <= forward && !blocked; s += 0.05)
        blocked = robot.world().collides(
            {truth.x_m + s * std::cos(heading), truth.y_m + s * std::sin(heading), heading});
      if (blocked) continue;
      next = at(move.forward_m);
      made = move;
      break;
    }
    if (!made) break;
    truth = next;
    robot.place(truth);
    scan = robot::scan(robot);
    t0 = std::chrono::steady_clock::now();
    search.moved(nav::OdometryStep{made->turn_rad, made->forward_m, 0.0}, std::move(scan));
  }
  search.settle();
  t.compute_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.truth = truth;
  t.decided = search.decided();
  const std::vector<nav::PoseHypothesis>& h = search.hypotheses();
  if (!h.empty()) {
    t.kind = h.front().kind;
    t.belief = h.front().belief;
  }
  t.scans = search.scans();
  t.steps = search.steps();
  return t;
}

}  // namespace sectornav::tools
