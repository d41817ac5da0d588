#include "sectornav/nav/navigator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "sectornav/core/length_text.hpp"
#include "sectornav/core/ray_cast.hpp"
#include "sectornav/nav/global_localizer.hpp"
#include "sectornav/nav/mcl.hpp"
#include "sectornav/robot/description.hpp"
#include "sectornav/robot/motion.hpp"

namespace sectornav::nav {

namespace {

// A point for notes and reasons, in the scenario's unit: "(30.0, 240.0) inch".
std::string point_text(Vec2 p, LengthUnit unit) {
  return format_point(p, unit) + " " + unit_name(unit);
}

// A cycle makes progress when the remaining path to the goal is this much
// shorter than it has ever been.
constexpr double kMinProgress_m = 0.25;
// Drive-scan-localize cycles at the goal before a run gives up on the goal criteria.
constexpr int kGoalAttempts = 5;
// Where the goal's own scans fix it too loosely, the robot steps to a spot
// at most this far from the goal where precise localization is expected,
// straight back from it, and returns.
constexpr double kGoalStepMin_m = 0.3;
constexpr double kGoalStepMax_m = 1.5;
// ...where two independent features lie within this share of the sonar's range.
constexpr double kGoalStepReach = 0.7;
// The path follower stops when a confirmed obstacle lies on the path this far
// ahead, and slows down within this distance of one, to a crawl.
constexpr double kStopAhead_m = 0.45;
constexpr double kSlowWithin_m = 0.6;
constexpr double kCrawl_mps = 0.08;
// On the way, a path that new obstacles block is planned anew up to this many
// times, if the new way is at most this much longer than the rest of the old.
constexpr int kDriveReplans = 8;
constexpr double kDetour_m = 3.0;
// After a stop short of an obstacle, a scan only when the belief's k-sigma
// ellipse has grown past this.
constexpr double kRescanEllipse_m = 0.1;
// Kept clear around every confirmed cell beyond the cell itself (6 cm cost
// the cluttered room a sixth of its runs to the time limit: gaps closed).
constexpr double kObstacleSkirt_m = 0.0;
// With no way to the goal, the robot waits this long at a time (its sonar
// firing, so that the layer forgets what left), at most kWaits times.
constexpr double kWait_s = 5.0;
constexpr int kWaits = 6;
constexpr int kWaitsBeforeContacts = 2;
constexpr int kWaitsMoving = 24;
constexpr std::size_t kMovingCells = 4;
// The local controller goes around an obstacle on the path while the robot
// stays this near the path and gains ground along it at least every
// kSteerPatience_s; with every direction blocked it holds still this long.
constexpr double kMaxOffPath_m = 0.8;
constexpr double kSteerPatience_s = 8.0;
constexpr double kHold_s = 3.0;
constexpr double kMaxTurnAway_rad = 0.5 * std::numbers::pi;
// Held still, the robot backs away from what comes within this distance of its centre.
constexpr double kYield_m = 0.5;
// Something this near the body of a robot that stands may have pushed it:
// the belief is widened by a push's reach (kPush_m, kPush_rad, one sigma).
constexpr double kPushReach_m = 0.1;
// A localization whose pose leaves more than this share of the scan's
// readings unexplained by the map counts toward being lost, like a failed
// one: measured, the lab, office, cluttered room and corridor with boxes
// stay at 0.41 or more where the belief is right, a kidnapped robot's
// localizations against the old belief fall to 0 to 0.27.
constexpr double kLostShare = 0.3;
// A global relocalization within these of the old belief found the robot
// where it believed it was.
constexpr double kSamePose_m = 0.5;
constexpr double kSamePose_rad = 0.5236;
// A pose elsewhere is taken when the map explains this much more of the scan
// there than at the old belief.
constexpr double kBetterShare = 0.15;
// A robot lost on the way is this far (one sigma) from its old belief:
// hypotheses 5 m away, in a look-alike room, cost 11 more (measured on
// the office with people, docs/localization.md).
constexpr double kLostPrior_m = 1.5;
// A belief is doubted when the leaky count of readings that heard past a
// wall facing the beam squarely (by more than kDoubtMargin_m and the
// belief's slack) reaches kDoubt: three such readings in a row, or more
// among agreeing ones.
constexpr double kDoubtMargin_m = 0.1;
constexpr double kDoubtLeak = 0.7;
constexpr double kDoubt = 2.0;
// A beam with a cell of this share of the confirmation's evidence in it is
// not trusted to hear the wall behind.
constexpr double kGhostEvidence = 0.4;
constexpr double kPush_m = 0.12;
constexpr double kPush_rad = 0.3;
// Traffic (where the layer saw something move on): no stop puts the robot's
// body within this of it, and a robot that stands in it backs out of it, up
// to kLeaveTraffic_m back along its trail, before it scans or waits.
constexpr double kTrafficClear_m = 0.35;
constexpr double kLeaveTraffic_m = 1.5;
constexpr double kSubgoalSlide_m = 0.05;
constexpr double kLeaveTraffic_mps = 0.2;
// A lane within this of the path ahead is held for (NavigatorDef::lane_wait_s);
// it is crossed when someone left it this recently, and the crossing is
// not held again for kCross_s.
constexpr double kLaneAhead_m = 0.6;
constexpr double kJustLeft_s = 3.0;
constexpr double kCross_s = 10.0;
// A probe move stops for an echo within this of the robot's front and this
// of its sides.
constexpr double kProbeStop_m = 0.25;
constexpr double kProbeSide_m = 0.05;
// An exploring move of a relocalization shortened to its part clear of the
// walls at the old belief is taken when at least this long.
constexpr double kMinExploreMove_m = 0.3;
// A robot whose odometry stays within this of a place stands there.
constexpr double kStill_m = 0.02;
// The map's walls count in the local controller's histogram this near the
// robot (farther ones the path already keeps clear of), sampled this densely.
constexpr double kWallWindow_m = 0.6;
constexpr double kWallSample_m = 0.04;

// The first wall of the map along the ray from p in direction d: its
// distance, ends and where along it the ray meets it.
struct WallHit {
  double t = std::numeric_limits<double>::infinity();
  Vec2 a, b;
  double u = 0.0;
};
WallHit first_wall(const Map& map, Vec2 p, Vec2 d) {
  WallHit hit;
  for (const Ring& ring : map.rings())
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Vec2 a = ring[i], b = ring[(i + 1) % ring.size()];
      const auto h = ray_segment(p, d, a, b, 1e-12);
      if (h && h->t >= 0.0 && h->u >= 0.0 && h->u <= 1.0 && h->t < hit.t) hit = {h->t, a, b, h->u};
    }
  return hit;
}

// Distance from p along the direction to the first wall of the map.
double ray_to_walls(const Map& map, Vec2 p, double direction_rad) {
  return first_wall(map, p, {std::cos(direction_rad), std::sin(direction_rad)}).t;
}

// The range along a beam's axis to a wall of the map that faces it squarely
// (within half the sonar's largest incidence, at least kSquareEnd_m from the
// wall's ends) — a wall the beam must hear, at that range or nearer (its
// perpendicular foot lies in the cone) — when it lies well inside the
// sonar's range; empty otherwise.
constexpr double kSquareEnd_m = 0.1;
std::optional<double> square_wall_range(const Map& map, const SonarDef& sonar, Vec2 origin,
                                        double axis_rad) {
  const Vec2 d{std::cos(axis_rad), std::sin(axis_rad)};
  const WallHit hit = first_wall(map, origin, d);
  if (!std::isfinite(hit.t) || hit.t < sonar.min_range_m + 0.05 || hit.t > sonar.max_range_m - 0.3)
    return std::nullopt;
  const double len = norm(hit.b - hit.a);
  if (hit.u * len < kSquareEnd_m || (1.0 - hit.u) * len < kSquareEnd_m) return std::nullopt;
  const Vec2 along = (hit.b - hit.a) * (1.0 / len);
  // |sin| of the angle between the beam and the wall is the cosine of the
  // incidence.
  if (std::abs(cross(along, d)) < std::cos(0.5 * sonar.max_incidence_rad)) return std::nullopt;
  return hit.t;
}

ObstacleLayerDef layer_def(const NavigatorDef& def) {
  ObstacleLayerDef d;
  if (!def.avoid_traffic) d.traffic_memory_s = 0.0;
  return d;
}

Belief with_mean(Belief b, const Pose2& p) {
  b.mean = Eigen::Vector3d(p.x_m, p.y_m, p.heading_rad);
  return b;
}

}  // namespace

