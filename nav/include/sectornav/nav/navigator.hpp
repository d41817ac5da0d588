#pragma once
/// \file
/// The navigator loop (the paper's Fig. 10) over the Robot interface and its
/// clock: plan on the roadmap from the belief to the goal, choose a
/// localizable subgoal, drive there with a path follower on the odometry
/// belief, stop, scan, localize, update the belief, replan — until the
/// belief is within the goal tolerance with a small enough ellipse.
///
/// Failures end the run with a reason, never a hang: no path (naming start
/// and goal); localization failed (rescan, then move to the nearest roadmap
/// node where precise localization is expected and retry); a stall or bump
/// (back off, mark the spot ahead blocked, replan); the iteration and time
/// limits of NavigatorDef. A RobotError (lost link) ends the run too, after
/// the backend has stopped the robot.
///
/// The navigator never sees the simulator: a backend that knows the true
/// pose may pass it in through NavigatorHooks::true_pose, for the record only.
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sectornav/core/map.hpp"
#include "sectornav/core/units.hpp"
#include "sectornav/nav/belief.hpp"
#include "sectornav/nav/global_localizer.hpp"
#include "sectornav/nav/local_controller.hpp"
#include "sectornav/nav/localizer.hpp"
#include "sectornav/nav/obstacle_layer.hpp"
#include "sectornav/nav/roadmap.hpp"
#include "sectornav/nav/sector_localizer.hpp"
#include "sectornav/nav/subgoal.hpp"
#include "sectornav/robot/robot.hpp"
#include "sectornav/robot/scan.hpp"

