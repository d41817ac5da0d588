#include "sectornav/robot/scan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace sectornav::robot {

ScanReading locate_reading(const RobotDescription& d, const SonarReading& r) {
  ScanReading s;
  s.reading = r;
  const Pose2 mount = compose(r.odometry, d.sonars.at(static_cast<std::size_t>(r.sonar)));
  s.bearing_rad = mount.heading_rad;
  s.origin = mount.position();
  return s;
}

namespace {

void collect(Robot& robot, Scan& out, double since_s, double max_uncertainty_rad) {
  const RobotDescription& d = robot.description();
  for (const SonarReading& r : robot.take_sonar()) {
    if (r.t_s < since_s) continue;
    if (r.heading_uncertainty_rad > max_uncertainty_rad) {
      ++out.dropped_moving;
      continue;
    }
    out.readings.push_back(locate_reading(d, r));
  }
}

// Stops at which some transducer has no reading (its SIP was lost, or the
// robot moved sooner than it could): each reading belongs to the stop whose
// heading it has, within `tolerance`.
int count_unheard(const RobotDescription& d, const Scan& s, const std::vector<double>& stops,
                  double tolerance) {
  std::vector<std::vector<bool>> heard(stops.size(), std::vector<bool>(d.sonars.size(), false));
  for (const ScanReading& r : s.readings) {
    for (std::size_t k = 0; k < stops.size(); ++k) {
      if (std::abs(wrap_angle(r.reading.odometry.heading_rad - stops[k])) < tolerance) {
        heard[k][static_cast<std::size_t>(r.reading.sonar)] = true;
        break;
      }
    }
  }
  return static_cast<int>(std::count_if(heard.begin(), heard.end(), [](const auto& h) {
    return !std::all_of(h.begin(), h.end(), [](bool b) { return b; });
  }));
}

// Turns from stop k to the next and reports progress; a failed turn marks
// the scan incomplete.
MotionResult turn_to_next(Robot& robot, const ScanDef& def, int k, Scan& out) {
  const MotionResult turn = turn_by(robot, 2.0 * std::numbers::pi / def.steps, def.motion);
  if (def.progress) def.progress(k + 1, def.steps);
  if (!turn.ok()) {
    out.complete = false;
    out.problem = "turn " + std::to_string(k + 1) + " of " + std::to_string(def.steps) + " " +
                  turn.describe();
  }
  return turn;
}

// The stops of a stepped scan on a backend whose news comes in update
// cycles, late (ARCOS: a SIP every 100 ms, readings with the SIP after their
// firing, commands acting 50-200 ms after they are sent). A reading fired
// while the robot turned is marked uncertain and dropped; every other one has
// the bearing of the stop where it was fired, whenever it arrives.
//
// The first stop listens until every transducer has been heard (at most
// three dwell times), counting the updates that took: the sonar's cycle in
// update cycles, the `window`. At every later stop the robot keeps still for
// that window after the update that showed it at rest, and the next turn is
// commanded before the window ends by `lead` and by the latency the turns
// have shown so far, so that it acts as the window ends: the latency
// overlaps the listening instead of following it. Starting from rest at the
// robot's maximum acceleration it turns by half the allowed uncertainty in
// `lead` and a tenth of a cycle (an update may come that much late), so the
// window's readings count even if a command acts at once.
// Once a window shows the robot moving (a command acting sooner than any
// before it, a robot not at rest when its odometry said so), every later
// stop listens as the first does. A lost update costs its stop's readings;
// ScanDef::hear_every_stop makes every stop listen as the first does.
class PacedStops {
 public:
  PacedStops(Robot& robot, const ScanDef& def, double dwell)
      : robot_(robot),
        def_(def),
        dwell_(dwell),
        cycle_(robot.update_period_s()),
        lead_(std::max(0.0, std::sqrt(def.max_heading_uncertainty_rad /
                                      robot.description().max_rot_accel_radps2) -
                                0.1 * cycle_)),
        window_(dwell) {}

  void run(Scan& out) {
    const RobotDescription& d = robot_.description();
    const double step = 2.0 * std::numbers::pi / def_.steps;
    std::vector<double> stops;  // odometry heading of each stop
    robot_.take_sonar();
    for (int k = 0; k < def_.steps; ++k) {
      collect(out);  // what arrived during the turn may say the last window failed
      const Odometry rest = robot_.odometry();  // the update that showed the robot at rest
      const double here = rest.pose.heading_rad;
      const bool measure = k == 0 || def_.hear_every_stop || !overlap_;
      const double until =
          measure ? robot_.now() + 3.0 * dwell_ : rest.t_s + window_ - lead_ - credit();
      stops.push_back(here);
      std::vector<bool> heard(d.sonars.size(), false);
      double update_t = rest.t_s;
      int updates = 0;
      while (true) {
        const std::size_t first = out.readings.size();
        collect(out);
        for (std::size_t i = first; i < out.readings.size(); ++i) {
          const SonarReading& r = out.readings[i].reading;
          if (std::abs(wrap_angle(r.odometry.heading_rad - here)) < 0.25 * step)
            heard[static_cast<std::size_t>(r.sonar)] = true;
        }
        const bool all = std::all_of(heard.begin(), heard.end(), [](bool h) { return h; });
        if (all || robot_.now() >= until) {
          if (k == 0) {  // the window, from how long the first stop took
            const int n =
                all || cycle_ <= 0.0 ? updates : static_cast<int>(std::ceil(dwell_ / cycle_));
            window_ = cycle_ > 0.0 ? std::max(1, n) * cycle_ : dwell_;
          }
          // Heard in full: nothing of this stop is left to lose.
          window_end_ = all ? -1e300 : rest.t_s + window_;
          break;
        }
        robot_.wait_for_update(until);
        if (robot_.odometry().t_s != update_t) {
          update_t = robot_.odometry().t_s;
          ++updates;
        }
      }
      const MotionResult turn = turn_to_next(robot_, def_, k, out);
      if (!turn.ok()) return;
      if (!std::isnan(turn.started_s)) {
        latency_ = std::min(latency_, turn.started_s - turn.commanded_s);
        ++samples_;
      }
    }
    // The last turn ended with an update: every reading fired before it,
    // the last stop's too, has arrived.
    collect(out);
    out.stops_unheard = count_unheard(d, out, stops, 0.25 * step);
  }