struct Navigator::DriveOutcome {
  enum class Status { Done, Stalled, Blocked, TimedOut, Interrupted };
  Status status = Status::Done;
  int replans = 0;  ///< Paths planned anew on the way, around new obstacles.
  int steered = 0;  ///< Control cycles the local controller turned away from the path.
  /// Something came close enough to have pushed the robot (a person): its
  /// odometry may not know where it is, so the cycle scans.
  bool close_call = false;
  /// ...and came within kPushReach_m of its body while it held still.
  bool touched = false;
  /// The sonar heard past walls the map has: the belief is off.
  bool doubted = false;
  const char* name() const {
    switch (status) {
      case Status::Done:
        return "done";
      case Status::Stalled:
        return "stalled";
      case Status::Blocked:
        return "blocked";
      case Status::TimedOut:
        return "timed-out";
      case Status::Interrupted:
        return "interrupted";
    }
    return "done";
  }
};

Navigator::Navigator(robot::Robot& robot, const Map& map, const NavigatorSetup& setup,
                     const sectors::SectorMap& sectors, Roadmap& roadmap, NavigatorHooks hooks)
    : robot_(robot),
      map_(map),
      setup_(setup),
      sectors_(sectors),
      roadmap_(roadmap),
      hooks_(std::move(hooks)),
      localizer_(make_localizer(setup.localizer.method, sectors, setup.localizer, MclDef{})),
      layer_(map, sectors.sonar(), layer_def(setup.navigator)),
      vfh_(robot.description().radius_m),
      plan_goal_(roadmap.free_space()
                     .nearest_valid(setup.task.goal, kGoalReach_m)
                     .value_or(setup.task.goal)) {}

Pose2 Navigator::estimate(const Pose2& odometry) const {
  const Pose2 p = robot::compose(ref_belief_, robot::between(ref_odometry_, odometry));
  return {p.x_m, p.y_m, wrap_angle(p.heading_rad)};
}

void Navigator::sample_trail(RunRecord& rec, const robot::Odometry& o) {
  rec.travelled_m += norm(o.pose.position() - last_odometry_.position());
  last_odometry_ = o.pose;
  if (o.t_s - last_trail_t_ < 0.1) return;
  last_trail_t_ = o.t_s;
  TrailPoint tp;
  tp.t_s = o.t_s;
  tp.believed = estimate(o.pose);
  tp.ellipse = with_mean(belief_, tp.believed).ellipse(setup_.localizer.k);
  tp.odometry = o.pose;
  if (hooks_.true_pose) tp.true_pose = hooks_.true_pose();
  rec.trail.push_back(tp);
}

double Navigator::evidence_slack() const {
  // The margin covers the belief's error: twice its position sigma.
  return 2.0 * belief_.ellipse(setup_.localizer.k).semi_major_m / std::max(1.0, setup_.localizer.k);
}

void Navigator::observe(const std::vector<robot::SonarReading>& readings, bool arcs) {
  const auto& mounts = robot_.description().sonars;
  const double slack = evidence_slack();
  for (const robot::SonarReading& r : readings) {
    if (r.sonar < 0 || static_cast<std::size_t>(r.sonar) >= mounts.size()) continue;
    const Pose2 mount =
        robot::compose(estimate(r.odometry), mounts[static_cast<std::size_t>(r.sonar)]);
    if (norm(r.odometry.position() - still_at_) > kStill_m) {
      still_at_ = r.odometry.position();
      still_since_ = r.t_s;
    }
    layer_.add_reading(mount, r.range_m, r.t_s, slack, arcs, still_since_);
    if (arcs) doubt(mount, r.range_m, r.t_s, slack);
  }
}

double Navigator::heard_past_share(const robot::Scan& scan) const {
  return heard_past_share(scan, ref_belief_, ref_odometry_);
}

double Navigator::heard_past_share(const robot::Scan& scan, const Pose2& ref,
                                   const Pose2& ref_odometry) const {
  const auto& mounts = robot_.description().sonars;
  const double slack = evidence_slack();
  int square = 0, past = 0;
  for (const robot::ScanReading& sr : scan.readings) {
    const robot::SonarReading& r = sr.reading;
    if (r.sonar < 0 || static_cast<std::size_t>(r.sonar) >= mounts.size()) continue;
    const Pose2 at = robot::compose(ref, robot::between(ref_odometry, r.odometry));
    const Pose2 mount = robot::compose(at, mounts[static_cast<std::size_t>(r.sonar)]);
    const std::optional<double> wall = square_wall(mount, r.t_s);
    if (!wall) continue;
    ++square;
    past += !r.range_m || *r.range_m > *wall + kDoubtMargin_m + slack;
  }
  return square > 0 ? static_cast<double>(past) / square : 0.0;
}

std::optional<double> Navigator::square_wall(const Pose2& mount, double t_s) const {
  const SonarDef& sonar = sectors_.sonar();
  const std::optional<double> wall =
      square_wall_range(map_, sonar, mount.position(), mount.heading_rad);
  // Not where the layer holds evidence of something in the beam: a box
  // before the wall, its face met at a slant, sends ghosts longer than it.
  if (wall &&
      layer_.evidence_in_cone(mount.position(), mount.heading_rad, sonar.beam_half_angle_rad, *wall,
                              t_s, kGhostEvidence * layer_.def().confirm))
    return std::nullopt;
  return wall;
}

void Navigator::doubt(const Pose2& mount, std::optional<double> range_m, double t_s,
                      double slack_m) {
  // Heard past a wall that faces the beam squarely (or not at all): the
  // belief cannot be where it is (an object the map lacks makes echoes
  // shorter, never longer). A leaky count, so that a dropout does not
  // make a doubt; an echo that agrees halves it.
  const std::optional<double> wall = square_wall(mount, t_s);
  if (!wall) return;
  if (!range_m || *range_m > *wall + kDoubtMargin_m + slack_m)
    doubt_ = kDoubtLeak * doubt_ + 1.0;
  else if (*range_m >= *wall - kDoubtMargin_m - slack_m)
    doubt_ *= 0.5;
}

void Navigator::observe(const robot::Scan& scan) {
  // The readings clear; the regions of constant depth give the evidence.
  std::vector<robot::SonarReading> readings;
  readings.reserve(scan.readings.size());
  for (const robot::ScanReading& r : scan.readings) readings.push_back(r.reading);
  observe(readings, false);
  const Pose2 centre = estimate(scan.start);
  const double slack = evidence_slack();
  const double t = scan.readings.empty() ? robot_.now() : scan.readings.back().reading.t_s;
  for (const MeasuredFeature& f : extract_features(scan))
    layer_.add_region(centre.position(),
                      f.bearing_rad + (centre.heading_rad - scan.start.heading_rad), f.range_m, t,
                      slack);
}

double Navigator::obstacle_radius() const {
  // A disc that covers the cell (its half-diagonal is 0.71 of the side), and
  // a skirt for what the sonar may not hear of an object it has heard.
  return 0.75 * layer_.cell_m() + kObstacleSkirt_m;
}

std::vector<Vec2> Navigator::refresh_blocked() {
  const std::vector<ObstacleCell> cells = layer_.confirmed(robot_.now());
  const double radius = obstacle_radius();
  std::vector<BlockedSpot> spots;
  std::vector<Vec2> centres;
  spots.reserve(cells.size());
  centres.reserve(cells.size());
  for (const ObstacleCell& c : cells) {
    spots.push_back({c.center, radius, robot_.now()});
    centres.push_back(c.center);
  }
  roadmap_.set_blocked(std::move(spots));
  return centres;
}

void Navigator::update_blocked(IterationRecord& it) {
  it.obstacles = refresh_blocked();
  it.obstacle_radius_m = obstacle_radius();
}