namespace sectornav::nav {

/// The navigator loop: the scenario's `navigator` section. SI units.
struct NavigatorDef {
  enum class Strategy { Sectors, FixedInterval, DeadReckoning };
  Strategy strategy = Strategy::Sectors;  ///< Where the robot stops to localize.
  double interval_m = 1.0;                ///< FixedInterval: path length between localizations.
  SubgoalDef subgoal;                     ///< Where subgoals go (`max_subgoal_distance`).
  double goal_tolerance_m = 0.03;         ///< Believed position this close to the goal...
  double goal_ellipse_m = 0.15;           ///< ...with a semi-major axis at most this: done.
  double max_speed_mps = 0.3;             ///< Cruise speed of the path follower.
  double lookahead_m = 0.25;              ///< Pure-pursuit lookahead.
  int max_iterations = 40;                ///< Cycles before giving up.
  double max_time_s = 1200.0;             ///< Robot-clock time before giving up.
  int scan_steps = 60;                    ///< Stops of a scan; 0: continuous.
  double backoff_m = 0.15;                ///< Backed off after a stall.
  double blocked_radius_m = 0.3;          ///< A bump's spot in the record: twice its radius.
  bool local_controller = true;  ///< VFH+ around obstacle evidence (false: pure pursuit only).
  /// Keep out of traffic, where the obstacle layer saw something move on (a
  /// lane people walk): no stop there, and a robot standing in it backs out
  /// before it scans or waits (false: the layer keeps no traffic).
  bool avoid_traffic = true;
  /// A lane people walk (traffic) on the path ahead is crossed right after
  /// someone has left it — the obstacle layer vacated a cell of it within
  /// the last 3 s, when the window before the next one comes is the
  /// longest — or after holding at its edge this long with no one seen
  /// leaving; 0 crosses at once. Measured on the office with people
  /// (docs/navigation.md).
  double lane_wait_s = 15.0;
  /// Failed (or unexplained) cycles in a row before global relocalization (0: never).
  int relocalize_after = 1;
};
const char* strategy_name(NavigatorDef::Strategy s);
/// Parses a strategy name ("sectors", "fixed-interval", "dead-reckoning").
std::optional<NavigatorDef::Strategy> parse_strategy(std::string_view text);

/// The task: where the robot starts and where it must go. SI units.
struct NavigationTask {
  Pose2 start;
  Vec2 goal;
  std::optional<double> goal_heading_rad;
  LengthUnit units = LengthUnit::Metre;  ///< Lengths in notes and messages.
};

/// Everything a Navigator is made from besides the robot, the sectors and
/// the roadmap: the task and the definitions of the parts it drives.
struct NavigatorSetup {
  NavigationTask task;
  NavigatorDef navigator;
  MotionModelDef motion;
  LocalizerDef localizer;
};

/// One sample of the robot's trail (about every 0.1 s of the robot's clock).
struct TrailPoint {
  double t_s = 0.0;
  Pose2 believed;                  ///< The belief's mean.
  Ellipse ellipse;                 ///< Its k-sigma ellipse.
  Pose2 odometry;                  ///< The raw odometry pose.
  std::optional<Pose2> true_pose;  ///< When the backend knows it.
};

/// One plan-drive-scan-localize cycle.
struct IterationRecord {
  int index = 0;
  double t_start_s = 0.0, t_end_s = 0.0;
  Belief belief_before;  ///< At the start of the cycle.
  Path path;             ///< Planned from the belief to the goal.
  Subgoal subgoal;
  /// How the drive ended: done, stalled, blocked, timed-out (its own time
  /// allowance), interrupted (Ctrl-C, or the run's time limit reached).
  std::string drive;
  /// The obstacle layer's confirmed cells when the cycle planned (belief
  /// frame), each a disc of `obstacle_radius_m`.
  std::vector<Vec2> obstacles;
  double obstacle_radius_m = 0.0;
  bool scanned = false;
  robot::Scan scan;           ///< The scan at the subgoal (when scanned).
  Belief belief_at_scan;      ///< Prior of the localization (at the scan's start).
  Localization localization;  ///< Its result (kind Failed when not scanned).
  /// The share of the scan's readings the map explains at the localized
  /// pose (explained_share); 1 when not localized.
  double explained = 1.0;
  /// The share of the scan's readings that hear past a wall the map has
  /// squarely in their beam at the localized pose (heard_past_share); 0 when
  /// not localized.
  double heard_past = 0.0;
  Belief belief_after;                ///< At the end of the cycle.
  std::optional<Pose2> true_at_scan;  ///< True pose at the scan's start, when known.
  std::optional<Pose2> true_after;    ///< True pose at the cycle's end, when known.
  std::string note;                   ///< What else happened (rescan, blocked spot, ...).
};

/// The whole run.
struct RunRecord {
  bool reached = false;
  std::string reason;  ///< Why the run ended, in words.
  std::vector<IterationRecord> iterations;
  std::vector<TrailPoint> trail;
  /// Spots marked blocked during the run, with when they were forgotten.
  std::vector<BlockedSpot> blocked;
  Belief final_belief;
  std::optional<Pose2> final_true;
  double travelled_m = 0.0;                  ///< Path length driven, by odometry.
  int precise = 0, relaxed = 0, failed = 0;  ///< Localizations by kind.
  long readings_unexplained = 0;             ///< Echoes the map could not explain.
  double robot_time_s = 0.0;                 ///< Robot-clock time of the run.
  double wall_time_s = 0.0;
  /// A start anywhere (Navigator::start_anywhere): the scans global
  /// localization took before the run went on, and the hypotheses of its
  /// first scan; 0 when the start was given.
  int global_scans = 0;
  std::size_t global_hypotheses = 0;
  /// Lost on the way (navigator.relocalize_after failed cycles in a row: a
  /// kidnapped robot): the global localizations tried, those that found a
  /// pose, and the scans they took.
  int relocalizations = 0;
  int relocalizations_found = 0;
  int relocalization_scans = 0;
};

/// What a backend may add: the true pose, an interrupt flag.
struct NavigatorHooks {
  std::function<std::optional<Pose2>()> true_pose;  ///< Empty or returns nullopt on hardware.
  std::function<void(int, int)> scan_progress;      ///< After each stop of a scan (k, n).
  std::function<bool()> interrupted;                ///< When it returns true, the run stops.
  /// Called after every iteration (progress output).
  std::function<void(const IterationRecord&)> on_iteration;
};

class Navigator {
 public:
  /// Everything must outlive the navigator. The roadmap is shared by every
  /// query of the run; spots found blocked are added to it.
  Navigator(robot::Robot& robot, const Map& map, const NavigatorSetup& setup,
            const sectors::SectorMap& sectors, Roadmap& roadmap, NavigatorHooks hooks = {});

