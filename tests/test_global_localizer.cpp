// Global localization (no prior) in the simulated lab, against the true
// pose: the proposals of one scan hold the truth among the poses the scan
// cannot tell apart (the lab's room corners look alike), and probe moves
// with further scans single it out.
#include <gtest/gtest.h>
#include <cstdio>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "backends/global_trial.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/core/rng.hpp"
#include "sectornav/nav/global_localizer.hpp"
#include "sectornav/robot/scan.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::nav {
namespace {

constexpr double kIn = 0.0254, kDeg = std::numbers::pi / 180;

bool near(const PoseHypothesis& h, const Pose2& truth) {
  return norm(h.belief.pose().position() - truth.position()) <= 3 * kIn &&
         std::abs(wrap_angle(h.belief.mean.z() - truth.heading_rad)) <= 3 * kDeg;
}

// An empty rectangular room of w x h metres (its corner at the origin), the
// robot's start `start` ("x, y, heading in degrees"), the AmigoBot's sonar.
Scenario empty_room(double w, double h, const std::string& start, const std::string& name) {
  const std::string W = std::to_string(w), H = std::to_string(h);
  return parse_scenario("units: m\nmap: {boundary: [[0,0],[" + W + ",0],[" + W + "," + H + "],[0," +
                            H + "]]}\nrobot: {start: [" + start +
                            "], goal: [1, 1]}\nsonar: {min_range: 0.127, max_range: 2.54, "
                            "max_incidence: 15}\n",
                        name);
}

// A map with its sectors, global localizer and simulated robot (by
// default the paper's lab).
struct Site {
  explicit Site(Scenario s = load_scenario(std::string(SECTORNAV_SOURCE_DIR) +
                                           "/scenarios/paper_lab.yaml"))
      : sc(std::move(s)),
        sm(sectors::SectorMap::build(sc.map, sc.sonar)),
        g(sm, sc.map, sc.localizer),
        robot(sim_robot_def(sc)) {}
  Scenario sc;
  sectors::SectorMap sm;
  GlobalLocalizer g;
  sim::SimRobot robot;