bool Navigator::blocked_ahead(const std::vector<Vec2>& path, const std::vector<double>& cum,
                              double from_s, double ahead_m, const std::vector<Vec2>& known) const {
  // The clearance the planner keeps from a confirmed cell: a path that the
  // evidence has made invalid since it was planned.
  const double need = roadmap_.free_space().radius_m() + obstacle_radius() - 0.01;
  const double t = robot_.now();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    if (cum[i + 1] < from_s) continue;
    if (cum[i] > from_s + ahead_m) break;
    // The part of the segment within the window, sampled at a third of a cell.
    const double len = cum[i + 1] - cum[i];
    const double s0 = std::max(from_s, cum[i]), s1 = std::min(from_s + ahead_m, cum[i + 1]);
    const int n = std::max(1, static_cast<int>((s1 - s0) / (layer_.cell_m() / 3.0)));
    for (int k = 0; k <= n; ++k) {
      const double s = s0 + (s1 - s0) * k / n;
      const Vec2 p = path[i] + (path[i + 1] - path[i]) * (len > 0.0 ? (s - cum[i]) / len : 0.0);
      if (layer_.new_confirmed_within(p, t, need, known)) return true;
    }
  }
  return false;
}

Navigator::DriveOutcome Navigator::follow(const std::vector<Vec2>& planned, RunRecord& rec,
                                          const std::vector<Vec2>& planned_known) {
  DriveOutcome out;
  std::vector<Vec2> path = planned;
  std::vector<Vec2> known = planned_known;
  int replans = 0;
  const robot::RobotDescription& d = robot_.description();
  const double vmax = std::min(def_.max_speed_mps, 0.9 * d.max_speed_mps);
  const double wmax = std::min(1.5, 0.9 * d.max_rot_speed_radps);
  const double accel = d.max_accel_mps2 > 0.0 ? 0.5 * d.max_accel_mps2 : 0.3;
  constexpr double kPeriod = 0.02, kDone = 0.01;
  std::vector<double> cum;
  double total = 0.0;
  const auto measure = [&] {
    cum.assign(1, 0.0);
    for (std::size_t i = 1; i < path.size(); ++i)
      cum.push_back(cum.back() + norm(path[i] - path[i - 1]));
    total = cum.back();
  };
  measure();
  const Vec2 end = path.back();
  double deadline = robot_.now() + 3.0 * total / vmax + 15.0;
  std::size_t seg = 0;
  vfh_.reset();
  double held_since = -1.0;     // Since when every direction has been blocked (< 0: not).
  double lane_since = -1.0;     // Since when it holds at a lane's edge (< 0: not).
  double cross_until = -1e300;  // Crossing a lane: no hold before this.
  // The point at arc length s from the current segment on (the end beyond it).
  const auto point_at = [&](double s) {
    for (std::size_t i = seg; i + 1 < path.size(); ++i)
      if (cum[i + 1] >= s) {
        const double len = cum[i + 1] - cum[i];
        return path[i] + (path[i + 1] - path[i]) * (len > 0 ? (s - cum[i]) / len : 1.0);
      }
    return end;
  };
  double best_s = 0.0, progress_t = robot_.now();
  while (true) {
    if (must_stop()) {
      out.status = DriveOutcome::Status::Interrupted;
      break;
    }
    const robot::Odometry o = robot_.odometry();
    tracker_->update(belief_, o.pose);
    sample_trail(rec, o);
    observe(robot_.take_sonar());
    if (o.stalled()) {
      out.status = DriveOutcome::Status::Stalled;
      break;
    }
    if (o.t_s > deadline) {
      out.status = DriveOutcome::Status::TimedOut;
      break;
    }
    const Pose2 pose = estimate(o.pose);
    const Vec2 pos = pose.position();
    const bool traffic = in_traffic(pos);  // the layer does not change within the step
    if (doubt_ >= kDoubt && !traffic) {
      // The sonar hears past walls the map has: something pushed the robot
      // (a person walking into it) and the odometry does not know. Stop
      // before the belief drives it into a wall, and let the cycle scan —
      // out of the lane it was pushed in, where a scan is not walked into.
      doubt_ = 0.0;
      out.status = DriveOutcome::Status::Blocked;
      out.close_call = out.touched = out.doubted = true;
      break;
    }
    // Progress: the nearest point on the path from the current segment on.
    double best = std::numeric_limits<double>::infinity(), s_proj = cum[seg];
    for (std::size_t i = seg; i + 1 < path.size() && i <= seg + 2; ++i) {
      const Vec2 ab = path[i + 1] - path[i];
      const double len = norm(ab);
      const double t = len > 0.0 ? std::clamp(dot(pos - path[i], ab) / (len * len), 0.0, 1.0) : 0.0;
      const double dist = norm(pos - (path[i] + ab * t));
      if (dist < best - 1e-9) {
        best = dist;
        s_proj = cum[i] + t * len;
        if (i > seg && t > 0.0) seg = i;
      }
    }
    if (def_.lane_wait_s > 0.0 && !traffic && o.t_s >= cross_until) {
      // A lane people walk ahead: cross it right after someone has left it
      // (the window before the next one comes is then the longest), or
      // after holding at its edge for lane_wait_s with no one seen leaving.
      // Measured on the office with people: a walker stepping out of a
      // doorway is heard about a second before it reaches the corridor,
      // too late to get out of its way; one seen going back is not coming.
      // (Not holding while something is within kYield_m, for the steering
      // to give way to it, measured the same there and cost the cluttered
      // room a run: docs/navigation.md.)
      std::optional<Vec2> lane;
      for (double a = 0.0; a <= kLaneAhead_m && !lane; a += 0.05) {
        const Vec2 q = point_at(s_proj + a);
        if (in_traffic(q)) lane = q;
      }
      if (!lane) {
        lane_since = -1.0;
      } else {
        const double reach = robot_.description().radius_m + kTrafficClear_m;
        const double left = o.t_s - layer_.last_vacated(*lane, o.t_s, reach);
        if (lane_since < 0.0) lane_since = o.t_s;
        if (left <= kJustLeft_s || o.t_s - lane_since >= def_.lane_wait_s) {
          cross_until = o.t_s + kCross_s;
          lane_since = -1.0;
        } else {
          robot_.command_velocity(0.0, 0.0);
          deadline += kPeriod;  // the hold is not the drive's
          robot_.wait_until(o.t_s + kPeriod);
          continue;
        }
      }
    }
    const double to_end = norm(end - pos);
    const double alpha_end = wrap_angle(bearing(end - pos) - pose.heading_rad);
    if (to_end < kDone || total - s_proj < kDone ||
        (s_proj > 0.5 * total && to_end < 0.06 && std::abs(alpha_end) > 0.5 * std::numbers::pi))
      break;
    // Pure pursuit on the lookahead point.
    const Vec2 look = point_at(s_proj + def_.lookahead_m);
    const double dist_look = std::max(norm(look - pos), 1e-3);
    double direction = bearing(look - pos);
    // The local controller, near what the layer has confirmed: VFH+ steers
    // the way to the lookahead point around it, or finds none.
    std::optional<VfhChoice> steer;
    const bool near_evidence = def_.local_controller && std::isfinite(layer_.nearest_confirmed(
                                                            pos, o.t_s, vfh_.def().window_m));
    if (near_evidence) {
      steer = vfh_.choose(pose, direction,
                          local_obstacles(layer_, map_, pos, o.t_s, vfh_.def().window_m,
                                          kWallWindow_m, kWallSample_m));
      // A way on that turns away from the path by more than a right angle
      // is no way on: the robot would leave the plan behind (a person's
      // trail across a hall closes every forward direction for a while).
      if (steer && std::abs(wrap_angle(steer->direction_rad - direction)) > kMaxTurnAway_rad)
        steer.reset();
      if (!steer) {
        // Hemmed in (a person in front, in a corridor): hold still with the
        // sonar firing for a while, then let the cycle choose anew; what
        // comes nearer than kYield_m is given way to, backwards, while the
        // way behind is free; so is traffic, faster (a person walks there).
        const double nearest = layer_.nearest_confirmed(pos, o.t_s, kYield_m);
        const bool behind_free = !vfh_.blocked()[static_cast<std::size_t>(
            vfh_.sector_of(pose.heading_rad + std::numbers::pi))];
        const bool give_way = std::isfinite(nearest) || traffic;
        robot_.command_velocity(
            give_way && behind_free ? (traffic ? -kLeaveTraffic_mps : -kCrawl_mps) : 0.0, 0.0);
        out.close_call = true;
        out.touched |= layer_.nearest_confirmed(pos, o.t_s, kPushReach_m + d.radius_m) <
                       std::numeric_limits<double>::infinity();
        if (held_since < 0.0) held_since = o.t_s;
        if (o.t_s - held_since > kHold_s) {
          out.status = DriveOutcome::Status::Blocked;
          break;
        }
        robot_.wait_until(o.t_s + kPeriod);
        continue;
      }
      direction = steer->direction_rad;
      if (!steer->target_free) ++out.steered;
    }
    held_since = -1.0;
    // Progress along the path, for the steering's patience.
    if (s_proj > best_s + 0.05) {
      best_s = s_proj;
      progress_t = o.t_s;
    }
    // An obstacle the layer has confirmed on the way ahead has made the path
    // invalid. The local controller goes around it while it has a way on,
    // stays near the path and makes progress; otherwise the path is planned anew from here to the
    // same end, around what the layer now holds, and the drive goes on without stopping; it gives
    // up (and lets the cycle choose anew) when no way is found, the new one is much longer than the
    // rest of this one, or this has happened too often.
    if (blocked_ahead(path, cum, s_proj, kStopAhead_m, known)) {
      const bool steering_on =
          steer && best < kMaxOffPath_m && o.t_s - progress_t < kSteerPatience_s;
      if (!steering_on) {
        std::vector<Vec2> now_known = refresh_blocked();
        const auto around =
            ++replans <= kDriveReplans ? roadmap_.plan_or_grow(pos, end) : std::nullopt;
        if (!around || around->length_m() > (total - s_proj) + kDetour_m) {
          out.status = DriveOutcome::Status::Blocked;
          break;
        }
        path = around->points;
        known = std::move(now_known);
        measure();
        seg = 0;
        best_s = 0.0;
        progress_t = o.t_s;
        deadline = std::max(deadline, o.t_s + 3.0 * total / vmax + 15.0);
        ++out.replans;
        continue;
      }
    }
    const double alpha = wrap_angle(direction - pose.heading_rad);
    double v = 0.0, w = 0.0;
    if (std::abs(alpha) > 0.7) {
      w = std::clamp(2.0 * alpha, -wmax, wmax);
    } else {
      v = std::min(vmax, std::max(0.03, std::sqrt(2.0 * accel * std::max(0.0, to_end - 0.01))));
      // Slower near obstacles the layer has confirmed, and by the polar
      // density in the chosen direction (VFH+'s speed rule) — but not in
      // traffic: a lane people walk is crossed at cruise speed, since
      // crawling across it is what gets the robot walked into.
      if (!traffic) {
        const double near = layer_.nearest_confirmed(pos, o.t_s, kSlowWithin_m);
        if (std::isfinite(near))
          v = std::min(v,
                       std::max(kCrawl_mps, vmax * (near - robot_.description().radius_m) /
                                                (kSlowWithin_m - robot_.description().radius_m)));
        if (steer) v = std::max(std::min(v, kCrawl_mps), v * (1.0 - 0.5 * steer->density));
      }
      v *= std::max(0.2, std::cos(alpha));
      w = std::clamp(2.0 * v * std::sin(alpha) / dist_look, -wmax, wmax);
    }
    robot_.command_velocity(v, w);
    robot_.wait_until(o.t_s + kPeriod);
  }
  const robot::Odometry o = robot::stop_and_settle(robot_);
  tracker_->flush(belief_, o.pose);
  belief_ = with_mean(belief_, estimate(o.pose));
  sample_trail(rec, o);
  return out;
}

