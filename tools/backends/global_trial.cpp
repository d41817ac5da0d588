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
  t.scans.push_back(scan);
  auto t0 = std::chrono::steady_clock::now();
  std::vector<nav::PoseHypothesis> h = g.propose(scan);
  t.hypotheses = h.size();
  while (static_cast<int>(t.scans.size()) < max_scans &&
         (h.empty() || !nav::GlobalLocalizer::decided(h))) {
    // Nothing proposed: go where more can be heard and start again.
    const bool lost = h.empty();
    const std::vector<nav::ProbeMove> moves = lost ? g.explore(scan) : g.probes(h, &scan);
    t.compute_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // The first move the robot can make (where the best hypothesis is wrong,
    // its move may lead into a wall: the robot's bumper or sonar would stop
    // it; here the next move is taken).
    std::optional<nav::ProbeMove> made;
    Pose2 next;
    for (const nav::ProbeMove& move : moves) {
      const double heading = wrap_angle(truth.heading_rad + move.turn_rad + kDeg * rng.normal());
      const double forward = move.forward_m * (1.0 + 0.02 * rng.normal());
      bool blocked = false;
      for (double s = 0.0; s <= forward && !blocked; s += 0.05)
        blocked = robot.world().collides(
            {truth.x_m + s * std::cos(heading), truth.y_m + s * std::sin(heading), heading});
      if (blocked) continue;
      next = {truth.x_m + forward * std::cos(heading), truth.y_m + forward * std::sin(heading),
              heading};
      made = move;
      break;
    }
    if (!made) break;
    const nav::ProbeMove move = *made;
    truth = next;
    robot.place(truth);
    scan = robot::scan(robot);
    t.scans.push_back(scan);
    t.steps.push_back(nav::OdometryStep{move.turn_rad, move.forward_m, 0.0});
    t0 = std::chrono::steady_clock::now();
    if (lost) {
      const nav::EarlierScan earlier{t.scans[t.scans.size() - 2], t.steps.back()};
      h = g.propose(scan, &earlier);
    } else {
      h = g.confirm(h, t.steps.back(), motion, scan);
    }
  }
  t.compute_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.truth = truth;
  if (!h.empty()) {
    t.kind = h.front().kind;
    t.belief = h.front().belief;
  }
  return t;
}

}  // namespace sectornav::tools