  // Scans at `truth`, then probe moves (placing the robot; the first the
  // robot can make) and scans until decided or `scans` are taken, by the
  // product's GlobalSearch; returns the best hypothesis and where the robot
  // ended.
  std::pair<std::optional<PoseHypothesis>, Pose2> localize(Pose2 truth, int scans) {
    robot.place(truth);
    GlobalSearch search(g, sc.motion, robot::scan(robot));
    while (static_cast<int>(search.scans().size()) < scans && !search.decided()) {
      bool moved = false;
      for (const ProbeMove& m : search.moves()) {
        const double heading = wrap_angle(truth.heading_rad + m.turn_rad);
        bool blocked = false;
        for (double s = 0.0; s <= m.forward_m && !blocked; s += 0.05)
          blocked = robot.world().collides(
              {truth.x_m + s * std::cos(heading), truth.y_m + s * std::sin(heading), heading});
        if (blocked) continue;
        truth = {truth.x_m + m.forward_m * std::cos(heading),
                 truth.y_m + m.forward_m * std::sin(heading), heading};
        robot.place(truth);
        search.moved({m.turn_rad, m.forward_m, 0.0}, robot::scan(robot));
        moved = true;
        break;
      }
      if (!moved) break;
    }
    if (search.hypotheses().empty()) return {std::nullopt, truth};
    return {search.hypotheses().front(), truth};
  }
};

TEST(GlobalLocalizer, OneScanInARoomCornerLeavesTheLookAlikeCornersThenMovesTellThemApart) {
  Site lab;
  const Pose2 truth{30 * kIn, 30 * kIn, 0.0};
  lab.robot.place(truth);
  const std::vector<PoseHypothesis> h = lab.g.propose(robot::scan(lab.robot));
  ASSERT_GE(h.size(), 2u);  // two walls and their corner: other corners of the lab look alike
  int found = 0;
  for (const PoseHypothesis& x : h) found += near(x, truth);
  EXPECT_EQ(found, 1) << "the truth is one of the hypotheses, once";
  // A pose gone non-finite lies in no sector (CGAL's exact point location
  // of a NaN raised SIGFPE inside GMP).
  EXPECT_FALSE(lab.sm.locate({std::numeric_limits<double>::quiet_NaN(), 1.0}));
  EXPECT_FALSE(lab.sm.locate({1.0, std::numeric_limits<double>::infinity()}));
  const auto [best, at] = lab.localize(truth, 4);
  ASSERT_TRUE(best);
  EXPECT_TRUE(near(*best, at)) << best->belief.mean.transpose() / kIn;
}

// A second scan proposes afresh where its survivors are undecided
// (GlobalLocalizerDef::propose_again): when the first scan's proposals
// missed the truth (here: taken out of them by hand), confirming the rest
// cannot bring it back; the second scan's own proposals, weighed by the
// first carried back by the move, do, and it ranks first. Checked against
// the true pose after the move.
TEST(GlobalLocalizer, ASecondScanFindsTheTruthTheFirstScansProposalsMissed) {
  Site lab;
  const Pose2 truth{30 * kIn, 30 * kIn, 0.0};
  lab.robot.place(truth);
  const robot::Scan first = robot::scan(lab.robot);
  std::vector<PoseHypothesis> missed = lab.g.propose(first);
  const auto far_from = [](const Pose2& p) {
    return [p](const PoseHypothesis& h) {
      return norm(h.belief.pose().position() - p.position()) > 0.3;
    };
  };
  const std::size_t all = missed.size();
  missed.erase(std::remove_if(missed.begin(), missed.end(),
                              [&](const PoseHypothesis& h) { return !far_from(truth)(h); }),
               missed.end());
  ASSERT_EQ(missed.size() + 1, all) << "the truth was proposed once, and look-alikes beside it";
  ASSERT_FALSE(missed.empty());
  // 0.6 m straight on, free for the robot.
  const OdometryStep step{0.0, 0.6, 0.0};
  const Pose2 after{truth.x_m + 0.6, truth.y_m, truth.heading_rad};
  for (double s = 0.0; s <= 0.6; s += 0.05)
    ASSERT_FALSE(lab.robot.world().collides({truth.x_m + s, truth.y_m, 0.0}));
  lab.robot.place(after);
  const robot::Scan second = robot::scan(lab.robot);
  const std::vector<PoseHypothesis> confirmed = lab.g.confirm(missed, step, lab.sc.motion, second);
  EXPECT_TRUE(std::all_of(confirmed.begin(), confirmed.end(), far_from(after)));
  const std::vector<PoseHypothesis> again =
      lab.g.confirm(missed, step, lab.sc.motion, second, &first);
  ASSERT_FALSE(again.empty());
  EXPECT_TRUE(near(again.front(), after)) << again.front().belief.mean.transpose() / kIn;
  EXPECT_EQ(again.front().scans, 2);
  // Switched off, the second scan only confirms.
  GlobalLocalizerDef off;
  off.propose_again = false;
  const GlobalLocalizer g_off(lab.sm, lab.sc.map, lab.sc.localizer, off);
  const std::vector<PoseHypothesis> only =
      g_off.confirm(missed, step, lab.sc.motion, second, &first);
  EXPECT_TRUE(std::all_of(only.begin(), only.end(), far_from(after)));
}

// The same at a third scan (GlobalLocalizerDef::propose_again_until 3):
// where neither earlier scan's hypotheses hold the truth, the third scan's
// own proposals, weighed by both scans carried back move by move (the
// EarlierScan chain), bring it back with all three scans counted, and it
// ranks first. Without the older scan in the chain the survivors have
// counted more scans than the proposals would: none is made. Checked
// against the true pose after the second move.
TEST(GlobalLocalizer, AThirdScanFindsTheTruthNeitherEarlierScanHeld) {
  Site lab;
  const Pose2 truth{30 * kIn, 30 * kIn, 0.0};
  const auto far_from = [](const Pose2& p) {
    return [p](const PoseHypothesis& h) {
      return norm(h.belief.pose().position() - p.position()) > 0.3;
    };
  };
  // Straight on, free for the robot.
  const auto move = [&](const Pose2& from, double turn, double forward) {
    const double heading = wrap_angle(from.heading_rad + turn);
    for (double s = 0.0; s <= forward; s += 0.05)
      EXPECT_FALSE(lab.robot.world().collides(
          {from.x_m + s * std::cos(heading), from.y_m + s * std::sin(heading), heading}));
    return Pose2{from.x_m + forward * std::cos(heading), from.y_m + forward * std::sin(heading),
                 heading};
  };
  lab.robot.place(truth);
  const robot::Scan first = robot::scan(lab.robot);
  std::vector<PoseHypothesis> missed = lab.g.propose(first);
  missed.erase(std::remove_if(missed.begin(), missed.end(),
                              [&](const PoseHypothesis& h) { return !far_from(truth)(h); }),
               missed.end());
  ASSERT_FALSE(missed.empty());
  const OdometryStep step1{0.0, 0.6, 0.0}, step2{std::numbers::pi / 2, 0.4, 0.0};
  const Pose2 second_at = move(truth, step1.rot1_rad, step1.trans_m);
  lab.robot.place(second_at);
  const robot::Scan second = robot::scan(lab.robot);
  // Confirmed without proposing: the truth is still missing.
  const std::vector<PoseHypothesis> survivors = lab.g.confirm(missed, step1, lab.sc.motion, second);
  ASSERT_TRUE(std::all_of(survivors.begin(), survivors.end(), far_from(second_at)));
  for (const PoseHypothesis& h : survivors) ASSERT_EQ(h.scans, 2);
  const Pose2 third_at = move(second_at, step2.rot1_rad, step2.trans_m);
  lab.robot.place(third_at);
  const robot::Scan third = robot::scan(lab.robot);
  const EarlierScan older{first, step1, false};
  const std::vector<PoseHypothesis> again =
      lab.g.confirm(survivors, step2, lab.sc.motion, third, &second, &older);
  ASSERT_FALSE(again.empty());
  EXPECT_TRUE(near(again.front(), third_at)) << again.front().belief.mean.transpose() / kIn;
  EXPECT_EQ(again.front().scans, 3);
  const std::vector<PoseHypothesis> unfair =
      lab.g.confirm(survivors, step2, lab.sc.motion, third, &second);
  EXPECT_TRUE(std::all_of(unfair.begin(), unfair.end(), far_from(third_at)));
}

// The best hypothesis, decided or not, is fixed once more from its last
// scan (GlobalLocalizer::settle): a heading a few degrees off turns to the
// scan; the other hypotheses, and a fix that would move the pose farther
// than settle_m, are left as they were.
TEST(GlobalLocalizer, SettleTurnsTheBestPoseToItsScanAndLeavesOthersAsTheyAre) {
  Site lab;
  const Pose2 truth{60 * kIn, 40 * kIn, 20 * kDeg};
  lab.robot.place(truth);
  const robot::Scan scan = robot::scan(lab.robot);
  const auto hypothesis = [&](Pose2 p) {
    PoseHypothesis h;
    h.belief = Belief::at(p, 0.05, 8 * kDeg);
    h.kind = LocalizationKind::Precise;
    h.scans = 2;
    return h;
  };
  // Decided (the only one), its heading 6 degrees off: turned to the scan,
  // its position kept within settle_m.
  const Pose2 off{truth.x_m, truth.y_m, truth.heading_rad + 6 * kDeg};
  std::vector<PoseHypothesis> one{hypothesis(off)};
  lab.g.settle(one, scan);
  EXPECT_LT(std::abs(wrap_angle(one.front().belief.mean.z() - truth.heading_rad)), 1.5 * kDeg);
  EXPECT_LE(norm(one.front().belief.pose().position() - truth.position()), 0.04);
  // Not decided (two alike, one scan each): the best turned as well, the
  // other as it was.
  const Pose2 elsewhere{2.0, 1.0, 0.0};
  std::vector<PoseHypothesis> two{hypothesis(off), hypothesis(elsewhere)};
  two[0].scans = two[1].scans = 1;
  ASSERT_FALSE(GlobalLocalizer::decided(two));
  lab.g.settle(two, scan);
  EXPECT_LT(std::abs(wrap_angle(two[0].belief.mean.z() - truth.heading_rad)), 1.5 * kDeg);
  EXPECT_LE(norm(two[0].belief.pose().position() - truth.position()), 0.04);
  EXPECT_EQ(two[1].belief.mean, hypothesis(elsewhere).belief.mean);
  ASSERT_FALSE(GlobalLocalizer::decided(two));
  // A fix that moves a decided pose farther than settle_m is not taken:
  // 0.15 m off, the scan would take it back.
  const Pose2 far{truth.x_m + 0.15, truth.y_m, truth.heading_rad};
  std::vector<PoseHypothesis> moved{hypothesis(far)};
  lab.g.settle(moved, scan);
  EXPECT_EQ(moved.front().belief.mean, hypothesis(far).belief.mean);
}

// A best hypothesis proposed by its last scan has that scan alone for its
// pose. Where that scan hears one wall (a relaxed fix: nothing along the
// wall, the heading from one bearing), the scan before it, taken in a
// corner 2 m back, knows where the robot stood: the best filtered again
// along its track (refilter) comes out where the robot is, along the wall
// too, and its heading with it. A precise best with a tight belief is left
// as it is.
TEST(GlobalLocalizer, RefilteringTheBestAlongItsTrackTightensWhatItsLastScanLeftLoose) {
  Site hall(parse_scenario(R"(units: m
map:
  boundary: [[0,0],[8,0],[8,6],[0,6]]
sonar: {min_range: 0.127, max_range: 2.54, max_incidence: 15}
robot: {start: [0.9, 0.9, 0], goal: [4, 3]}
)",
                           "hall.yaml"));
  const Pose2 first{0.9, 0.9, 0.0}, last{2.9, 0.9, 0.0};
  hall.robot.place(first);
  const robot::Scan s1 = robot::scan(hall.robot);
  hall.robot.place(last);
  const robot::Scan s2 = robot::scan(hall.robot);
  const std::vector<OdometryStep> steps{{0.0, 2.0, 0.0}};
  // The last scan hears the south wall alone: a relaxed fix.
  const Localization alone =
      SectorLocalizer(hall.sm, hall.sc.localizer)
          .localize(Belief::at({2.9, 0.9, 0.0}, 0.1, 5 * kDeg),
                    extract_features(s2, hall.sc.localizer.rcd), s2.start.heading_rad);
  ASSERT_EQ(alone.kind, LocalizationKind::Relaxed);
  // The best as that scan left it: 8 cm off along the wall, 4 degrees off.
  PoseHypothesis best;
  best.belief = Belief::at({2.98, 0.9, 4 * kDeg}, 0.1, 5 * kDeg);
  best.kind = LocalizationKind::Relaxed;
  best.scans = 2;
  const std::vector<robot::Scan> scans{s1, s2};
  hall.g.refilter(best, scans, steps, hall.sc.motion);
  EXPECT_LE(norm(best.belief.pose().position() - last.position()), 0.03)
      << best.belief.mean.transpose();
  EXPECT_LT(std::abs(wrap_angle(best.belief.mean.z() - last.heading_rad)), 1.5 * kDeg);
  // Precise and tight already: unchanged.
  PoseHypothesis tight;
  tight.belief = Belief::at({2.92, 0.9, 1 * kDeg}, 0.005, 0.5 * kDeg);
  tight.kind = LocalizationKind::Precise;
  const Eigen::Vector3d before = tight.belief.mean;
  hall.g.refilter(tight, scans, steps, hall.sc.motion);
  EXPECT_EQ(tight.belief.mean, before);
}