 private:
  // How much sooner than `lead` before the window's end the next turn may be
  // commanded: the least latency seen, less a margin, once ten turns have
  // shown it (the least of fewer would often be more than the least there is).
  double credit() const {
    constexpr int kSamples = 10;
    constexpr double kMargin = 0.015;
    if (samples_ < kSamples) return 0.0;
    return std::clamp(latency_ - kMargin, 0.0, std::max(0.0, window_ - lead_));
  }

  void collect(Scan& out) {
    const RobotDescription& d = robot_.description();
    for (const SonarReading& r : robot_.take_sonar()) {
      if (r.heading_uncertainty_rad <= def_.max_heading_uncertainty_rad) {
        out.readings.push_back(locate_reading(d, r));
        continue;
      }
      ++out.dropped_moving;
      // Fired in the last update cycle of the previous stop's window, while
      // the robot turned: its command acted sooner than the latency seen
      // before, or the robot had not come to rest when its odometry said so.
      if (std::abs(r.t_s - (window_end_ - 0.5 * cycle_)) < 0.25 * cycle_) overlap_ = false;
    }
  }

  Robot& robot_;
  const ScanDef& def_;
  const double dwell_, cycle_, lead_;
  double window_;
  double window_end_ = -1e300;  // robot time at which the last stop's window ended
  double latency_ = std::numeric_limits<double>::infinity();
  int samples_ = 0;
  bool overlap_ = true;  // false once a window has shown the robot moving
};

void paced_stops(Robot& robot, const ScanDef& def, double dwell, Scan& out) {
  PacedStops(robot, def, dwell).run(out);
}

// The stops of a stepped scan where readings come at once (the in-process
// simulator): settle, listen for one dwell time, turn, as the paper's robot
// did.
void timed_stops(Robot& robot, const ScanDef& def, double dwell, Scan& out) {
  for (int k = 0; k < def.steps; ++k) {
    robot.wait_until(robot.now() + def.settle_s);
    robot.take_sonar();
    const double listen_from = robot.now();
    robot.wait_until(listen_from + dwell);
    collect(robot, out, listen_from, def.max_heading_uncertainty_rad);
    if (!turn_to_next(robot, def, k, out).ok()) return;
  }
}

}  // namespace

Scan scan(Robot& robot, const ScanDef& def) {
  const RobotDescription& d = robot.description();
  constexpr double kTurn = 2.0 * std::numbers::pi;
  Scan result;
  result.start = stop_and_settle(robot, 2.0, def.motion.control_period_s).pose;
  robot.take_sonar();  // readings from before the scan do not belong to it

  if (def.steps <= 0) {
    // Continuous: turn at constant speed until odometry has turned one full
    // turn, keeping every reading on the way.
    const double w = std::min(def.continuous_speed_radps, d.max_rot_speed_radps);
    const double deadline = robot.now() + 3.0 * kTurn / w + 5.0;
    double previous = result.start.heading_rad, turned = 0.0;
    while (turned < kTurn) {
      const Odometry o = robot.odometry();
      turned += wrap_angle(o.pose.heading_rad - previous);
      previous = o.pose.heading_rad;
      if (o.stalled() || robot.now() > deadline) {
        result.complete = false;
        result.problem = o.stalled() ? "stalled while turning" : "timed out while turning";
        break;
      }
      robot.command_velocity(0.0, w);
      robot.wait_until(robot.now() + def.motion.control_period_s);
      collect(robot, result, -1e300, 1e300);
    }
    result.end = stop_and_settle(robot, 2.0, def.motion.control_period_s).pose;
    collect(robot, result, -1e300, 1e300);
    return result;
  }

  const double dwell = def.dwell_s > 0.0       ? def.dwell_s
                       : d.sonar_cycle_s > 0.0 ? d.sonar_cycle_s
                                               : 0.35;
  if (robot.feedback_delay_s() > 0.0)
    paced_stops(robot, def, dwell, result);
  else
    timed_stops(robot, def, dwell, result);
  result.end = robot.odometry().pose;
  return result;
}

}  // namespace sectornav::robot