bool Navigator::localize_here(IterationRecord& it, RunRecord& rec, bool again_at_goal) {
  robot::ScanDef sd;
  sd.steps = def_.scan_steps;
  sd.progress = hooks_.scan_progress;
  for (int attempt = 0; attempt < 2; ++attempt) {
    it.scan = robot::scan(robot_, sd);
    it.scanned = true;
    tracker_->flush(belief_, it.scan.start);
    belief_ = with_mean(belief_, estimate(it.scan.start));
    it.belief_at_scan = belief_;
    if (hooks_.true_pose) it.true_at_scan = hooks_.true_pose();
    if (!it.scan.complete) it.note += "scan incomplete (" + it.scan.problem + "); ";
    it.localization = localizer_->localize(belief_, it.scan);
    const LocalizationKind kind = it.localization.kind;
    if (kind != LocalizationKind::Failed) {
      (kind == LocalizationKind::Precise ? rec.precise : rec.relaxed)++;
      belief_ = it.localization.belief;
      // Standing at the goal again: the fix before, moved by the odometry
      // (a few centimetres and a scan's turn), is a second independent
      // measurement of where the robot stands. Where a place's features
      // give fixes too loose for the goal's tolerance and ellipse (a goal
      // at the edge of sonar range), each attempt so tightens the belief
      // instead of starting afresh.
      if (again_at_goal && kind == LocalizationKind::Precise &&
          fuse_agreeing(it.belief_at_scan, belief_))
        it.note += "fused with the fix before it at the goal; ";
      it.explained = explained_share(sectors_, belief_.pose(), it.localization.measured,
                                     it.scan.start.heading_rad);
      ref_belief_ = belief_.pose();
      ref_odometry_ = it.scan.start;
      it.heard_past = heard_past_share(it.scan);
      doubt_ = 0.0;  // a new belief, doubted afresh
      // Localized: the scan's readings are placed well enough to tell what
      // the map lacks.
      observe(it.scan);
    } else {
      ++rec.failed;
    }
    tracker_->reset(it.scan.start);
    // A complete scan turned once around, counter-clockwise.
    const double turn = wrap_angle(it.scan.end.heading_rad - it.scan.start.heading_rad) +
                        (it.scan.complete ? 2.0 * std::numbers::pi : 0.0);
    tracker_->turned(belief_, turn, it.scan.end);
    belief_ = with_mean(belief_, estimate(it.scan.end));
    const robot::Odometry o = robot_.odometry();
    sample_trail(rec, o);
    if (kind != LocalizationKind::Failed) return true;
    if (attempt == 0) it.note += "localization failed, rescanning; ";
  }
  return false;
}

void Navigator::probe_move(RunRecord& rec, const ProbeMove& move) {
  robot::MotionDef md;
  md.max_speed_mps = std::min(0.2, def_.max_speed_mps);
  robot::turn_by(robot_, move.turn_rad, md);
  // The move is chosen blind to what the map lacks, and an exploring move
  // blind to the map too: the sonar, firing on the way, stops it short of
  // an echo in the robot's way (its body's width, kProbeStop_m beyond its
  // front), as a bump would; an exploring drive ends at the first echo
  // within its until_echo_m. The odometry says how far it went.
  const robot::RobotDescription& d = robot_.description();
  const double way = move.forward_m >= 0.0 ? 1.0 : -1.0;
  md.halt = [&] {
    bool halt = false;
    for (const robot::SonarReading& r : robot_.take_sonar()) {
      if (!r.range_m || r.sonar < 0 || static_cast<std::size_t>(r.sonar) >= d.sonars.size())
        continue;
      const Pose2& m = d.sonars[static_cast<std::size_t>(r.sonar)];
      // The echo in the robot's frame.
      const Vec2 p =
          m.position() + Vec2{std::cos(m.heading_rad), std::sin(m.heading_rad)} * *r.range_m;
      halt = halt ||
             (p.x * way > 0.0 && std::abs(p.x) < d.radius_m + kProbeStop_m &&
              std::abs(p.y) < d.radius_m + kProbeSide_m) ||
             (*r.range_m <= move.until_echo_m &&
              (!move.until_ahead || std::abs(m.heading_rad) <= ProbeMove::kAhead_rad));
    }
    return halt;
  };
  // What the turn heard is not on the exploring drive's way.
  if (move.until_echo_m > 0.0) robot_.take_sonar();
  robot::drive_straight(robot_, move.forward_m, md);
  robot::stop_and_settle(robot_);
  sample_trail(rec, robot_.odometry());
}

