#pragma once
/// \file
/// Global localization: the robot knows only that it is somewhere in free
/// space (a start anywhere, a kidnapped robot).
///
/// 1. Proposals. Each of the scan's strongest regions of constant depth is
///    taken for the echo of each wall, which gives the heading (a wall is
///    heard along its normal, or off it where an end of the wall cuts the
///    directions in which it echoes: the heading at which the region is
///    centred at each proposed position) and a line of positions; each
///    other region, taken for the echo of a wall that some sector sees
///    together with the first, not parallel to it (and heard along its
///    normal) or of a concave corner, fixes the position. Poses in
///    free space whose echo points lie on their features are kept, one per
///    5 cm and 2 degrees.
/// 2. Pre-scores. A proposal is scored by how well the map explains every
///    region: the echo point of each region (range along its bearing) should
///    lie on a wall; the distance, capped, summed over the regions.
/// 3. Hypotheses. The best proposals are screened by how far the scan is
///    from what the map predicts there (below), the best of those refined by
///    the sector localizer (from a tight prior at the proposal), merged, and
///    ranked by the same measure at the refined pose: the features of the
///    sector that holds the pose (those scannable there) against the
///    regions — each region costs its squared normalised distance (8 cm,
///    0.15 rad) to the nearest predicted echo, 9 if none is near (an unknown
///    obstacle, a ghost), each feature that no region explains 6 (a dropout).
///    A larger building screens and refines more proposals (a
///    share of them, within bounds): it holds more look-alike poses.
/// 4. Confirmation. After a short move, every hypothesis is moved by the
///    odometry and localized again from the new scan; those whose path meets
///    a wall (the robot moved freely) or whose localization fails go, and
///    each keeps the sum of its scans' costs; a second or third scan that
///    they leave undecided and explain poorly proposes afresh as well,
///    weighed by the scans before it. The move is chosen among a few
///    turns and short drives, free of walls (with a clearance growing along
///    the path) for all but the unlikely hypotheses, else for the best, so that
///    the likely survivors would hear the next scan as differently as
///    possible (each pair weighed by the product of their likelihoods).
/// 5. A scan that proposes nothing (a single wall or corner in range, or
///    none): explore() moves away from the nearest echo — a scan that heard
///    nothing at all, on until the sonar hears something near ahead — and the
///    next scan proposes afresh; the scan that proposed nothing still
///    weighs its poses (EarlierScan): a pose whose way back leads where that
///    scan would have heard walls is unlikely.

#include <memory>
#include <vector>

#include "sectornav/core/map.hpp"
#include "sectornav/nav/likelihood_field.hpp"
#include "sectornav/nav/sector_localizer.hpp"