// A robot lost on the way: of look-alike hypotheses of equal cost the one
// nearest the old belief; one farther away only when it explains the scans
// better by more than its distance costs, (d / sigma)^2.
TEST(GlobalLocalizer, TheMostLikelyNearTheOldBeliefWeighsCostAgainstDistance) {
  const auto at = [](double x, double cost) {
    PoseHypothesis h;
    h.belief = Belief::at({x, 0.0, 0.0}, 0.01, 0.01);
    h.cost = cost;
    return h;
  };
  // Two look-alike rooms, 5 m apart, equal costs: the old belief's side.
  EXPECT_EQ(most_likely_near({at(0.0, 10.0), at(5.0, 10.0)}, {4.8, 0.0}, 1.5), 1u);
  EXPECT_EQ(most_likely_near({at(5.0, 10.0), at(0.0, 10.0)}, {0.3, 0.0}, 1.5), 1u);
  // The far one, 4.8 m off, pays (4.8 / 1.5)^2 = 10.24 against the near
  // one's (0.2 / 1.5)^2 = 0.018: it wins only when its cost is lower by more
  // than 10.22.
  EXPECT_EQ(most_likely_near({at(0.0, 10.0), at(5.0, 21.0)}, {4.8, 0.0}, 1.5), 0u);
  EXPECT_EQ(most_likely_near({at(0.0, 10.0), at(5.0, 20.0)}, {4.8, 0.0}, 1.5), 1u);
  // One hypothesis: that one.
  EXPECT_EQ(most_likely_near({at(3.0, 50.0)}, {-9.0, 0.0}, 1.5), 0u);
}

// Two rooms of the office floor are one room moved by (5.05, 3.55) m but
// for their doorways (the bottom-left room's in its top wall at 1.5-2.4 m
// along, the top-right room's in its bottom wall at 0.95-1.85 m along): a
// scan inside either, away from the doorways, cannot tell them apart.
// With the hypotheses of such a scan (from an eval-localize trial whose
// moves left the two tied), the probe move must lead where one of them
// hears what the other does not: checked with the simulator's scans at
// the two ends of the move, each scan's mismatch at the other pose. With
// turns every 45 degrees only (before), by either measure of separation,
// the move chosen (90 degrees, 1 m) told the rooms turned by 180 degrees
// from the rest and left these two tied.
TEST(GlobalLocalizer, AProbeMoveTellsTwoLookAlikeRoomsApartByTheirDoorways) {
  const Scenario sc =
      load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/office_floor.yaml");
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const GlobalLocalizer g{sm, sc.map, sc.localizer};
  const auto hypothesis = [](double x, double y, double heading_deg, double cost) {
    PoseHypothesis h;
    h.belief = Belief::at({x, y, heading_deg * kDeg}, 0.02, 0.02);
    h.kind = LocalizationKind::Precise;
    h.cost = cost;
    h.scans = 2;
    return h;
  };
  const Vec2 shift{5.05, 3.55};
  const PoseHypothesis truth = hypothesis(3.38, 1.90, 152.2, 2.9);
  const PoseHypothesis look_alike = hypothesis(3.38 + shift.x, 1.90 + shift.y, 152.2, 2.9);
  const std::vector<PoseHypothesis> h{look_alike,
                                      hypothesis(1.57, 0.55, -27.9, 2.9),
                                      truth,
                                      hypothesis(6.62, 0.54, -27.9, 8.9),
                                      hypothesis(6.62, 4.10, -28.0, 17.8),
                                      hypothesis(8.46, 1.91, 150.9, 23.9)};
  const std::vector<ProbeMove> moves = g.probes(h, nullptr);
  ASSERT_FALSE(moves.empty());
  const ProbeMove m = moves.front();
  const double heading = truth.belief.mean.z() + m.turn_rad;
  const Vec2 end =
      truth.belief.pose().position() + Vec2{std::cos(heading), std::sin(heading)} * m.forward_m;
  sim::SimRobot robot{sim_robot_def(sc)};
  double apart = std::numeric_limits<double>::infinity();
  for (const Vec2 at : {end, end + shift}) {
    const Vec2 other = at.x < 5.0 ? end + shift : end;
    robot.place({at.x, at.y, heading});
    const robot::Scan scan = robot::scan(robot);
    const std::vector<MeasuredFeature> measured = extract_features(scan, sc.localizer.rcd);
    const double odo = scan.start.heading_rad;
    const double own = scan_mismatch(sm, {at.x, at.y, heading}, measured, odo);
    const double there = scan_mismatch(sm, {other.x, other.y, heading}, measured, odo);
    apart = std::min(apart, there - own);
  }
  // At least a dropout (6) between them, whichever room the robot is in.
  EXPECT_GE(apart, 6.0) << "turn " << m.turn_rad / kDeg << " deg, " << m.forward_m << " m to ("
                        << end.x << ", " << end.y << ")";
}

TEST(GlobalLocalizer, AnUnlikelyLookAlikeDoesNotHoldBackTheMoveThatTellsTheLikelyApart) {
  // Office floor, seed 1 trial 60 of eval-localize --global: three rooms'
  // corners alike after two scans (cost 5.2 each), and the top-left room's
  // (11.2: e^-3 of their likelihood, 1.6 % of the whole), whose desk blocks
  // the move that tells the three apart.
  const Scenario sc =
      load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/office_floor.yaml");
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const auto hypothesis = [](double x, double y, double heading_deg, double cost) {
    PoseHypothesis h;
    h.belief = Belief::at({x, y, heading_deg * kDeg}, 0.02, 0.02);
    h.kind = LocalizationKind::Precise;
    h.cost = cost;
    h.scans = 2;
    return h;
  };
  const std::vector<PoseHypothesis> h{
      hypothesis(9.45, 4.48, -70, 5.2), hypothesis(4.40, 0.93, -70, 5.2),
      hypothesis(0.55, 1.52, 110, 5.2), hypothesis(0.55, 5.07, 110, 11.2)};
  sim::SimRobot robot{sim_robot_def(sc)};
  // How many of the six ordered pairs of the likely three the first move
  // tells apart: the robot at one's end hears a scan that costs at least a
  // dropout (6, less rounding) more at the other's.
  const auto pairs_told = [&](double blocked_share) {
    GlobalLocalizerDef def;
    def.blocked_share = blocked_share;
    const GlobalLocalizer g{sm, sc.map, sc.localizer, def};
    const std::vector<ProbeMove> moves = g.probes(h, nullptr);
    if (moves.empty()) return -1;
    const ProbeMove m = moves.front();
    std::vector<Pose2> end;
    for (std::size_t i = 0; i < 3; ++i) {
      const Pose2 p = h[i].belief.pose();
      if (g.clear_part(p, m).forward_m < m.forward_m - 1e-9) return -1;  // not free for it
      const double heading = p.heading_rad + m.turn_rad;
      const Vec2 e = p.position() + Vec2{std::cos(heading), std::sin(heading)} * m.forward_m;
      end.push_back({e.x, e.y, heading});
    }
    int told = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      robot.place(end[i]);
      const robot::Scan scan = robot::scan(robot);
      const std::vector<MeasuredFeature> measured = extract_features(scan, sc.localizer.rcd);
      const double own = scan_mismatch(sm, end[i], measured, scan.start.heading_rad);
      for (std::size_t j = 0; j < 3; ++j)
        told += j != i && scan_mismatch(sm, end[j], measured, scan.start.heading_rad) - own >= 5.9;
    }
    return told;
  };
  EXPECT_EQ(pairs_told(GlobalLocalizerDef{}.blocked_share), 6);
  // Held back by the look-alike (a share below its 1.6 %), the move keeps
  // clear of the desk and leaves pairs untold.
  EXPECT_LT(pairs_told(0.01), 6);
}

