#pragma once
// Global localization of the simulated robot from where it stands, as
// `localize --global` and `eval-localize --global` do it: a scan, then probe
// moves and scans until one hypothesis is decided.

#include "scenario/scenario.hpp"
#include "sectornav/core/rng.hpp"
#include "sectornav/nav/global_localizer.hpp"
#include "sectornav/robot/scan.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::tools {

// --true must be where the robot can stand.
void check_truth(const Scenario& sc, const sim::SimRobot& robot, const Pose2& truth);

// What global localization came to after its scans.
struct GlobalTrial {
  nav::LocalizationKind kind = nav::LocalizationKind::Failed;
  nav::Belief belief;
  Pose2 truth;                           // where the robot ended (the estimate is of this pose)
  std::size_t hypotheses = 0;            // after the first scan
  bool decided = false;                  // one hypothesis was decided (else the scans ran out)
  double compute_s = 0.0;                // proposals, confirmations and move choices
  std::vector<robot::Scan> scans;        // as taken, for other methods on the same trial
  std::vector<nav::OdometryStep> steps;  // the odometry between them
};

// Global localization of the simulated robot standing at `truth`: a scan,
// then up to max_scans - 1 probe moves and scans until one hypothesis is
// decided. A move is made by placing the robot at the moved pose, with the
// slip a short move has (2 % of the distance, 1 degree); the localizer gets
// the commanded move as odometry.
GlobalTrial localize_globally(sim::SimRobot& robot, const nav::GlobalLocalizer& g, Pose2 truth,
                              int max_scans, Rng& rng, const nav::MotionModelDef& motion);

}  // namespace sectornav::tools