namespace sectornav::nav {

namespace detail {
struct WallViews;
}

struct GlobalLocalizerDef {
  int anchors = 4;  ///< Regions taken for a wall's echo to propose poses.
  /// Proposals screened by the scan-to-sector mismatch: the best by the
  /// distance of their echo points to the walls, screen_share of them, at
  /// least `screen` and at most `screen_max`. A larger building holds more
  /// look-alike poses as good by that distance as the true one (on a 5 cm
  /// and 2 degree grid, the proposal nearest the truth is up to 2.5 cm and 1
  /// degree off): measured on AMROffice (docs/localization.md), the true
  /// pose ranked up to 12 000th of 14 000 there, within the first 61 on the
  /// lab.
  int screen = 800;
  double screen_share = 0.2;
  int screen_max = 3000;
  /// Best screened proposals refined by the sector localizer, but those
  /// within merge_m and merge_rad of one refined before: refine_share of
  /// the proposals, at least `refine`, at most `refine_max`.
  int refine = 16;
  double refine_share = 0.007;
  int refine_max = 40;
  int keep = 16;  ///< Hypotheses kept after a scan.
  /// A confirming scan fixes this many of the best hypotheses once more with
  /// the localizer's expected regions (LocalizerDef::expected_regions).
  int polish = 2;
  double bearing_tol_rad = 0.3;  ///< A wall is heard within this of its normal.
  /// A corner heard with a wall proposes the pose its range and bearing
  /// give, from the heading the wall's normal gives, only where the wall's
  /// echo from there is as far as heard: within pair_range_tol_m plus
  /// pair_range_tol_per_m per metre of the corner's range (its bearing's
  /// noise moves the pose sideways). Measured (docs/localization.md): the
  /// corner pairs made most proposals on the scanned buildings (columbia's
  /// proposals took 38 ms a scan, 10 ms without them); 90 % of those
  /// within 0.1 m and 0.05 rad of the truth lay within 0.084 m.
  double pair_range_tol_m = 0.1;
  double pair_range_tol_per_m = 0.1;
  double score_cap_m = 0.15;  ///< Proposals: a region no wall explains costs this much.
  double merge_m = 0.15;      ///< Hypotheses closer than this (and merge_rad) are one.
  double merge_rad = 0.1;
  /// settle() moves the best pose by at most these. Measured trial by
  /// trial (docs/localization.md): with 0.15 m, two of AMROffice's 600
  /// trials were taken beyond 3 in; with 0.04 m, none.
  double settle_m = 0.04;
  double settle_rad = 0.2;
  /// A probe move's path keeps clearance_m + clearance_per_m * s from the
  /// walls at s metres along it: the AmigoBot's 0.18 m radius and 2 cm where
  /// it stands, and room for the heading's error on the way (a scan's turn
  /// slips by several degrees that the odometry does not see).
  double clearance_m = 0.2;
  double clearance_per_m = 0.12;
  /// From a pose nearer a wall than that clearance (the robot stands there),
  /// the path needs only the clearance where it starts plus leave_per_m * s:
  /// a move that leaves the wall at 30 degrees or more (sin 30 = 0.5) is
  /// clear, one along it is not.
  double leave_per_m = 0.5;
  /// Probe moves: a move that takes hypotheses holding more than this share
  /// of the likelihood (each exp(-(cost - best) / 2)) into a wall comes after
  /// every move that does not. Measured on the lab and the office floor
  /// (docs/localization.md): 0.05, 0.1 and 0.2 alike within the scatter;
  /// requiring a move free for every hypothesis within 20 of the best cost
  /// instead (as before), one at 6 above the best (e^-3 of its likelihood)
  /// held back the move that told three look-alike rooms apart.
  double blocked_share = 0.1;
  /// The refinement's LocalizerDef::cut_region_share: a wall's region
  /// narrower than this share of a whole wall's gets the corner's bearing
  /// noise. Measured (docs/localization.md): 0.7, 0.85 and 0.95 against none
  /// on the lab, the office floor and AMROffice, every wall's region so
  /// worse; in tracking the same share made a box the map lacks in a
  /// corridor look like traffic to the obstacle layer, so tracking keeps 0.
  double cut_region_share = 0.85;
  /// Probe moves: two hypotheses whose scans after a move would differ by
  /// this much cost are told apart by it with weight 1 - 1/e (a dropout
  /// costs 6, a region no feature explains 9). Measured on the lab and the
  /// office floor (docs/localization.md): 6, 12 and 20 alike within the
  /// scatter of 1 500 trials.
  double telling_cost = 12.0;
  /// Probe moves: a move that ends the best hypothesis in a sector where a
  /// scan is expected to localize precisely (localizability(), two
  /// independent constraints) gains this much of the moves' value, against
  /// 100 for telling every pair apart: the search decides only on a precise
  /// best, and a move that tells the hypotheses apart but ends where one
  /// wall is heard leaves them undecided, or ends the search on a relaxed
  /// fix a few degrees off. Measured (docs/localization.md, "The probe
  /// moves end where a scan fixes the pose"): 20, 50 and 200 alike on
  /// AMROffice within a trial of 600; 0 turns it off.
  double precise_end_value = 50.0;
  /// A second scan that leaves the survivors undecided, the best of them
  /// explaining it worse than `weak_fit` (the mismatch of one region that
  /// no feature explains), also proposes afresh (confirm() with `before`):
  /// the first scan's proposals may all have missed the truth (a short
  /// wall's region cut, a feature masked), and the second scan, weighed by
  /// the first carried back by the move, can still find it. Measured
  /// (docs/localization.md, "A second scan proposes afresh"): with every
  /// undecided second scan proposing, AMROffice gained 0.2 points more but
  /// the office floor's computation was only 8.3 times less than
  /// likelihood-field MCL's; with 15, 0.5-1.5 points less (seeds 1, 2).
  bool propose_again = true;
  double weak_fit = 9.0;  ///< See propose_again.
  /// GlobalSearch: the scans up to this one (the first is 1) propose
  /// afresh where propose_again says so, each weighed by all the scans
  /// before it carried back move by move (2: the second scan only).
  int propose_again_until = 3;
  /// A scan that heard nothing at all (no echo within the sonar's range in
  /// a whole turn) is followed by a move this much shorter than the range:
  /// every wall whose normal from the robot meets it within the range would
  /// have echoed, so only a wall's end can stand nearer; the clearance and
  /// the robot's stopping distance.
  double explore_margin_m = 0.5;
  /// After a silent scan the exploring drive goes on, its sonar firing,
  /// until an echo this near is heard ahead (ProbeMove::until_ahead; up to
  /// `explore_reach_m`): a hall wider than twice the range is crossed to
  /// where its walls are heard, instead of spending scans in its silent
  /// middle, and what stands beside the way (a box the map lacks) does not
  /// end it there. Measured on AMROffice, whose hall holds five such boxes
  /// (docs/localization.md): 90.0 % with any transducer's echo ending it,
  /// 91.1 % ahead only.
  double explore_stop_m = 0.8;
  double explore_reach_m = 10.0;
};

/// One pose the robot may be at, with its evidence.
struct PoseHypothesis {
  Belief belief;
  LocalizationKind kind = LocalizationKind::Failed;
  double cost = 0.0;  ///< Sum over the scans of the scan-to-sector mismatch.
  int scans = 0;      ///< Scans it survived.
};

/// A scan that proposed nothing and the odometry's move from its start to
/// the next scan's start.
struct EarlierScan {
  robot::Scan scan;
  OdometryStep step;
  /// True: it weighs every proposal, before the screening (after a scan that
  /// proposed nothing, where one wall heard proposes poses along every
  /// wall, alike by the pre-score). False: only the screened ones (a second
  /// scan's own proposals beside the survivors, where weighing all of
  /// columbia's proposals took the mean time per scan to 155 ms).
  bool weigh_all = true;
  /// The scan before `scan`, with the odometry's step from it to `scan`,
  /// and so on (the latest first): a pose carried back past `scan` pays
  /// each earlier scan's mismatch as well (the first's weigh_all says which
  /// poses are weighed). Each must outlive this one.
  const EarlierScan* before = nullptr;
};

/// A short move of a confirmation: turn, then drive straight.
struct ProbeMove {
  double turn_rad = 0.0;
  double forward_m = 0.0;  ///< The drive; with `until_echo_m`, its longest.
  /// Above 0: an exploring drive that ends where any transducer, firing on
  /// the way, hears an echo this near (or where the way is blocked): the
  /// odometry says how far it went.
  double until_echo_m = 0.0;
  /// With until_echo_m: only the transducers that face within kAhead_rad
  /// of the way count (a wall followed beside the robot does not end it).
  bool until_ahead = false;
  static constexpr double kAhead_rad = 0.87;  // 50 degrees
};

class GlobalLocalizer {
 public:
  /// `sectors` and `map` must outlive the localizer.
  GlobalLocalizer(const sectors::SectorMap& sectors, const Map& map, LocalizerDef local = {},
                  GlobalLocalizerDef def = {});