// A probe move ends, where telling apart does not choose, where the best
// hypothesis's next scan can fix the pose precisely. In an empty 10 m x 8 m
// room, one hypothesis 1 m from the south wall and 3 m from the east one,
// facing west: there the sonar (2.54 m) hears only the south wall, and no
// move has pairs to tell apart. The first move ends within range of the
// east wall too (two walls at right angles, checked against the room's
// geometry). With GlobalLocalizerDef::precise_end_value 0 the first move
// is the first in the moves' order, 0.6 m on to the west, where still only
// the south wall is in range.
TEST(GlobalLocalizer, AProbeMoveEndsWhereTheNextScanFixesThePose) {
  Site room(empty_room(10, 8, "7, 1, 180", "room.yaml"));
  PoseHypothesis h;
  h.belief = Belief::at({7.0, 1.0, std::numbers::pi}, 0.02, 1.0 * kDeg);
  h.kind = LocalizationKind::Precise;
  h.scans = 1;
  const auto first_end = [&](const GlobalLocalizer& g) {
    const std::vector<ProbeMove> moves = g.probes({h});
    EXPECT_FALSE(moves.empty());
    if (moves.empty()) return Vec2{7.0, 1.0};
    const double heading = std::numbers::pi + moves.front().turn_rad;
    return Vec2{7.0 + moves.front().forward_m * std::cos(heading),
                1.0 + moves.front().forward_m * std::sin(heading)};
  };
  const double range = room.sc.sonar.max_range_m;
  const Vec2 end = first_end(room.g);
  EXPECT_LT(10.0 - end.x, range) << "(" << end.x << ", " << end.y << ")";
  EXPECT_LT(end.y, range);
  GlobalLocalizerDef off;
  off.precise_end_value = 0.0;
  const Vec2 west = first_end(GlobalLocalizer(room.sm, room.sc.map, room.sc.localizer, off));
  EXPECT_NEAR(west.x, 6.4, 1e-9);
  EXPECT_NEAR(west.y, 1.0, 1e-9);
  EXPECT_GT(10.0 - west.x, range + 1.0);
}

// A probe move's path keeps clearance growing with the distance driven (a
// scan's turn slips by degrees the odometry does not see): beside a wall,
// the first move is one whose every point keeps 0.2 m + 0.12 m per metre
// from the walls, checked here at 1 cm steps against the map.
TEST(GlobalLocalizer, ProbeMovesKeepClearanceGrowingAlongThePath) {
  Site lab;
  const Box2 b = lab.sc.map.bounds();
  Rng rng(5);
  int checked = 0;
  while (checked < 20) {
    // A pose 0.22-0.3 m from a wall, facing along or across it.
    const Vec2 p{b.min.x + rng.uniform() * (b.max.x - b.min.x),
                 b.min.y + rng.uniform() * (b.max.y - b.min.y)};
    const double c = lab.sc.map.in_free_space(p) ? lab.sc.map.clearance(p) : 0.0;
    if (c < 0.22 || c > 0.3) continue;
    PoseHypothesis h;
    h.belief = Belief::at({p.x, p.y, 2 * std::numbers::pi * rng.uniform()}, 0.05, 0.05);
    h.kind = LocalizationKind::Precise;
    const std::vector<ProbeMove> moves = lab.g.probes({h}, nullptr);
    ASSERT_FALSE(moves.empty());
    const ProbeMove& m = moves.front();
    const double heading = h.belief.mean.z() + m.turn_rad;
    bool kept = true;
    for (double s = 0.0; s <= m.forward_m; s += 0.01)
      kept = kept && lab.sc.map.clearance(p + Vec2{std::cos(heading), std::sin(heading)} * s) >=
                         0.2 + 0.12 * s - 0.012;  // the check's 0.1 m steps
    // Some move is free from every such pose of the lab (there is room to
    // turn towards the open side).
    EXPECT_TRUE(kept) << "from (" << p.x << ", " << p.y << "), turn " << m.turn_rad / kDeg
                      << " deg, " << m.forward_m << " m";
    ++checked;
  }
}

TEST(GlobalLocalizer, AProbeMoveLeavesTheWallTheRobotStandsBeside) {
  // A robot that stands nearer a wall than the probe moves' clearance (the
  // AmigoBot's 0.18 m radius, and 0.5-2 cm): every hypothesis stands as near
  // one of the walls, and a move must still be found, one that leaves the
  // wall (before, none was: the scan that followed never came).
  Site lab;
  const Box2 b = lab.sc.map.bounds();
  Rng rng(8);
  int checked = 0;
  while (checked < 20) {
    const Vec2 p{b.min.x + rng.uniform() * (b.max.x - b.min.x),
                 b.min.y + rng.uniform() * (b.max.y - b.min.y)};
    const double c = lab.sc.map.in_free_space(p) ? lab.sc.map.clearance(p) : 0.0;
    if (c < 0.185 || c > 0.199) continue;
    PoseHypothesis h;
    h.belief = Belief::at({p.x, p.y, 2 * std::numbers::pi * rng.uniform()}, 0.05, 0.05);
    h.kind = LocalizationKind::Precise;
    const std::vector<ProbeMove> moves = lab.g.probes({h}, nullptr);
    ASSERT_FALSE(moves.empty()) << "from (" << p.x << ", " << p.y << "), " << c << " m from a wall";
    const ProbeMove& m = moves.front();
    const Vec2 d{std::cos(h.belief.mean.z() + m.turn_rad),
                 std::sin(h.belief.mean.z() + m.turn_rad)};
    bool kept = true;
    for (double s = 0.0; s <= m.forward_m; s += 0.01)
      kept = kept && lab.sc.map.clearance(p + d * s) >=
                         std::min(0.2 + 0.12 * s, c + 0.5 * s) - 0.03;  // the check's 0.1 m steps
    EXPECT_TRUE(kept) << "from (" << p.x << ", " << p.y << "), turn " << m.turn_rad / kDeg
                      << " deg, " << m.forward_m << " m";
    EXPECT_GT(lab.sc.map.clearance(p + d * m.forward_m), c + 0.1) << "it leaves the wall";
    ++checked;
  }
}

TEST(GlobalLocalizer, RandomFreePosesOfTheLab) {
  // A floor under the 96-97.5 % measured over 200 poses (docs/localization.md).
  Site lab;
  Rng rng(21);
  const Box2 b = lab.sc.map.bounds();
  int trials = 0, success = 0;
  while (trials < 30) {
    const Pose2 t{b.min.x + rng.uniform() * (b.max.x - b.min.x),
                  b.min.y + rng.uniform() * (b.max.y - b.min.y),
                  wrap_angle(2 * std::numbers::pi * rng.uniform())};
    if (!lab.sc.map.in_free_space(t.position()) || lab.sc.map.clearance(t.position()) < 0.25 ||
        lab.robot.world().collides(t))
      continue;
    ++trials;
    const auto [best, at] = lab.localize(t, 3);
    success += best && near(*best, at);
  }
  std::printf("global localization, 30 random poses of the lab: %d succeed\n", success);
  EXPECT_GE(success, 27) << success << " of " << trials;
}