bool Navigator::localize_anywhere(RunRecord& rec, int max_scans, int& scans,
                                  std::size_t& hypotheses, std::vector<robot::Scan>* taken,
                                  bool near_old, bool on_the_way) {
  if (!global_) global_.emplace(sectors_, map_, setup_.localizer);
  const GlobalLocalizer& g = *global_;
  robot::ScanDef sd;
  sd.steps = def_.scan_steps;
  sd.progress = hooks_.scan_progress;
  GlobalSearch search(g, setup_.motion, robot::scan(robot_, sd), on_the_way);
  hypotheses = search.first_proposals();
  scans = 1;
  bool stopped = false;
  while (scans < max_scans && !search.decided()) {
    if (must_stop()) {
      stopped = true;
      break;
    }
    std::vector<ProbeMove> moves = search.moves();
    if (moves.empty()) break;
    // An exploring move is chosen blind (no hypothesis to keep it clear of
    // the walls): on the way, the old belief does — the first move whose
    // clear part there is long enough, that part (measured on an imported
    // office: a 2 m move after a silent scan ran into a room's corner).
    if (search.lost() && on_the_way) {
      const Pose2 here = estimate(robot_.odometry().pose);
      for (const ProbeMove& m : moves) {
        const ProbeMove clear = g.clear_part(here, m);
        if (clear.forward_m >= kMinExploreMove_m) {
          moves.front() = clear;
          break;
        }
      }
    }
    // The best move; a bump ends it early, and the odometry says how far it went.
    probe_move(rec, moves.front());
    robot::Scan scan = robot::scan(robot_, sd);
    const OdometryStep step = odometry_step(search.scans().back().start, scan.start);
    search.moved(step, std::move(scan));
    ++scans;
  }
  if (taken) *taken = search.scans();
  if (stopped || search.hypotheses().empty()) return false;
  search.settle();
  const std::vector<PoseHypothesis>& h = search.hypotheses();
  const robot::Scan& scan = search.scans().back();
  // At a start anywhere, scans that only ever fixed the robot along a wall
  // (poses along every wall of a hall that no second wall's echo tells
  // apart) found no pose: the next round goes on from there.
  if (!on_the_way && !GlobalLocalizer::decided(h) && h.front().kind != LocalizationKind::Precise)
    return false;
  // Lost on the way: the most likely hypothesis with a prior on how far
  // the robot can be from the old belief, carried by the odometry to the
  // last scan (a push or a slip, not a kidnapping: one of the look-alike
  // places the scans cannot tell apart that is near it wins; a kidnapped
  // robot's old belief explains its scans worse by far).
  const std::size_t pick =
      near_old
          ? most_likely_near(
                h,
                robot::compose(ref_belief_, robot::between(ref_odometry_, scan.start)).position(),
                kLostPrior_m)
          : 0;
  // As after a localization at the last scan's start.
  belief_ = h[pick].belief;
  (h[pick].kind == LocalizationKind::Precise ? rec.precise : rec.relaxed)++;
  ref_belief_ = belief_.pose();
  ref_odometry_ = scan.start;
  observe(scan);
  tracker_->reset(scan.start);
  const double turn = wrap_angle(scan.end.heading_rad - scan.start.heading_rad) +
                      (scan.complete ? 2.0 * std::numbers::pi : 0.0);
  tracker_->turned(belief_, turn, scan.end);
  belief_ = with_mean(belief_, estimate(scan.end));
  sample_trail(rec, robot_.odometry());
  return true;
}

Navigator::Relocalized Navigator::relocalize(IterationRecord& it, RunRecord& rec, bool near_old) {
  // Localize from nothing, as at an unknown start.
  ++rec.relocalizations;
  int scans = 0;
  std::size_t hypotheses = 0;
  const Belief old = belief_;
  const Pose2 old_belief = ref_belief_, old_odometry = ref_odometry_;
  std::vector<robot::Scan> taken;
  const bool found =
      localize_anywhere(rec, std::max(3, global_scans_), scans, hypotheses, &taken, near_old, true);
  rec.relocalization_scans += scans;
  const std::string took = " (" + std::to_string(scans) + " scans); ";
  if (!found) {
    it.note += "lost: global localization found no pose" + took;
    return Relocalized::NotFound;
  }
  ++rec.relocalizations_found;
  doubt_ = 0.0;  // the belief is decided afresh, whichever it is
  // The old belief and the new one carried by the odometry to the last
  // scan's start: near each other, the robot was where it believed.
  const robot::Scan& last = taken.back();
  const auto at = [&](const Pose2& ref, const Pose2& ref_odometry, const Pose2& odometry) {
    return robot::compose(ref, robot::between(ref_odometry, odometry));
  };
  const Pose2 was = at(old_belief, old_odometry, last.start);
  if (norm(ref_belief_.position() - was.position()) < kSamePose_m &&
      std::abs(wrap_angle(ref_belief_.heading_rad - was.heading_rad)) < kSamePose_rad) {
    it.note += "global localization agrees with the belief" + took;
    return Relocalized::Same;
  }
  // Elsewhere: taken when the map explains one of the scans clearly better
  // there than at the old belief and none worse (the scan where the robot
  // found itself lost tells most; inside a look-alike room all agree).
  double gain = 0.0, loss = 0.0, share_new = 0.0, share_old = 0.0;
  for (const robot::Scan& scan : taken) {
    const std::vector<MeasuredFeature> measured = extract_features(scan, setup_.localizer.rcd);
    const double n = explained_share(sectors_, at(ref_belief_, ref_odometry_, scan.start), measured,
                                     scan.start.heading_rad);
    const double o = explained_share(sectors_, at(old_belief, old_odometry, scan.start), measured,
                                     scan.start.heading_rad);
    if (n - o > gain) {
      gain = n - o;
      share_new = n;
      share_old = o;
    }
    loss = std::max(loss, o - n);
    // A pose at which a scan hears past walls it hears at the old belief
    // is no better, however much it explains (a box in a doorway makes the
    // true pose explain less; it does not make it hear past a wall).
    loss = std::max(loss, heard_past_share(scan, ref_belief_, ref_odometry_) -
                              heard_past_share(scan, old_belief, old_odometry));
  }
  if (gain < kBetterShare || loss >= kBetterShare) {
    // No better: a look-alike place. The old belief stays, carried to where
    // the robot stands now.
    const Pose2 odometry = robot_.odometry().pose;
    ref_belief_ = at(old_belief, old_odometry, odometry);
    ref_odometry_ = odometry;
    tracker_->reset(odometry);
    belief_ = with_mean(old, estimate(odometry));
    char shares[96];
    std::snprintf(shares, sizeof shares, " (gain %.2f, loss %.2f of the scans explained)", gain,
                  loss);
    it.note +=
        "global localization found a look-alike pose, not taken" + std::string(shares) + took;
    return Relocalized::Kept;
  }
  char shares[96];
  std::snprintf(shares, sizeof shares, " (the map explains %.2f of a scan there, %.2f here)",
                share_new, share_old);
  layer_.clear();
  it.note += std::string("lost") + shares + ": localized globally" + took;
  return Relocalized::Moved;
}

void Navigator::back_off(IterationRecord& it, RunRecord& rec) {
  robot::Odometry before = robot::stop_and_settle(robot_);
  // Backends hold a stall flag for a while after the motors last strained
  // (ARCOS for a SIP cycle or more): wait for it to clear, up to a second.
  for (const double until = robot_.now() + 1.0; before.stalled() && robot_.now() < until;) {
    robot_.wait_until(robot_.now() + 0.02);
    before = robot_.odometry();
  }
  tracker_->flush(belief_, before.pose);
  const Pose2 est = estimate(before.pose);
  const Vec2 heading{std::cos(est.heading_rad), std::sin(est.heading_rad)};
  const double radius = robot_.description().radius_m;
  const Vec2 contact = est.position() + heading * radius;
  // A bump where the map has a wall just ahead (within the uncertainty) is the
  // belief's error, not an unknown obstacle: do not block the way for it,
  // unless it happens again at the same place.
  double ahead = std::numeric_limits<double>::infinity();
  for (int k = -3; k <= 3; ++k)
    ahead = std::min(ahead,
                     ray_to_walls(map_, est.position(), est.heading_rad + k * 0.6 / 3.0) - radius);
  const double slack = belief_.ellipse(setup_.localizer.k).semi_major_m + 0.05;
  const bool again = last_bump_ && norm(*last_bump_ - contact) < def_.blocked_radius_m;
  last_bump_ = contact;
  if (ahead <= slack && !again) {
    it.note += "bumped into a known wall; ";
  } else {
    // The contact is evidence of an obstacle somewhere along the robot's
    // front (a stall does not say where: a box's corner met at a slant is
    // silent to the sonar and may touch the front's side): the cells of an
    // arc of +-60 degrees just outside the body, confirmed at once.
    const double reach = radius + 0.5 * layer_.cell_m();
    for (int k = -3; k <= 3; ++k) {
      const double a = est.heading_rad + k * (std::numbers::pi / 9.0);
      layer_.add_contact(est.position() + Vec2{std::cos(a), std::sin(a)} * reach,
                         0.5 * layer_.cell_m(), robot_.now());
    }
    const Vec2 at = contact + heading * (0.5 * layer_.cell_m());
    blocked_history_.push_back({at, 0.5 * def_.blocked_radius_m, robot_.now()});
    it.note +=
        "marked the front of " + point_text(est.position(), setup_.task.units) + " blocked; ";
  }
  robot::MotionDef md;
  md.max_speed_mps = std::min(0.15, def_.max_speed_mps);
  const robot::MotionResult r = robot::drive_straight(robot_, -def_.backoff_m, md);
  tracker_->flush(belief_, r.end.pose);
  belief_ = with_mean(belief_, estimate(r.end.pose));
  sample_trail(rec, r.end);
  it.note += "stalled, backed off (" + r.describe() + "); ";
}