  /// Hypotheses from one scan, best first (the scan's bearings are taken
  /// relative to its start's odometry heading). With `earlier` (a scan that
  /// proposed nothing, and the odometry's move from it to this scan) every
  /// pose is weighed by it as well, before the screening: carried back by
  /// the move, a pose whose way back meets a wall goes, and the rest add the
  /// earlier scan's mismatch there (a pose in a hall whose earlier scan
  /// heard nothing pays nothing; a look-alike from where that scan would have
  /// heard walls pays for each) and count it among their scans. Along one
  /// wall heard, the poses are as many as the walls are long; the earlier
  /// scan is what tells which of them the robot came from.
  std::vector<PoseHypothesis> propose(const robot::Scan& scan,
                                      const EarlierScan* earlier = nullptr) const;

  /// The survivors after the odometry moved by `step` since the previous
  /// scan and a new scan was taken, best first. With `before` (that
  /// previous scan) and `older` (the scans before it, EarlierScan's chain,
  /// the latest first) where every hypothesis has counted each of those
  /// scans, GlobalLocalizerDef::propose_again, no survivor decided and the
  /// best explaining the new scan worse than `weak_fit`, it also proposes
  /// afresh, weighed by `before` and `older` carried back move by move (as
  /// propose() with earlier scans that weigh only the screened proposals),
  /// and its poses join the survivors: each counts the same scans. A scan
  /// that heard nothing keeps every moved hypothesis, costing the echoes it
  /// predicts there.
  std::vector<PoseHypothesis> confirm(const std::vector<PoseHypothesis>& hypotheses,
                                      const OdometryStep& step, const MotionModelDef& motion,
                                      const robot::Scan& scan, const robot::Scan* before = nullptr,
                                      const EarlierScan* older = nullptr) const;