// The AmigoBot's sonar (the paper's limits: 2.54 m range, 15 degrees) in
// a hall 5.8 m x 12 m, 2.9 m from either long wall and 4 m from the end
// wall, hears nothing in a whole turn: no wall's normal from it meets a
// wall within the range. Exploring goes as far as the range allows, less
// the margin, to where the end wall is heard; the poses that one wall
// proposes (along every wall) are weighed by the silent scan: a pose whose
// way back ends where a scan hears a wall pays for it, and what is left is
// the truth and its half-turn about the hall's centre (the same to every
// scan). Checked against the hall's geometry: the distance from the
// carried-back position to the nearest wall (inside a rectangle the foot of
// each wall's normal lies on it).
TEST(GlobalLocalizer, ASilentScanInAHallMovesAsFarAsTheRangeAllowsAndStillWeighs) {
  constexpr double kW = 5.8, kH = 12.0;
  Site hall(empty_room(5.8, 12, "2.9, 4, -90", "hall.yaml"));
  const Scenario& sc = hall.sc;
  const GlobalLocalizer& g = hall.g;
  sim::SimRobot& robot = hall.robot;
  robot.place({2.9, 4.0, -90 * kDeg});
  const robot::Scan silent = robot::scan(robot);
  for (const robot::ScanReading& r : silent.readings) ASSERT_FALSE(r.reading.range_m);
  EXPECT_TRUE(g.propose(silent).empty());
  const std::vector<ProbeMove> explore = g.explore(silent);
  ASSERT_FALSE(explore.empty());
  // First the exploring drives, on until an echo is heard near (ahead,
  // then to either side); then, where none can start, fixed moves as far
  // as the range allows.
  const GlobalLocalizerDef def;
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_LT(i, explore.size());
    EXPECT_EQ(explore[i].until_echo_m, def.explore_stop_m);
    EXPECT_TRUE(explore[i].until_ahead);  // what it passes beside it does not end it
    EXPECT_GE(explore[i].forward_m, def.explore_reach_m);
    EXPECT_NEAR(std::abs(wrap_angle(explore[i].turn_rad)), i == 0 ? 0.0 : std::numbers::pi / 2,
                1e-12);
  }
  const auto fixed = std::find_if(explore.begin(), explore.end(),
                                  [](const ProbeMove& m) { return m.until_echo_m == 0.0; });
  ASSERT_NE(fixed, explore.end());
  const double far = 2.54 - def.explore_margin_m;
  EXPECT_NEAR(fixed->forward_m, far, 1e-12);
  EXPECT_NEAR(fixed->turn_rad, 0.0, 1e-12);
  // The move, then a scan that hears the end wall 1.96 m ahead.
  const Pose2 after{2.9, 4.0 - far, -90 * kDeg};
  robot.place(after);
  const robot::Scan heard = robot::scan(robot);
  for (const ProbeMove& m : g.explore(heard)) {  // not silent: along the wall heard, or short
    if (m.until_echo_m > 0.0)
      EXPECT_TRUE(m.until_ahead);
    else
      EXPECT_LE(m.forward_m, 1.0);
  }
  const EarlierScan earlier{silent, {fixed->turn_rad, far, 0.0}};
  const std::vector<PoseHypothesis> h = g.propose(heard, &earlier);
  ASSERT_FALSE(h.empty());
  // The weighing, over more hypotheses than are refined and kept (the best
  // may all come from the silent middle).
  GlobalLocalizerDef wide;
  wide.refine = wide.refine_max = wide.keep = 100;
  const GlobalLocalizer every(hall.sm, sc.map, sc.localizer, wide);
  int paid = 0;
  for (const PoseHypothesis& x : every.propose(heard, &earlier)) {
    const Pose2 p = x.belief.pose();
    const Vec2 back = p.position() - Vec2{std::cos(p.heading_rad), std::sin(p.heading_rad)} * far;
    EXPECT_EQ(x.scans, 2);
    EXPECT_TRUE(sc.map.in_free_space(back)) << "(" << p.x_m << ", " << p.y_m << ")";
    if (std::min({back.x, kW - back.x, back.y, kH - back.y}) < 2.54 - 0.2) {
      EXPECT_GE(x.cost, 6.0) << "back at (" << back.x << ", " << back.y << ")";
      ++paid;
    }
  }
  EXPECT_GE(paid, 1);  // poses along the long walls, and along the end wall off the middle
  // The best: facing the end wall (or the other end's, the half-turn) at
  // its range, from somewhere the silent scan could be taken — anywhere
  // along the end wall whose way back ends in the silent middle.
  const Pose2 best = h.front().belief.pose();
  const Vec2 back =
      best.position() - Vec2{std::cos(best.heading_rad), std::sin(best.heading_rad)} * far;
  EXPECT_LT(h.front().cost, 6.0);
  EXPECT_GE(std::min({back.x, kW - back.x, back.y, kH - back.y}), 2.54 - 0.1);
  const bool facing_this_end = std::abs(best.y_m - after.y_m) < 0.1 &&
                               std::abs(wrap_angle(best.heading_rad - after.heading_rad)) < 0.1;
  const bool facing_the_other = std::abs(best.y_m - (kH - after.y_m)) < 0.1 &&
                                std::abs(wrap_angle(best.heading_rad + after.heading_rad)) < 0.1;
  EXPECT_TRUE(facing_this_end || facing_the_other)
      << "best (" << best.x_m << ", " << best.y_m << ")";
}

// A confirming scan that hears nothing (the middle of a hall, farther than
// the range from every wall) fixes no hypothesis, but contradicts none that
// moved into open space: each survives with its moved belief, kind and one
// more scan counted, and pays the mismatch's dropout (6) for every echo its
// pose predicts. Two hypotheses 1 m from the south wall of a 5.8 m x 12 m
// hall, both facing north, move 3 m on: the truth, in the hall's middle, to
// where the scan is silent, so it pays nothing; the look-alike, 1.9 m
// farther west, to 1 m from the west wall, whose echo it predicts. (The
// hypotheses once all went: on AMROffice a trial whose third scan was taken
// in the middle of its hall ended with none.)
TEST(GlobalLocalizer, ASilentConfirmingScanKeepsWhatOpenSpaceExplains) {
  Site hall(empty_room(5.8, 12, "2.9, 1, 90", "hall.yaml"));
  const Pose2 truth{2.9, 1.0, 90 * kDeg}, look_alike{1.0, 1.0, 90 * kDeg};
  const OdometryStep step{0.0, 3.0, 0.0};
  const Pose2 after{2.9, 4.0, 90 * kDeg};
  hall.robot.place(after);
  const robot::Scan silent = robot::scan(hall.robot);
  ASSERT_FALSE(silent.readings.empty());
  for (const robot::ScanReading& r : silent.readings) ASSERT_FALSE(r.reading.range_m);
  std::vector<PoseHypothesis> before;
  for (const Pose2& p : {truth, look_alike}) {
    PoseHypothesis h;
    h.belief = Belief::at(p, 0.02, 1.0 * kDeg);
    h.kind = LocalizationKind::Precise;
    h.cost = 1.5;
    h.scans = 1;
    before.push_back(h);
  }
  const std::vector<PoseHypothesis> kept = hall.g.confirm(before, step, hall.sc.motion, silent);
  ASSERT_EQ(kept.size(), 2u);
  const auto at = [&](const Pose2& p) {
    const auto it = std::find_if(kept.begin(), kept.end(), [&](const PoseHypothesis& h) {
      return norm(h.belief.pose().position() - p.position()) < 0.1;
    });
    EXPECT_NE(it, kept.end()) << "(" << p.x_m << ", " << p.y_m << ")";
    return it;
  };
  const auto t = at(after), l = at({1.0, 4.0, 90 * kDeg});
  ASSERT_NE(t, kept.end());
  ASSERT_NE(l, kept.end());
  EXPECT_EQ(t, kept.begin()) << "the pose in open space first";
  for (const auto& h : {t, l}) {
    EXPECT_EQ(h->scans, 2);
    EXPECT_EQ(h->kind, LocalizationKind::Precise);
    EXPECT_NEAR(wrap_angle(h->belief.mean.z() - 90 * kDeg), 0.0, 1e-9);
    // The moved belief, widened by the motion model: looser than before.
    EXPECT_GT(h->belief.cov(0, 0) + h->belief.cov(1, 1), 2 * 0.02 * 0.02);
  }
  EXPECT_DOUBLE_EQ(t->cost, 1.5);
  EXPECT_GE(l->cost, 1.5 + 6.0) << "the west wall's echo, 1 m away, unheard";
}