void Navigator::widen_for_push() {
  belief_.cov(0, 0) += kPush_m * kPush_m;
  belief_.cov(1, 1) += kPush_m * kPush_m;
  belief_.cov(2, 2) += kPush_rad * kPush_rad;
}

bool Navigator::in_traffic(Vec2 p) const {
  return std::isfinite(
      layer_.nearest_traffic(p, robot_.now(), robot_.description().radius_m + kTrafficClear_m));
}

std::optional<Path> Navigator::way_out_of_traffic(const std::vector<Vec2>& way) const {
  // Walked at a few centimetres a step from way.front(), the robot, to the
  // first point out of traffic, within kLeaveTraffic_m. A way that comes
  // nearer a traffic cell than the robot is crosses the lane (the robot
  // has just crossed it, or the lane lies ahead): no way out.
  const double reach = robot_.description().radius_m + kTrafficClear_m, t = robot_.now();
  const double depth = layer_.nearest_traffic(way.front(), t, reach);
  Path out{{way.front()}};
  double along = 0.0;
  for (std::size_t i = 1; i < way.size(); ++i) {
    const double len = norm(way[i] - way[i - 1]);
    const int n = std::max(1, static_cast<int>(std::ceil(len / kSubgoalSlide_m)));
    for (int k = 1; k <= n; ++k) {
      const Vec2 p = way[i - 1] + (way[i] - way[i - 1]) * (static_cast<double>(k) / n);
      along += len / n;
      if (along > kLeaveTraffic_m) return std::nullopt;
      const double d = layer_.nearest_traffic(p, t, reach);
      if (d < depth - kSubgoalSlide_m) return std::nullopt;
      if (!std::isfinite(d)) {
        out.points.push_back(p);
        return out;
      }
    }
    out.points.push_back(way[i]);
  }
  return std::nullopt;
}

void Navigator::leave_traffic(IterationRecord& it, RunRecord& rec) {
  const Vec2 here{belief_.mean.x(), belief_.mean.y()};
  if (!in_traffic(here)) return;
  // Out of it the shorter way that does not cross the lane: back along the
  // trail (where the robot was, so free a moment ago; a jump in the trail,
  // a relocalization that moved the belief, ends it) or on along the path.
  std::vector<Vec2> back{here};
  double behind = 0.0;
  for (auto t = rec.trail.rbegin(); t != rec.trail.rend() && behind <= kLeaveTraffic_m; ++t) {
    const Vec2 p = t->believed.position();
    const double step = norm(p - back.back());
    if (step > 0.3) break;
    if (step < 0.02) continue;
    behind += step;
    back.push_back(p);
  }
  std::vector<Vec2> ahead{here};
  double s = 0.0;
  for (std::size_t i = 1; i < it.path.points.size(); ++i) {
    const double len = norm(it.path.points[i] - it.path.points[i - 1]);
    if (s + len > it.subgoal.along_m) ahead.push_back(it.path.points[i]);
    s += len;
  }
  std::optional<Path> way = way_out_of_traffic(back);
  const std::optional<Path> on = way_out_of_traffic(ahead);
  const bool forward = on && (!way || on->length_m() < way->length_m());
  if (forward) way = on;
  if (!way) {
    it.note += "standing in traffic, no way out of it that does not cross it; ";
    return;
  }
  const DriveOutcome drive = follow(way->points, rec, refresh_blocked());
  it.note += std::string("left traffic ") +
             (forward ? "on along the path (" : "the way it came (") + drive.name() + "); ";
}

bool Navigator::goal_reached() const {
  const double off = norm(Vec2{belief_.mean.x(), belief_.mean.y()} - plan_goal_);
  if (off > def_.goal_tolerance_m) return false;
  if (def_.strategy == NavigatorDef::Strategy::DeadReckoning) return true;
  return belief_.ellipse(setup_.localizer.k).semi_major_m <= def_.goal_ellipse_m;
}

bool Navigator::begin(RunRecord& rec, const robot::Odometry& o0, double start_sigma_m,
                      double start_sigma_rad) {
  ref_odometry_ = o0.pose;
  ref_belief_ = setup_.task.start;
  last_odometry_ = o0.pose;
  belief_ = Belief::at(setup_.task.start, start_sigma_m, start_sigma_rad);
  tracker_.emplace(setup_.motion, o0.pose);
  sample_trail(rec, o0);
  if (global_scans_ <= 0) return true;
  bool lost = false;
  try {
    std::vector<robot::Scan> taken;
    lost = !localize_anywhere(rec, global_scans_, rec.global_scans, rec.global_hypotheses, &taken);
    // Nothing found (a hall wider than twice the sonar's range, a ghost's
    // hypotheses that probe moves only kept telling apart): go where the last
    // scan lets it, and start again, twice at most — within the time limit.
    for (int round = 1; lost && round < kStartAnywhereRounds && !taken.empty() && !must_stop();
         ++round) {
      const std::vector<ProbeMove> moves = global_->explore(taken.back());
      if (moves.empty()) break;
      probe_move(rec, moves.front());
      int scans = 0;
      std::size_t hypotheses = 0;
      taken.clear();
      lost = !localize_anywhere(rec, global_scans_, scans, hypotheses, &taken);
      rec.global_scans += scans;
    }
  } catch (const robot::RobotError& e) {
    rec.reason = std::string("robot link lost: ") + e.what();
    lost = true;
  }
  if (lost && rec.reason.empty()) rec.reason = stop_reason();
  if (lost && rec.reason.empty())
    rec.reason = "global localization: no pose of the map explains the scans";
  return !lost;
}

bool Navigator::must_stop() const {
  return (hooks_.interrupted && hooks_.interrupted()) || robot_.now() - t0_ > def_.max_time_s;
}

std::string Navigator::stop_reason() const {
  if (hooks_.interrupted && hooks_.interrupted()) return "interrupted";
  if (robot_.now() - t0_ > def_.max_time_s) {
    char limit[48];
    std::snprintf(limit, sizeof limit, "%g", def_.max_time_s);
    return std::string("time limit of ") + limit + " s reached";
  }
  return {};
}