  /// Moves that tell `hypotheses` (best first) apart, best first: among
  /// turns by multiples of 22.5 degrees followed by 0.6, 1 or 1.5 m straight,
  /// those free (with clearance) for some hypothesis; those that take at most
  /// `blocked_share` of the likelihood into a wall first, then
  /// those free for the best, then by how surely they tell the hypotheses
  /// apart — over the pairs, 1 - exp(-D / telling_cost), D the cost by which
  /// what the two would hear after the move differs (1 where the move takes
  /// one of them into a wall), weighed by exp(-(cost_i + cost_j - 2 best) / 2)
  /// — plus `precise_end_value` where the best hypothesis ends in a sector
  /// that localizes precisely — then by for how many the move is free; the
  /// shorter where equal.
  /// With `scan` (the last one), a move toward an echo nearer than the move
  /// and the robot's reach is left out: whichever hypothesis is true, a wall
  /// heard there is there.
  std::vector<ProbeMove> probes(const std::vector<PoseHypothesis>& hypotheses,
                                const robot::Scan* scan = nullptr) const;

  /// Where to go when a scan proposes nothing (a single wall or corner in
  /// range, or none): moves away from the nearest echo, then across it,
  /// best first. After a scan that heard nothing at all they are exploring
  /// drives (`until_echo_m` = `explore_stop_m` ahead, up to `explore_reach_m`),
  /// then moves as long as the sonar's range less `explore_margin_m` (at
  /// least 1 m): in a hall wider than twice the range, short moves stay
  /// where nothing is heard.
  /// With `along_wall`, a scan that heard something is followed first by
  /// drives along the nearest echo's wall, on until an echo ahead
  /// (`until_ahead`).
  std::vector<ProbeMove> explore(const robot::Scan& scan, bool along_wall = true) const;
  /// The part of `move` from `pose` that keeps a probe move's clearance
  /// (clearance_m + clearance_per_m · s from the walls at s metres along, or
  /// from a pose nearer a wall its clearance there + leave_per_m · s,
  /// sampled every 0.1 m): the whole move, or up to its last clear sample
  /// (0: not even the first).
  ProbeMove clear_part(const Pose2& pose, const ProbeMove& move) const;

  /// The best hypothesis, decided or not, fixed once more from `scan`, the
  /// scan it was last fixed by, with the expected regions' edges taken by
  /// the turn most of them agree on (LocalizerDef::expected_edge_consensus):
  /// its heading, where the cut and run-together regions of a scanned
  /// building's short walls had taken it several degrees off. The decision,
  /// the ranking and the other hypotheses stay; a fix that is not precise,
  /// or that moves the pose more than settle_m or settle_rad, is not taken.
  /// (An undecided best is what a trial of three scans reports; measured
  /// trial by trial, docs/localization.md.)
  void settle(std::vector<PoseHypothesis>& hypotheses, const robot::Scan& scan) const;