// A silent scan in the middle of a 30 m x 26 m hall, 10 m from its east
// wall, and a box the map lacks 4 m ahead, 0.55 m beside the way (0.37 m
// from the robot's side): the exploring drive passes it and goes on until
// an echo ahead, to the east wall, where the next scan hears a wall of the
// map. (When any transducer's echo ended the drive, it stopped beside the
// box, 4 m on, and the next scan heard the box alone: on AMRISim's
// AMROffice, whose hall holds five such boxes, that was where most wrong
// places came from; docs/localization.md.) The drive as eval-localize
// makes it (tools::localize_globally), checked against the hall's
// geometry: where the robot stopped, and what was in range there.
TEST(GlobalLocalizer, ASilentScansExploringDrivePassesWhatIsBesideItsWay) {
  Site hall(parse_scenario(R"(units: m
map: {boundary: [[0,0],[30,0],[30,26],[0,26]]}
world:
  unknown_obstacles:
    - polygon: [[23.8,13.55],[24.2,13.55],[24.2,13.95],[23.8,13.95]]
robot: {start: [20, 13, 0], goal: [1, 1]}
sonar: {min_range: 0.127, max_range: 2.54, max_incidence: 15}
)",
                           "hall.yaml"));
  const Pose2 start{20.0, 13.0, 0.0};
  hall.robot.place(start);
  for (const robot::ScanReading& r : robot::scan(hall.robot).readings)
    ASSERT_FALSE(r.reading.range_m) << "the first scan is silent";
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    Rng rng(seed);
    const tools::GlobalTrial t =
        tools::localize_globally(hall.robot, hall.g, start, 2, rng, hall.sc.motion);
    ASSERT_EQ(t.steps.size(), 1u);
    // Past the box (its far side at x = 24.2 m) to within the stop's 0.8 m
    // (and a step of 6 cm) of the east wall, the robot's 0.18 m radius
    // beyond its sonars: 8.8-9 m of odometry, the heading's slip aside.
    EXPECT_GT(t.truth.x_m, 24.2 + 2.0) << "seed " << seed;
    EXPECT_GT(t.steps.front().trans_m, 8.5) << "seed " << seed;
    const double to_east = 30.0 - t.truth.x_m;
    EXPECT_LT(to_east, 0.8 + 0.18 + 0.2) << "seed " << seed;
    EXPECT_GT(to_east, 0.18) << "seed " << seed;
    // The scan there heard the east wall along its normal, near.
    bool east = false;
    for (const robot::ScanReading& r : t.scans.back().readings)
      east = east || (r.reading.range_m && *r.reading.range_m < 1.0 &&
                      std::abs(wrap_angle(t.truth.heading_rad + r.bearing_rad -
                                          t.scans.back().start.heading_rad)) < 0.3);
    EXPECT_TRUE(east) << "seed " << seed;
  }
}

// One wall heard, in a 10 m x 8 m room, 1.2 m from its south wall and
// metres from the others: the poses along every wall of the room fit the
// scan, and none is precise — nothing to confirm (lost). Exploring then
// drives along the wall first, on until an echo ahead (the wall followed
// beside the robot does not end it): the room's corners are at the wall's
// ends. Checked against the room's geometry: the drive's direction is the
// wall's.
TEST(GlobalLocalizer, OneWallHeardIsNothingToConfirmAndTheDriveGoesAlongIt) {
  Site room(empty_room(10, 8, "5, 1.2, 30", "room.yaml"));
  const GlobalLocalizer& g = room.g;
  sim::SimRobot& robot = room.robot;
  const Pose2 truth{5.0, 1.2, 30 * kDeg};
  robot.place(truth);
  const robot::Scan scan = robot::scan(robot);
  const std::vector<PoseHypothesis> h = g.propose(scan);
  for (const PoseHypothesis& x : h) EXPECT_NE(x.kind, LocalizationKind::Precise);
  EXPECT_TRUE(GlobalLocalizer::lost(h));
  const std::vector<ProbeMove> moves = g.explore(scan);
  ASSERT_GE(moves.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(moves[i].until_echo_m, GlobalLocalizerDef{}.explore_stop_m);
    EXPECT_TRUE(moves[i].until_ahead);
    // The turn is relative to the scan's start heading, the truth's.
    const double way = truth.heading_rad + moves[i].turn_rad;
    EXPECT_LT(std::abs(std::sin(way)), std::sin(10 * kDeg)) << "along the south wall";
  }
  // Precise hypotheses are something to confirm.
  PoseHypothesis precise;
  precise.kind = LocalizationKind::Precise;
  EXPECT_FALSE(GlobalLocalizer::lost({h.empty() ? precise : h.front(), precise}));
  EXPECT_TRUE(GlobalLocalizer::lost({}));
  // The same through GlobalSearch: at a start anywhere it is lost and its
  // moves are the exploring ones; on the way (a relocalization), loose
  // hypotheses are worth confirming: it is not lost, and its moves are the
  // probe moves that tell them apart (no drive on until an echo).
  ASSERT_FALSE(h.empty());
  const GlobalSearch anywhere(g, room.sc.motion, scan);
  EXPECT_TRUE(anywhere.lost());
  EXPECT_EQ(anywhere.first_proposals(), h.size());
  const std::vector<ProbeMove> explore = anywhere.moves();
  ASSERT_EQ(explore.size(), moves.size());
  for (std::size_t i = 0; i < moves.size(); ++i) {
    EXPECT_EQ(explore[i].turn_rad, moves[i].turn_rad);
    EXPECT_EQ(explore[i].until_ahead, moves[i].until_ahead);
  }
  const GlobalSearch on_the_way(g, room.sc.motion, scan, true);
  EXPECT_FALSE(on_the_way.lost());
  const std::vector<ProbeMove> probes = on_the_way.moves();
  ASSERT_FALSE(probes.empty());
  for (const ProbeMove& m : probes) EXPECT_EQ(m.until_echo_m, 0.0);
}