  /// Runs from the robot's current odometry pose taken as the scenario's
  /// start (the belief: the start with `start_sigma_m` / `start_sigma_rad`).
  RunRecord run(double start_sigma_m = 0.01, double start_sigma_rad = 0.01);
  /// The next run() does not take the scenario's start: the robot stands
  /// somewhere in free space, and global localization (GlobalLocalizer:
  /// proposals from a scan, probe moves and scans, up to `max_scans`) finds
  /// it before the run goes on as usual; a run whose scans explain no pose
  /// in kStartAnywhereRounds rounds ends there.
  void start_anywhere(int max_scans = kStartAnywhereScans) { global_scans_ = max_scans; }
  /// Scans at most of a start anywhere (run --start unknown): more than the
  /// three a one-off localization gets (eval-localize --global), since a
  /// run that sets off from a look-alike place of a symmetric floor is lost
  /// for good; the scans stop as soon as one hypothesis is decided.
  static constexpr int kStartAnywhereScans = 6;
  /// A start anywhere that finds no pose in kStartAnywhereScans scans moves
  /// on (explore(): away from the nearest echo, far where nothing was heard)
  /// and tries again, this many rounds in all.
  static constexpr int kStartAnywhereRounds = 3;
  /// A localization counts toward being lost (as a failed one, and as one
  /// whose pose the map explains little of) when more than this share of
  /// the scan's readings that have a wall of the map squarely in their beam
  /// hear past it, or hear nothing there (IterationRecord::heard_past).
  /// Measured: a robot a person pushed, or a kidnapped one, localized
  /// against its old belief mostly scores 0.4 to 1; a right belief in the
  /// cluttered room scored up to 0.35 (ghosts off box faces met at a slant
  /// before the layer knew the boxes), and 0.25 cost that room two runs of
  /// 100.
  static constexpr double kHeardPastShare = 0.4;
  /// A goal nearer a wall than the roadmap's disc may stand is planned to
  /// the nearest point where it fits within this of it (the 3 in a run's
  /// success asks), and the goal's tolerance is judged there.
  static constexpr double kGoalReach_m = 3 * 0.0254;