  /// The best hypothesis filtered again along its own track: its pose
  /// carried back by the odometry's `steps` to where each of `scans` was
  /// taken, each scan's fix there (with the expected regions) fused with
  /// the one before it moved by the motion model, as the confirmations do.
  /// A hypothesis proposed by a later scan was fixed by that scan alone,
  /// and its heading by that scan's bearings; the fixes of two places a
  /// move apart also give the heading by where they lie. Only a best that
  /// is relaxed, or wider than 3 degrees in heading or 4 cm in position (one
  /// sigma), is filtered again; the result is not taken where the last
  /// scan's fix fails or moves the pose farther than merge_m or merge_rad.
  void refilter(PoseHypothesis& best, const std::vector<robot::Scan>& scans,
                const std::vector<OdometryStep>& steps, const MotionModelDef& motion) const;

  /// Nothing to confirm: no hypothesis, or none precise (one wall heard
  /// proposes poses along every wall of the map, too many to keep them
  /// all; the next scan proposes afresh, weighed by this one).
  static bool lost(const std::vector<PoseHypothesis>& hypotheses);
  const GlobalLocalizerDef& def() const { return def_; }
  /// Whether the best hypothesis is decided: the only one, or far better
  /// than the next (by `margin` in cost) after at least two scans.
  static bool decided(const std::vector<PoseHypothesis>& hypotheses, double margin = 20.0);

 private:
  std::vector<PoseHypothesis> refine_and_merge(std::vector<PoseHypothesis> h) const;
  /// The first sample (every 0.1 m from `from` along `d`, up to the first
  /// beyond `max_m`) that is not in free space with the probe moves'
  /// clearance there (see clear_part).
  double free_to_sample(Vec2 from, Vec2 d, double max_m) const;
  /// Whether the clearance at `p` (in free space) is below `need`: the
  /// coarse clearance field answers where it is sure, Map::clearance where
  /// it is not — always Map::clearance(p) < need.
  bool short_of_clearance(Vec2 p, double need) const;
  /// Two poses within merge_m and merge_rad of each other: one hypothesis.
  bool same_place(const Pose2& a, const Pose2& b) const;
  const sectors::SectorMap& sectors_;
  const Map& map_;
  // feature -> the walls (by their echo's bearing) and the corners some
  // sector sees with it
  std::vector<std::vector<std::uint32_t>> walls_with_, corners_with_;
  std::vector<std::vector<double>> corner_along_;  // wall -> how far along it each corner lies
  std::vector<std::vector<double>> corner_off_;    // ... and how far in front of its line
  std::vector<double> echo_bearing_;  // feature -> bearing(-normal): a wall's echo comes from there
  std::vector<double> length_;        // feature -> a wall's length
  std::vector<Vec2> along_;           // feature -> a wall's unit direction from a to b
  LikelihoodField walls_;             // the distance to the nearest wall, for the pre-score
  LikelihoodField clearance_;         // the same, coarser and farther, for the probe moves
  std::shared_ptr<const detail::WallViews> views_;  // feature -> a wall's view, for its echo
  SectorLocalizer local_;
  SectorLocalizer settle_;  // local_ with the edges' consensus
  GlobalLocalizerDef def_;
};

/// One global localization under way: the scans taken, the odometry's
/// moves between them, and the hypotheses they leave. The caller moves the
/// robot and scans (the navigator on the robot, `eval-localize` by placing
/// the simulated one); the search proposes, confirms and chooses the moves,
/// the same for both:
///
///     GlobalSearch s(global, motion, scan_here());
///     while (s.scans().size() < max_scans && !s.decided()) {
///       make(s.moves().front());  // or the first move the robot can make
///       robot::Scan scan = scan_here();
///       s.moved(odometry_step(s.scans().back().start, scan.start), std::move(scan));
///     }
///     s.settle();
class GlobalSearch {
 public:
  /// `on_the_way`: a robot lost on its way, near its old belief: hypotheses
  /// however loose are worth confirming (only none is lost), and the
  /// exploring drives along a wall are left out (on the corridor with boxes
  /// and the kidnapped lab they took relocalizations to look-alikes metres
  /// off). `global` must outlive the search.
  GlobalSearch(const GlobalLocalizer& global, const MotionModelDef& motion, robot::Scan first,
               bool on_the_way = false);