// A robot 0.3 m from a room's wall, near its end: the room's corners at
// that end echo 0.2-3 cm farther than the walls' feet beside them, and
// among the bearings of the walls' regions of constant depth (the wide beam
// hears the corner and the wall together), or in a narrow region of their
// own. Either way they were heard, not dropped: at the true pose the scan's
// mismatch is that of its regions alone, below one dropout's 6 (charging
// the merged corners as dropouts gave 9-16 at these poses).
// A silent scan's exploring move is chosen blind; on the way the old belief
// shortens it to its part that keeps a probe move's clearance. Here a 2.04 m
// move from the middle of a 12 m room heads for a box's convex corner, whose
// faces, met at a slant, the sonar would not hear (an imported office did
// this): its clear part ends at the last 0.1 m sample whose distance to the
// corner, 2.12 m - s along the line, is at least 0.2 + 0.12 s.
TEST(GlobalLocalizer, AnExploringMoveIsCutToItsPartClearOfTheWalls) {
  const Scenario sc = parse_scenario(R"(units: m
map:
  boundary: [[0,0],[12,0],[12,12],[0,12]]
  obstacles: [[[5,5],[7,5],[7,7],[5,7]]]
robot: {start: [3.5, 3.5, 45], goal: [1, 1]}
sonar: {min_range: 0.127, max_range: 2.54, max_incidence: 15}
)",
                                     "room.yaml");
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const GlobalLocalizer g(sm, sc.map, sc.localizer);
  const GlobalLocalizerDef def;
  const Pose2 at{3.5, 3.5, 45 * kDeg};
  const double to_corner = std::hypot(1.5, 1.5);
  const double last =
      std::floor((to_corner - def.clearance_m) / (1.0 + def.clearance_per_m) * 10.0) / 10.0;
  ASSERT_NEAR(last, 1.7, 1e-12);
  const ProbeMove toward = g.clear_part(at, {0.0, 2.04});
  EXPECT_NEAR(toward.forward_m, last, 1e-9);
  EXPECT_NEAR(toward.turn_rad, 0.0, 1e-12);
  // Turned away from the box the whole move is clear (the room's walls are
  // 3.5 m off and more); facing a wall 0.3 m away, none of it is.
  EXPECT_NEAR(g.clear_part(at, {std::numbers::pi, 2.04}).forward_m, 2.04, 1e-12);
  EXPECT_EQ(g.clear_part({0.3, 6.0, 0.0}, {std::numbers::pi, 1.0}).forward_m, 0.0);
  // Every shorter move: whole when it ends before the last clear sample,
  // cut there when not.
  for (double forward = 0.1; forward <= 2.04; forward += 0.1) {
    const double cut = g.clear_part(at, {0.0, forward}).forward_m;
    EXPECT_LE(cut, forward + 1e-12);
    EXPECT_NEAR(cut, std::min(forward, last), 1e-9) << forward;
  }
}

// The probe moves' clearance is looked up in a coarse field where the
// field is sure and computed where it is not: the clear part of every move
// is the one the exact clearance (Map::clearance, every wall) gives. A
// brute-force reference of the rule (GlobalLocalizer::clear_part's
// documented clearance, sampled every 0.1 m) on the office floor — its
// doorways, desks and the 0.9 m corridor put many samples within a cell of
// the limit — from 400 random free poses, every probe turn and length, and
// from poses beside a wall (the rule's second clearance).
TEST(GlobalLocalizer, TheProbeMovesClearPartIsTheExactClearancesOne) {
  const Site office(
      load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/office_floor.yaml"));
  const Map& map = office.sc.map;
  const GlobalLocalizerDef def;
  const auto reference = [&](const Pose2& at, const ProbeMove& move) {
    const Vec2 d{std::cos(at.heading_rad + move.turn_rad),
                 std::sin(at.heading_rad + move.turn_rad)};
    const double here = map.clearance(at.position());
    double s = 0.0;
    for (; s <= move.forward_m + 1e-9; s += 0.1) {
      const Vec2 q = at.position() + d * s;
      if (!map.in_free_space(q) ||
          map.clearance(q) <
              std::min(def.clearance_m + def.clearance_per_m * s, here + def.leave_per_m * s))
        break;
    }
    return s <= move.forward_m + 1e-9 ? std::max(0.0, s - 0.1) : move.forward_m;
  };
  Rng rng(7);
  const auto between = [&](double a, double b) { return a + (b - a) * rng.uniform(); };
  const Box2 box = map.bounds();
  int poses = 0, cut = 0, whole = 0;
  while (poses < 400) {
    const Vec2 p{between(box.min.x, box.max.x), between(box.min.y, box.max.y)};
    if (!map.in_free_space(p)) continue;
    // Every fourth pose beside a wall: moved toward the nearest one until
    // within 0.25 m of it.
    Vec2 q = p;
    if (poses % 4 == 3)
      for (double step = 0.0; step < 3.0 && map.clearance(q) > 0.25; step += 0.02)
        q = q + Vec2{0.02, 0.0};
    if (!map.in_free_space(q)) continue;
    ++poses;
    const Pose2 at{q.x, q.y, between(-std::numbers::pi, std::numbers::pi)};
    for (int k = 0; k < 16; ++k)
      for (const double forward : {0.6, 1.0, 1.5}) {
        const ProbeMove move{wrap_angle(k * std::numbers::pi / 8), forward};
        const double got = office.g.clear_part(at, move).forward_m;
        ASSERT_EQ(got, reference(at, move)) << "(" << at.x_m << ", " << at.y_m << ", " << k << ")";
        (got < forward ? cut : whole) += 1;
      }
  }
  // Both answers were exercised, many times.
  EXPECT_GT(cut, 1000);
  EXPECT_GT(whole, 1000);
}

TEST(GlobalLocalizer, ACornerHeardInsideAWallsRegionIsNoDropout) {
  const Scenario sc = parse_scenario(R"(units: m
map: {boundary: [[0,0],[4,0],[4,3],[0,3]]}
robot: {start: [0.5, 1.2, 0], goal: [2, 2]}
sonar: {min_range: 0.127, max_range: 2.54, max_incidence: 15}
)",
                                     "room.yaml");
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  sim::SimRobot robot(sim_robot_def(sc));
  for (const Pose2 truth : {Pose2{0.3, 1.5, 0.0}, Pose2{3.7, 1.5, 90 * kDeg},
                            Pose2{1.5, 0.3, -45 * kDeg}, Pose2{2.2, 2.7, 0.0}}) {
    robot.place(truth);
    const robot::Scan scan = robot::scan(robot);
    const std::vector<MeasuredFeature> measured = extract_features(scan, sc.localizer.rcd);
    const double cost = scan_mismatch(sm, truth, measured, scan.start.heading_rad);
    EXPECT_LT(cost, 6.0);
  }
}

// Two pillars whose faces stand 2.6 m from the robot, beyond the sonar's
// 2.54 m from the centre but within it from the transducers, which sit
// 0.1-0.15 m ahead of the centre along their beams: the scan hears both,
// and the map explains them, in the sectors the transducers stand in. The
// share explained at the true pose was 0 when only the centre's sector
// counted, and a navigator at such a goal took itself for lost.
TEST(GlobalLocalizer, AWallHeardFromTheTransducersBeyondTheCentresRangeIsExplained) {
  const Scenario sc = load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/tests/data/pillars.yaml");
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  sim::SimRobot robot(sim_robot_def(sc));
  for (const double heading : {0.0, 30 * kDeg, 135 * kDeg, -100 * kDeg}) {
    const Pose2 truth{3.5, 3.5, heading};
    robot.place(truth);
    const robot::Scan scan = robot::scan(robot);
    std::vector<MeasuredFeature> measured = extract_features(scan, sc.localizer.rcd);
    // Both faces heard, 2.6 m from the centre, from transducers ahead of it.
    int far = 0;
    for (const MeasuredFeature& m : measured)
      if (m.range_m > sc.sonar.max_range_m) {
        ++far;
        EXPECT_GT(m.origin_along_m, 0.08);
        EXPECT_LT(m.origin_along_m, 0.16);
      }
    EXPECT_EQ(far, 2) << "heading " << heading;
    EXPECT_GE(explained_share(sm, truth, measured, scan.start.heading_rad), 0.9);
    // At the centre alone nothing explains them (the old measure).
    for (MeasuredFeature& m : measured) m.origin_along_m = 0.0;
    EXPECT_EQ(explained_share(sm, truth, measured, scan.start.heading_rad), 0.0);
  }
}