 private:
  struct DriveOutcome;
  /// What the navigate-scan-localize loop carries from one cycle to the next.
  struct Progress {
    std::optional<Vec2> recovery;  ///< A place to localize at after a failure.
    int no_progress = 0;           ///< Cycles since the remaining path last got shorter.
    double best_remaining = std::numeric_limits<double>::infinity();
    int goal_attempts = 0;  ///< Cycles that ended at the goal without meeting the criteria.
    int failed_in_row = 0;  ///< Cycles in a row whose localization failed.
    std::optional<Vec2> relocalized_for_no_path;  ///< Where that was last tried.
    /// After a relocalization: what was measured against the old belief goes.
    void restart() {
      recovery.reset();
      best_remaining = std::numeric_limits<double>::infinity();
      no_progress = 0;
    }
  };
  /// The run's start: the belief at the scenario's start, or global
  /// localization (start_anywhere()); false when the run cannot go on.
  bool begin(RunRecord& rec, const robot::Odometry& o0, double start_sigma_m,
             double start_sigma_rad);
  /// The run must stop now: interrupted, or past `navigator.max_time` of
  /// the robot's clock since it began. Checked at every control step of a
  /// drive and a lane hold, before each wait for a way and each
  /// confirming scan of a global localization; a scan under way is finished.
  bool must_stop() const;
  /// Why the run must stop now (interrupted, out of time), or empty.
  std::string stop_reason() const;
  /// A path from `from` (updated when the robot waits or relocalizes) to the
  /// goal, or to the recovery point; none when the way stays closed.
  std::optional<Path> plan_cycle(IterationRecord& it, RunRecord& rec, Progress& progress,
                                 Vec2& from);
  /// Waits with the sonar firing for a way to the goal to open.
  std::optional<Path> wait_for_way(IterationRecord& it, RunRecord& rec, Vec2& from);
  /// The cycle's subgoal on `path` by the strategy, pushed on when the
  /// robot makes no progress.
  void set_subgoal(IterationRecord& it, const Path& path, Progress& progress) const;
  /// What a drive's end calls for: back off a stall, widen for a push.
  void after_drive(IterationRecord& it, RunRecord& rec, const DriveOutcome& drive,
                   Progress& progress);
  /// The scan and localization that end a cycle, relocalization when lost.
  void scan_cycle(IterationRecord& it, RunRecord& rec, const DriveOutcome& drive,
                  Progress& progress);
  /// Where to retry a failed localization: the nearest roadmap node of a
  /// precise sector, 0.3 to 3 m away.
  std::optional<Vec2> recovery_point() const;
  /// Where to step off a goal whose own fixes are too loose: the nearest
  /// valid spot 0.3 to 1.5 m from it where two independent features of its
  /// sector lie within 0.7 of the sonar's range, in a straight free line.
  std::optional<Vec2> precise_spot_near(Vec2 goal) const;
  /// At the goal after a drive: true when the run ends there.
  bool finish_at_goal(RunRecord& rec, Progress& progress);
  Pose2 estimate(const Pose2& odometry) const;
  /// Drives along `path`; `known` are the obstacle cells the plan knew of.
  DriveOutcome follow(const std::vector<Vec2>& path, RunRecord& rec,
                      const std::vector<Vec2>& known);
  void sample_trail(RunRecord& rec, const robot::Odometry& o);
  /// Scans (twice if the first localization fails) and localizes from the
  /// belief. `again_at_goal`: the robot stands at the goal after a cycle
  /// that ended there; a precise fix is fused with the belief before it.
  bool localize_here(IterationRecord& it, RunRecord& rec, bool again_at_goal);
  /// A probe or exploring move of global localization: the turn, then the
  /// drive, at most 0.2 m/s; a bump or an echo in the robot's way within
  /// 0.25 m of its front ends it early (the odometry says how far).
  void probe_move(RunRecord& rec, const ProbeMove& move);
  /// Global localization (start_anywhere(), or lost on the way) with up to
  /// `max_scans` scans; false when no pose is found. Counts its scans and
  /// its first scan's hypotheses. `near_old` (lost on the way): the
  /// hypotheses are ranked with a prior on the distance from the old belief.
  /// `on_the_way` (a relocalization): the old belief keeps the exploring
  /// moves after scans that proposed nothing clear of the map's walls.
  bool localize_anywhere(RunRecord& rec, int max_scans, int& scans, std::size_t& hypotheses,
                         std::vector<robot::Scan>* taken = nullptr, bool near_old = false,
                         bool on_the_way = false);
  /// What a global relocalization came to.
  enum class Relocalized { NotFound, Same, Kept, Moved };
  /// Lost: global localization from where the robot stands. A pose found
  /// near the old belief (0.5 m, 30 degrees) replaces it (Same); one
  /// elsewhere that explains one of its scans better than the old belief
  /// does (explained_share higher by 0.15) and none worse replaces it and
  /// clears the obstacle
  /// layer, whose evidence was placed in the old frame (Moved); one that
  /// does not is not taken (Kept: a look-alike place). Notes and counts in
  /// the records. `near_old`: as localize_anywhere's (the scans stopped
  /// fitting the map; not when the belief's room is what is in doubt).
  Relocalized relocalize(IterationRecord& it, RunRecord& rec, bool near_old);
  void back_off(IterationRecord& it, RunRecord& rec);
  bool goal_reached() const;
  /// Something came within reach of the standing robot and may have pushed
  /// it (a person walking on): the belief grows by a push's reach.
  void widen_for_push();
  /// True when `p` (belief frame) lies in traffic: the robot's body there
  /// would stand within a margin of where the layer saw something move on
  /// (ObstacleLayerDef::traffic_memory_s) — a lane people walk.
  bool in_traffic(Vec2 p) const;
  /// Counts a driving reading from `mount` (belief frame) that hears past
  /// a wall the map has squarely in its beam (or hears nothing there)
  /// toward doubting the belief; one that agrees with the wall lowers it.
  void doubt(const Pose2& mount, std::optional<double> range_m, double t_s, double slack_m);
  /// The range of a wall of the map squarely in the beam from `mount`
  /// (belief frame) that the beam must hear — none where the obstacle
  /// layer holds evidence of something before it at `t_s`.
  std::optional<double> square_wall(const Pose2& mount, double t_s) const;
  /// The share of a scan's readings, placed by the belief, that hear past
  /// a wall facing their beam squarely (or hear nothing there), of those
  /// that have one: near 0 where the belief is right.
  double heard_past_share(const robot::Scan& scan) const;
  /// The same with the scan placed by the belief `ref` at the odometry
  /// pose `ref_odometry`.
  double heard_past_share(const robot::Scan& scan, const Pose2& ref,
                          const Pose2& ref_odometry) const;
  /// Standing in traffic: drives out of it the shorter way that does not
  /// cross it — back the way it came (its trail) or on along the
  /// iteration's path — at most 1.5 m; does nothing elsewhere.
  void leave_traffic(IterationRecord& it, RunRecord& rec);
  /// The part of `way` (a polyline from the robot) up to its first point
  /// out of traffic, within 1.5 m; none when it comes nearer a traffic cell
  /// than the robot stands (it crosses the lane) or stays in traffic.
  std::optional<Path> way_out_of_traffic(const std::vector<Vec2>& way) const;
  /// How much nearer than the map an echo must be to be unexplained, beyond
  /// the layer's margin: twice the belief's position sigma.
  double evidence_slack() const;
  /// Readings into the obstacle layer, in the belief frame.
  void observe(const std::vector<robot::SonarReading>& readings, bool arcs = true);
  void observe(const robot::Scan& scan);
  /// The radius of the disc blocked about each confirmed cell.
  double obstacle_radius() const;
  /// The layer's confirmed cells as the roadmap's blocked spots; returns
  /// their centres (in the layer's order).
  std::vector<Vec2> refresh_blocked();
  /// refresh_blocked(), recorded in the iteration.
  void update_blocked(IterationRecord& it);
  /// True when an obstacle confirmed since the plan (not in `known`, sorted)
  /// lies on `path` within `ahead_m` of the arc length `from_s`, nearer than
  /// the planner keeps: the evidence has made the path invalid.
  bool blocked_ahead(const std::vector<Vec2>& path, const std::vector<double>& cum, double from_s,
                     double ahead_m, const std::vector<Vec2>& known) const;