  /// One hypothesis is decided (GlobalLocalizer::decided).
  bool decided() const;
  /// Nothing to confirm: the next move explores and the next scan proposes
  /// afresh (GlobalLocalizer::lost; on the way, no hypothesis at all).
  bool lost() const;
  /// The moves to make next, best first: GlobalLocalizer::explore where
  /// lost, else GlobalLocalizer::probes of the hypotheses and the last scan.
  std::vector<ProbeMove> moves() const;
  /// After a move the odometry measured as `step` (from the last scan's
  /// start to `scan`'s), and the scan taken there: lost, the scan proposes,
  /// weighed by the last; else the hypotheses are confirmed by it, and up
  /// to the scan GlobalLocalizerDef::propose_again_until it may propose
  /// afresh as well, weighed by every scan before it (GlobalLocalizer::confirm
  /// with the chain of earlier scans).
  void moved(const OdometryStep& step, robot::Scan scan);
  /// GlobalLocalizer::settle of the best hypothesis by the last scan.
  void settle();

  const std::vector<PoseHypothesis>& hypotheses() const { return hypotheses_; }
  const std::vector<robot::Scan>& scans() const { return scans_; }
  /// The odometry's steps between the scans (one fewer than the scans).
  const std::vector<OdometryStep>& steps() const { return steps_; }
  /// How many hypotheses the first scan proposed.
  std::size_t first_proposals() const { return first_proposals_; }

 private:
  const GlobalLocalizer& global_;
  MotionModelDef motion_;
  bool on_the_way_;
  std::vector<robot::Scan> scans_;
  std::vector<OdometryStep> steps_;
  std::vector<PoseHypothesis> hypotheses_;
  std::size_t first_proposals_ = 0;
};

/// The index of the most likely of `hypotheses` (not empty) for a robot
/// that was near `prior` — lost on the way rather than carried off: the
/// least cost plus (d / sigma_m)^2, d the distance from `prior` (the cost is
/// a sum of squared normalised residuals, minus twice a log-likelihood, so
/// this is a Gaussian prior on the position). Among look-alike places of
/// equal cost the nearest wins; one farther by far must explain the scans
/// better by as much.
std::size_t most_likely_near(const std::vector<PoseHypothesis>& hypotheses, Vec2 prior,
                             double sigma_m);

/// How far a scan's regions of constant depth are from what the map
/// predicts at `pose` (the cost of a hypothesis; minus twice a
/// log-likelihood): the features of the sector that holds the pose against
/// the regions. A feature's predicted echo is the range to its echo point
/// (a wall's point nearest the pose, a corner) at the bearing where its
/// region is centred (the middle of the directions in which it echoes, as
/// the sector localizer predicts it). Each region costs its squared
/// normalised distance (8 cm, 0.15 rad) to the nearest predicted echo, 9 if
/// none is near (an unknown obstacle, a ghost), in proportion to its
/// readings below 20; each feature that no region explains costs 6 (a
/// dropout), unless its echo lies among a region's bearings within 16 cm of
/// its range or beyond: heard in it (the beam is wide; a corner at a wall's
/// end, a short wall beside a long one, merge into one region) or masked by
/// its nearer echo. 1e6 outside every sector.
double scan_mismatch(const sectors::SectorMap& sectors, const Pose2& pose,
                     const std::vector<MeasuredFeature>& measured, double odometry_heading_rad);

/// The share of the scan's readings (by region) that the map explains at
/// `pose`: regions within 3 normalised units (8 cm, 0.15 rad) of the echo
/// of a feature scannable there. Near 1 where the pose is right and the map
/// true; low where the robot is elsewhere than the pose says (kidnapped).
/// A region beyond the pose's features may be explained by those of the
/// sector its transducers stood in (`origin_along_m` ahead along its
/// bearing): the range counts from them.
/// An empty scan: 1; a pose outside every sector: 0.
double explained_share(const sectors::SectorMap& sectors, const Pose2& pose,
                       const std::vector<MeasuredFeature>& measured, double odometry_heading_rad);

}  // namespace sectornav::nav