// The mismatch's predicted echo of each feature scannable at a pose,
// against a brute-force one: a wall sampled every 0.1 mm, its range the
// nearest sample's, its bearing the middle of the directions to the
// samples within the incidence limit of its normal (the nearest sample's
// where none is); a corner's own range and bearing. Regions made at those
// echoes cost next to nothing — also for a short face of a box whose
// normal's foot misses it (the old model took the foot). A feature left
// without its region is a dropout (6), unless a nearer region's bearings
// hold its echo: the wide beam held both, and each reading is the first
// echo, so it was masked.
TEST(GlobalLocalizer, TheMismatchPredictsEachEchoAsTheSonarHearsItAndMasksWhatIsBehind) {
  const Scenario sc = parse_scenario(R"(units: m
map:
  boundary: [[0,0],[6,0],[6,4],[0,4]]
  obstacles: [[[2.0,2.6],[2.3,2.6],[2.3,2.75],[2.0,2.75]]]
robot: {start: [1.5, 1.5, 0], goal: [5, 3]}
sonar: {min_range: 0.127, max_range: 2.54, max_incidence: 15}
)",
                                     "box.yaml");
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const double mi = sc.sonar.max_incidence_rad;
  for (const Pose2 pose : {Pose2{1.85, 1.5, 0.0}, Pose2{2.15, 2.0, 0.0}, Pose2{0.8, 0.9, 0.0}}) {
    const auto sector = sm.locate(pose.position());
    ASSERT_TRUE(sector);
    const std::vector<std::uint32_t>& ids = sm.sectors()[*sector].features;
    ASSERT_GE(ids.size(), 3u) << "at (" << pose.x_m << ", " << pose.y_m << ")";
    std::vector<MeasuredFeature> regions;
    int foot_off = 0;  // walls whose foot misses them, heard elsewhere than the foot
    for (const std::uint32_t id : ids) {
      const sectors::Feature& f = sm.features()[id];
      double range = norm(f.a - pose.position()), centre = bearing(f.a - pose.position());
      if (f.kind == FeatureKind::Wall) {
        const double back = bearing(-f.normal);
        double lo = 1e9, hi = -1e9;
        const int n = static_cast<int>(std::ceil(f.length_m() / 1e-4));
        for (int k = 0; k <= n; ++k) {
          const Vec2 q = f.a + (f.b - f.a) * (static_cast<double>(k) / n);
          const double r = norm(q - pose.position());
          if (r < range) {
            range = r;
            if (lo > hi) centre = bearing(q - pose.position());
          }
          const double rel = wrap_angle(bearing(q - pose.position()) - back);
          if (std::abs(rel) <= mi) {
            lo = std::min(lo, rel);
            hi = std::max(hi, rel);
          }
        }
        if (lo <= hi) centre = wrap_angle(back + 0.5 * (lo + hi));
        const double foot = dot(pose.position() - f.a, f.normal);
        const double s = dot(pose.position() - f.a, (f.b - f.a) * (1.0 / f.length_m()));
        const double old = std::hypot((range - foot) / 0.08, wrap_angle(centre - back) / 0.15);
        foot_off += (s < 0.0 || s > f.length_m()) && old > 1.0;
      }
      MeasuredFeature m;
      m.range_m = range;
      m.bearing_rad = centre;
      m.bearing_from_rad = wrap_angle(centre - 0.05);
      m.bearing_to_rad = wrap_angle(centre + 0.05);
      m.readings = 20;
      regions.push_back(m);
    }
    EXPECT_LT(scan_mismatch(sm, pose, regions, 0.0), 0.02 * static_cast<double>(ids.size()))
        << "at (" << pose.x_m << ", " << pose.y_m << ")";
    if (pose.x_m == 1.85) {
      EXPECT_GE(foot_off, 1) << "the box's short faces are seen off their foot";
    }
    // The farthest feature whose echo no other region holds, left unheard.
    std::size_t far = regions.size();
    for (std::size_t k = 0; k < regions.size(); ++k) {
      bool held = false;
      for (std::size_t j = 0; j < regions.size(); ++j)
        held =
            held || (j != k && regions[j].range_m < regions[k].range_m + 0.16 &&
                     std::abs(wrap_angle(regions[k].bearing_rad - regions[j].bearing_rad)) < 0.06);
      if (!held && (far == regions.size() || regions[k].range_m > regions[far].range_m)) far = k;
    }
    ASSERT_LT(far, regions.size());
    std::vector<MeasuredFeature> without = regions;
    without.erase(without.begin() + static_cast<long>(far));
    EXPECT_GE(scan_mismatch(sm, pose, without, 0.0), 6.0);
    // The nearest region widened over the far feature's echo masks it.
    std::size_t near = 0;
    for (std::size_t k = 0; k < without.size(); ++k)
      if (without[k].range_m < without[near].range_m) near = k;
    ASSERT_LT(without[near].range_m, regions[far].range_m - 0.2);
    const double spread =
        std::abs(wrap_angle(regions[far].bearing_rad - without[near].bearing_rad)) + 0.05;
    without[near].bearing_from_rad = wrap_angle(without[near].bearing_rad - spread);
    without[near].bearing_to_rad = wrap_angle(without[near].bearing_rad + spread);
    EXPECT_LT(scan_mismatch(sm, pose, without, 0.0), 6.0);
  }
}

// A wall echoes from where the incidence limit reaches it, also from a
// pose whose foot lies beyond its end (up to its distance times tan 15
// degrees there). In a hall too wide to hear, the robot stands beyond the
// ends of both inner faces of an L-shaped cabinet, 1.75 m from each and
// 0.35 m past their ends, and hears them and the L's inner corner, nothing
// else: the truth is the best hypothesis. (Proposals whose foot had to lie
// on the wall came no nearer than 0.33 m and 6 degrees here; the
// refinement still reached the truth from them in this empty hall, as it
// did not in many poses of the scanned buildings, docs/localization.md.)
TEST(GlobalLocalizer, AWallHeardBeyondItsEndProposesThePoseTogetherWithACorner) {
  Site site(parse_scenario(R"(units: m
map:
  boundary: [[0,0],[14,0],[14,16],[0,16]]
  obstacles: [[[5,7],[6.6,7],[6.6,7.2],[5.2,7.2],[5.2,8.6],[5,8.6]]]
robot: {start: [6.95, 8.95, 0], goal: [10, 3]}
sonar: {min_range: 0.127, max_range: 2.54, max_incidence: 15}
)",
                           "cabinet.yaml"));
  for (const double heading : {0.0, 70 * kDeg, -135 * kDeg}) {
    const Pose2 truth{6.95, 8.95, heading};
    site.robot.place(truth);
    const robot::Scan scan = robot::scan(site.robot);
    const std::vector<MeasuredFeature> measured = extract_features(scan, site.sc.localizer.rcd);
    // Two faces at 1.785 m (the ends' distance) and the corner at 2.47 m.
    ASSERT_EQ(measured.size(), 3u) << "heading " << heading / kDeg;
    int faces = 0;
    for (const MeasuredFeature& m : measured) faces += std::abs(m.range_m - 1.785) < 0.05;
    EXPECT_EQ(faces, 2);
    const std::vector<PoseHypothesis> h = site.g.propose(scan);
    ASSERT_FALSE(h.empty());
    EXPECT_TRUE(near(h.front(), truth))
        << "heading " << heading / kDeg << ": " << h.front().belief.mean.transpose();
  }
}

}  // namespace
}  // namespace sectornav::nav