std::optional<Path> Navigator::wait_for_way(IterationRecord& it, RunRecord& rec, Vec2& from) {
  // No way around what the layer has confirmed (a person in a doorway, or
  // evidence from a belief that was off): wait with the sonar firing, so
  // that what moved away is cleared and what is not heard again is
  // forgotten, and try again (Nav2's wait-and-clear recovery).
  // While what blocks keeps changing from one wait to the next (cells
  // appear where there were none: people walking), the robot waits up to
  // kWaitsMoving times; a blockage that stays as it is ends the run
  // after kWaits.
  std::optional<Path> path;
  int wait_limit = kWaits;
  bool widened = false;
  leave_traffic(it, rec);
  for (int w = 0; !path && w < wait_limit; ++w) {
    if (must_stop()) break;
    const std::vector<Vec2> before = it.obstacles;
    // In steps counted, not until a time: a backend whose clock stands a
    // hair short of the end must not hold the loop.
    const double t0_wait = robot_.now();
    const int steps = static_cast<int>(std::lround(kWait_s / 0.1));
    for (int k = 1; k <= steps; ++k) {
      robot_.wait_until(t0_wait + 0.1 * k);
      observe(robot_.take_sonar());
    }
    sample_trail(rec, robot_.odometry());
    // In the sonar's reach, what no echo supported while the robot
    // watched has moved on, or was a reading misplaced: forgotten.
    // Contacts are not (what the robot touched may be silent).
    from = {belief_.mean.x(), belief_.mean.y()};
    // From the third wait on, what was touched before the waiting began
    // goes too: it may have been a person, and a bump more is better
    // than giving up on a way that may be free.
    layer_.forget_unsupported(from, layer_.def().max_range_m, t0_wait, robot_.now(),
                              w >= kWaitsBeforeContacts, still_since_);
    if (std::isfinite(layer_.nearest_confirmed(from, robot_.now(),
                                               kPushReach_m + robot_.description().radius_m)) &&
        !widened) {
      widen_for_push();
      widened = true;
      it.note += "something came within reach while waiting: belief widened; ";
    }
    update_blocked(it);
    const auto order = [](Vec2 a, Vec2 b) { return a.y < b.y || (a.y == b.y && a.x < b.x); };
    std::size_t appeared = 0;
    for (const Vec2 c : it.obstacles)
      appeared += !std::binary_search(before.begin(), before.end(), c, order);
    if (appeared >= kMovingCells) wait_limit = kWaitsMoving;
    path = roadmap_.plan_or_grow(from, plan_goal_);
    it.note += path ? "waited for the way to clear; " : "";
  }
  return path;
}

std::optional<Path> Navigator::plan_cycle(IterationRecord& it, RunRecord& rec, Progress& progress,
                                          Vec2& from) {
  const Vec2 goal = plan_goal_;
  update_blocked(it);
  auto path = roadmap_.plan_or_grow(from, progress.recovery.value_or(goal));
  if (!path && progress.recovery) {
    it.note += "no path to the recovery point; ";
    progress.recovery.reset();
    path = roadmap_.plan_or_grow(from, goal);
  }
  if (!path) path = wait_for_way(it, rec, from);
  // No way, where the map has one and what the sonar found closes it:
  // what the robot sees may not be where it believes it is (a look-alike
  // room whose doorway is elsewhere). Once per place, localize globally
  // from here before giving up; a pose found elsewhere is taken.
  if (!path && !it.obstacles.empty() && def_.relocalize_after > 0 &&
      def_.strategy != NavigatorDef::Strategy::DeadReckoning &&
      (!progress.relocalized_for_no_path || norm(from - *progress.relocalized_for_no_path) > 1.0)) {
    progress.relocalized_for_no_path = from;
    it.note += "no path: ";
    if (relocalize(it, rec, false) == Relocalized::Moved) {
      progress.restart();
      from = {belief_.mean.x(), belief_.mean.y()};
      update_blocked(it);
      path = roadmap_.plan_or_grow(from, goal);
    }
  }
  return path;
}

void Navigator::set_subgoal(IterationRecord& it, const Path& path, Progress& progress) const {
  const double total = path.length_m();
  switch (def_.strategy) {
    case NavigatorDef::Strategy::Sectors:
      it.subgoal = choose_subgoal(path, belief_, setup_.motion, setup_.localizer,
                                  roadmap_.free_space(), sectors_, def_.subgoal);
      break;
    case NavigatorDef::Strategy::FixedInterval:
    case NavigatorDef::Strategy::DeadReckoning: {
      const bool whole =
          def_.strategy == NavigatorDef::Strategy::DeadReckoning || total <= def_.interval_m;
      it.subgoal.along_m = whole ? total : def_.interval_m;
      it.subgoal.reason = whole ? SubgoalReason::Goal : SubgoalReason::Interval;
      it.subgoal.path = path_prefix(path.points, it.subgoal.along_m);
      it.subgoal.point = it.subgoal.path.back();
      break;
    }
  }
  // Never stand still: progress is a shorter remaining path to the goal
  // than ever before (a path that leaves and comes back to a subgoal
  // beside the robot makes none). After two cycles without it, the
  // subgoal is pushed on along the path regardless of the ellipse, a
  // little farther each time.
  // No stop in traffic: the subgoal slides on along the path past it.
  if (it.subgoal.reason != SubgoalReason::Goal && in_traffic(it.subgoal.point)) {
    double along = it.subgoal.along_m;
    while (along < total && in_traffic(path_prefix(path.points, along).back()))
      along = std::min(total, along + kSubgoalSlide_m);
    it.subgoal.along_m = along;
    it.subgoal.path = path_prefix(path.points, along);
    it.subgoal.point = it.subgoal.path.back();
    if (along >= total) it.subgoal.reason = SubgoalReason::Goal;
    it.note += "subgoal moved on past traffic; ";
  }
  if (progress.recovery) return;
  if (total < progress.best_remaining - kMinProgress_m) {
    progress.best_remaining = total;
    progress.no_progress = 0;
  } else if (it.subgoal.reason == SubgoalReason::EllipseLimit &&
             it.subgoal.along_m < kMinProgress_m) {
    // The ellipse already stops the robot where it stands, just after a
    // scan: scanning again here cannot shrink it. Push on at once.
    ++progress.no_progress;
    it.subgoal.along_m = std::min(total, it.subgoal.along_m + 2.0 * kMinProgress_m);
    it.subgoal.path = path_prefix(path.points, it.subgoal.along_m);
    it.subgoal.point = it.subgoal.path.back();
    it.note += "ellipse limit at the robot: subgoal pushed on; ";
  } else if (++progress.no_progress >= 2 && it.subgoal.reason != SubgoalReason::Goal) {
    it.subgoal.along_m =
        std::min(total, it.subgoal.along_m + 2.0 * kMinProgress_m * (progress.no_progress - 1));
    it.subgoal.path = path_prefix(path.points, it.subgoal.along_m);
    it.subgoal.point = it.subgoal.path.back();
    it.note += "no progress: subgoal pushed on; ";
  }
  // Pushed on to the path's end: that is the goal (its attempts count, and
  // a fix there is fused with the one before).
  if (it.subgoal.along_m >= total && it.subgoal.reason != SubgoalReason::Goal) {
    it.subgoal.reason = SubgoalReason::Goal;
    it.subgoal.point = path.points.back();
  }
}

void Navigator::after_drive(IterationRecord& it, RunRecord& rec, const DriveOutcome& drive,
                            Progress& progress) {
  if (drive.status == DriveOutcome::Status::Stalled && in_traffic(belief_.pose().position())) {
    // Stalled in a lane people walk: most likely a person walked into the
    // robot and pins it. Backing off blind into the walker's push is what
    // puts the robot against the wall; it holds still (the drive stopped
    // it) and the cycle scans.
    widen_for_push();
    it.note += "stalled in traffic: held still, belief widened; ";
    progress.best_remaining = std::numeric_limits<double>::infinity();
  } else if (drive.status == DriveOutcome::Status::Stalled) {
    back_off(it, rec);
    progress.best_remaining = std::numeric_limits<double>::infinity();  // the way may have changed
  }
  if (drive.status == DriveOutcome::Status::Blocked) {
    it.note += "stopped short of an obstacle; ";
    progress.best_remaining = std::numeric_limits<double>::infinity();
  }
  if (drive.status == DriveOutcome::Status::TimedOut) it.note += "drive timed out; ";
  if (drive.doubted) it.note += "the sonar heard past walls the map has: belief doubted; ";
  if (drive.touched) {
    widen_for_push();
    it.note += "something came within reach while holding: belief widened; ";
  }
  if (progress.recovery && drive.status == DriveOutcome::Status::Done) progress.recovery.reset();
}

std::optional<Vec2> Navigator::recovery_point() const {
  // The nearest roadmap node where precise localization is expected, at
  // least 0.3 m away (and less than 3 m).
  const Vec2 here{belief_.mean.x(), belief_.mean.y()};
  double best = 3.0;
  std::optional<Vec2> out;
  for (const RoadmapNode& n : roadmap_.nodes()) {
    const double dist = norm(n.position - here);
    if (n.sector < 0 || dist < 0.3 || dist >= best) continue;
    if (localizability(sectors_, static_cast<std::uint32_t>(n.sector)) == Localizability::Precise) {
      best = dist;
      out = n.position;
    }
  }
  return out;
}