  robot::Robot& robot_;
  const Map& map_;
  NavigatorSetup setup_;
  const sectors::SectorMap& sectors_;
  Roadmap& roadmap_;
  NavigatorHooks hooks_;
  std::unique_ptr<Localizer> localizer_;  ///< The tracking method, by name.
  int global_scans_ = 0;  // start_anywhere(): scans at most; 0: the scenario's start
  const NavigatorDef& def_ = setup_.navigator;

  Belief belief_;       ///< World-frame belief, propagated in segments.
  Pose2 ref_belief_;    ///< Belief mean at the reference...
  Pose2 ref_odometry_;  ///< ...and the odometry pose then.
  std::optional<MotionTracker> tracker_;
  Pose2 last_odometry_;
  double last_trail_t_ = -1e300;
  std::optional<Vec2> last_bump_;               ///< Estimated contact point of the last stall.
  std::vector<BlockedSpot> blocked_history_;    ///< Every bump's spot, for the record.
  ObstacleLayer layer_;                         ///< What the sonar says the map lacks.
  Vec2 still_at_;                               ///< Where the robot has stood (odometry)...
  double still_since_ = ObstacleLayer::kNever;  ///< ...since then, for the layer's traffic.
  VfhPlus vfh_;                                 ///< The local controller.
  /// Where the plans end: the goal, or where the robot fits nearest it
  /// within the goal's tolerance (a goal nearer a wall than the robot's
  /// radius and the roadmap's margin).
  Vec2 plan_goal_;
  double t0_ = 0.0;     ///< The robot's clock when the run began.
  double doubt_ = 0.0;  ///< Leaky count of readings that heard past a wall facing them squarely.
  /// Built at the first global localization (its tables and distance field
  /// cost milliseconds on a large map), then kept for every relocalization.
  std::optional<GlobalLocalizer> global_;
};

}  // namespace sectornav::nav