void Navigator::scan_cycle(IterationRecord& it, RunRecord& rec, const DriveOutcome& drive,
                           Progress& progress) {
  // Stopped short of an obstacle with the belief still tight: plan again
  // at once; a scan here would cost its half minute for little.
  const bool skip_scan = drive.status == DriveOutcome::Status::Blocked && !drive.close_call &&
                         belief_.ellipse(setup_.localizer.k).semi_major_m <= kRescanEllipse_m;
  if (skip_scan) it.note += "no scan (belief still tight); ";
  if (skip_scan || def_.strategy == NavigatorDef::Strategy::DeadReckoning) return;
  leave_traffic(it, rec);
  const bool again_at_goal =
      progress.goal_attempts > 0 && !progress.recovery && it.subgoal.reason == SubgoalReason::Goal;
  const bool localized = localize_here(it, rec, again_at_goal);
  const bool heard_past = localized && it.heard_past > kHeardPastShare;
  const bool unexplained = localized && (it.explained < kLostShare || heard_past);
  if (unexplained)
    it.note += heard_past ? "the scan hears past walls the map has at the localized pose; "
                          : "the map explains little of the scan at the localized pose; ";
  progress.failed_in_row = localized && !unexplained ? 0 : progress.failed_in_row + 1;
  if (progress.failed_in_row > 0 && def_.relocalize_after > 0 &&
      progress.failed_in_row >= def_.relocalize_after) {
    // Lost (kidnapped, or the belief ran off): the scans no longer fit
    // the map near the belief.
    if (relocalize(it, rec, true) != Relocalized::NotFound) {
      progress.failed_in_row = 0;
      progress.restart();
    }
  }
  if (!localized && progress.failed_in_row > 0) {
    // Move where precise localization is expected, and retry there.
    progress.recovery = recovery_point();
    it.note += progress.recovery ? "localization failed: moving to " +
                                       point_text(*progress.recovery, setup_.task.units) + "; "
                                 : "localization failed, no better place nearby; ";
  }
}

std::optional<Vec2> Navigator::precise_spot_near(Vec2 goal) const {
  // Rings 0.1 m apart, every 15 degrees: the nearest spot the robot fits at
  // (with the planner's margin) where two independent features are well
  // within the sonar's range — a sector's features at the edge of the range
  // are what made the goal's fixes loose — with the straight way back to the
  // goal free.
  const FreeSpace& space = roadmap_.free_space();
  const double near_m = kGoalStepReach * sectors_.sonar().max_range_m;
  constexpr int kDirections = 24;
  std::vector<std::uint32_t> near;
  for (double r = kGoalStepMin_m; r <= kGoalStepMax_m + 1e-9; r += 0.1)
    for (int k = 0; k < kDirections; ++k) {
      const double a = 2.0 * std::numbers::pi * k / kDirections;
      const Vec2 p = goal + Vec2{std::cos(a), std::sin(a)} * r;
      if (!space.map().in_free_space(p) || !space.valid(p)) continue;
      const auto sector = sectors_.locate(p);
      if (!sector) continue;
      near.clear();
      for (const std::uint32_t f : sectors_.features_of(*sector))
        if (norm(echo_point(sectors_.features()[f], p) - p) <= near_m) near.push_back(f);
      if (localizability(sectors_, near, setup_.localizer.min_independence) ==
              Localizability::Precise &&
          space.segment_valid(goal, p))
        return p;
    }
  return std::nullopt;
}

bool Navigator::finish_at_goal(RunRecord& rec, Progress& progress) {
  if (goal_reached()) {
    if (setup_.task.goal_heading_rad) {
      const robot::MotionResult r =
          robot::turn_by(robot_, wrap_angle(*setup_.task.goal_heading_rad - belief_.mean.z()));
      tracker_->flush(belief_, r.end.pose);
      belief_ = with_mean(belief_, estimate(r.end.pose));
    }
    rec.reached = true;
    rec.reason = "goal reached";
    return true;
  }
  if (++progress.goal_attempts >= kGoalAttempts) {
    rec.reason = "at the goal, but the belief did not meet the goal tolerance and ellipse in " +
                 std::to_string(kGoalAttempts) + " attempts";
    return true;
  }
  // At the goal, and the scan there fixed it too loosely (a dock at the
  // edge of the sonar's range hears one or two features: a relaxed fix,
  // which a rescan there does not tighten): a precise fix a short, straight
  // way off, and back.
  if (belief_.ellipse(setup_.localizer.k).semi_major_m > def_.goal_ellipse_m &&
      rec.iterations.back().localization.kind != LocalizationKind::Precise)
    if (const std::optional<Vec2> spot = precise_spot_near(plan_goal_)) {
      progress.recovery = spot;
      rec.iterations.back().note += "the goal's fix is too loose: localizing at " +
                                    point_text(*spot, setup_.task.units) + " and back; ";
    }
  return false;
}

RunRecord Navigator::run(double start_sigma_m, double start_sigma_rad) {
  const auto wall0 = std::chrono::steady_clock::now();
  RunRecord rec;
  const robot::Odometry o0 = robot_.odometry();
  t0_ = o0.t_s;
  bool done = !begin(rec, o0, start_sigma_m, start_sigma_rad);
  Progress progress;
  try {
    for (int i = 0; i < def_.max_iterations && !done; ++i) {
      if (std::string stop = stop_reason(); !stop.empty()) {
        rec.reason = std::move(stop);
        break;
      }
      IterationRecord it;
      it.index = i;
      it.t_start_s = robot_.now();
      it.belief_before = belief_;
      if (i == 0 && plan_goal_ != setup_.task.goal)
        it.note += "the goal lies " +
                   format_length(roadmap_.free_space().wall_distance(setup_.task.goal),
                                 setup_.task.units) +
                   " from a wall, nearer than the robot fits: the plans end " +
                   format_length(norm(plan_goal_ - setup_.task.goal), setup_.task.units) +
                   " from it; ";
      Vec2 from{belief_.mean.x(), belief_.mean.y()};
      const std::optional<Path> path = plan_cycle(it, rec, progress, from);
      if (!path) {
        // A wait for a way cut short by the time limit (or Ctrl-C) says so.
        rec.reason = stop_reason();
        if (rec.reason.empty())
          rec.reason = "no path from " + point_text(from, setup_.task.units) + " to the goal " +
                       point_text(setup_.task.goal, setup_.task.units);
        it.t_end_s = robot_.now();
        it.belief_after = belief_;
        rec.iterations.push_back(std::move(it));
        break;
      }
      it.path = *path;
      set_subgoal(it, *path, progress);
      const bool at_final = !progress.recovery && it.subgoal.reason == SubgoalReason::Goal;

      const DriveOutcome drive = follow(it.subgoal.path, rec, it.obstacles);
      it.drive = drive.name();
      if (drive.replans > 0)
        it.note += "planned around new obstacles " + std::to_string(drive.replans) + " time(s); ";
      if (drive.steered > 0)
        it.note += "local controller steered around obstacles for " +
                   std::to_string(drive.steered) + " control cycle(s); ";
      if (drive.status == DriveOutcome::Status::Interrupted) {
        rec.reason = stop_reason();
        rec.iterations.push_back(std::move(it));
        break;
      }
      after_drive(it, rec, drive, progress);
      scan_cycle(it, rec, drive, progress);
      it.belief_after = belief_;
      it.t_end_s = robot_.now();
      if (hooks_.true_pose) it.true_after = hooks_.true_pose();
      if (hooks_.on_iteration) hooks_.on_iteration(it);
      rec.iterations.push_back(std::move(it));
      if (at_final && drive.status == DriveOutcome::Status::Done)
        done = finish_at_goal(rec, progress);
    }
    if (!done && rec.reason.empty())
      rec.reason = "iteration limit of " + std::to_string(def_.max_iterations) + " reached";
  } catch (const robot::RobotError& e) {
    rec.reason = std::string("robot link lost: ") + e.what();
  }
  rec.final_belief = belief_;
  if (hooks_.true_pose) rec.final_true = hooks_.true_pose();
  rec.blocked = blocked_history_;
  rec.readings_unexplained = layer_.unexplained();
  try {
    rec.robot_time_s = robot_.now() - t0_;
  } catch (const robot::RobotError&) {
  }
  rec.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return rec;
}

}  // namespace sectornav::nav
