#include "run_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "draw.hpp"
#include "sectornav/robot/description.hpp"

namespace sectornav::tools {

namespace {

constexpr Rgb kTruth{0, 120, 0};

// The legend's column: what the frame leaves right of the map (drawn from a
// 24-pixel margin), at least kRunLegendPx.
double legend_px(const Canvas& c, const Scenario& sc) {
  const Box2 b = sc.map.bounds();
  const double map_px = 48.0 + (b.max.x - b.min.x) * c.scale_px_per_m();
  return std::max(kRunLegendPx, c.width_px() - map_px);
}
constexpr Rgb kOdometry{130, 130, 130};
constexpr Rgb kBelief{230, 110, 0};
constexpr Rgb kPath{20, 110, 220};
constexpr Rgb kSubgoal{190, 0, 190};
constexpr Rgb kMatched{0, 170, 60};
constexpr Rgb kUnmatched{40, 70, 200};
constexpr Rgb kUnknown{220, 40, 40};
constexpr Rgb kGhost{200, 0, 200};
constexpr Rgb kNoEcho{200, 200, 200};
constexpr Rgb kEcho{20, 20, 20};
constexpr Rgb kMover{250, 190, 120};   // a moving obstacle, filled (outlined like the unknown ones)
constexpr Rgb kEvidence{150, 90, 40};  // the obstacle layer's confirmed cells

Pose2 lerp(const Pose2& a, const Pose2& b, double f) {
  return {a.x_m + (b.x_m - a.x_m) * f, a.y_m + (b.y_m - a.y_m) * f,
          wrap_angle(a.heading_rad + wrap_angle(b.heading_rad - a.heading_rad) * f)};
}

Ring placed(const Ring& footprint, const Pose2& p) {
  Ring out;
  for (const Vec2 v : footprint) out.push_back(robot::compose(p, {v.x, v.y, 0.0}).position());
  return out;
}

// A small arrow for a pose: a triangle pointing along the heading.
Ring arrow(const Pose2& p, double size_m) {
  return placed({{size_m, 0.0}, {-0.6 * size_m, 0.5 * size_m}, {-0.6 * size_m, -0.5 * size_m}}, p);
}

std::string in_unit(double m, const Scenario& sc, int precision = 1) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f %s", precision, m / sc.unit_m(), unit_name(sc.units));
  return buf;
}

}  // namespace

RunTimeline::RunTimeline(const nav::RunRecord& rec, double k) : rec_(rec), k_(k) {
  for (const nav::TrailPoint& t : rec.trail)
    samples_.push_back({t.t_s, t.believed, t.odometry, t.true_pose, t.ellipse});
  // While a scan turns, the readings' odometry tells the heading; the belief
  // and the truth turn with it about their poses at the scan's start.
  for (const nav::IterationRecord& it : rec.iterations) {
    if (!it.scanned) continue;
    for (const robot::ScanReading& r : it.scan.readings) {
      const Pose2 rel = robot::between(it.scan.start, r.reading.odometry);
      Sample s;
      s.t_s = r.reading.t_s;
      s.odometry = r.reading.odometry;
      s.believed = robot::compose(it.belief_at_scan.pose(), rel);
      if (it.true_at_scan) s.truth = robot::compose(*it.true_at_scan, rel);
      s.ellipse = it.belief_at_scan.ellipse(k_);
      samples_.push_back(s);
    }
  }
  std::stable_sort(samples_.begin(), samples_.end(),
                   [](const Sample& a, const Sample& b) { return a.t_s < b.t_s; });
}

RunTimeline::Sample RunTimeline::at(double t) const {
  if (samples_.empty()) return {};
  if (t <= samples_.front().t_s) return samples_.front();
  if (t >= samples_.back().t_s) return samples_.back();
  const auto it = std::upper_bound(samples_.begin(), samples_.end(), t,
                                   [](double v, const Sample& s) { return v < s.t_s; });
  const Sample& b = *it;
  const Sample& a = *(it - 1);
  const double f = b.t_s > a.t_s ? (t - a.t_s) / (b.t_s - a.t_s) : 1.0;
  Sample s = f < 0.5 ? a : b;
  s.t_s = t;
  s.believed = lerp(a.believed, b.believed, f);
  s.odometry = lerp(a.odometry, b.odometry, f);
  if (a.truth && b.truth) s.truth = lerp(*a.truth, *b.truth, f);
  return s;
}

std::vector<const RunTimeline::Sample*> RunTimeline::until(double t) const {
  std::vector<const Sample*> out;
  for (const Sample& s : samples_) {
    if (s.t_s > t) break;
    out.push_back(&s);
  }
  return out;
}

int RunTimeline::iteration_at(double t) const {
  int k = -1;
  for (std::size_t i = 0; i < rec_.iterations.size(); ++i)
    if (rec_.iterations[i].t_start_s <= t) k = static_cast<int>(i);
  return k;
}

void draw_scale_bar(Canvas& c, const Scenario& sc, double x0, double y) {
  const double unit = sc.unit_m();
  double len_units = 1.0;
  while (len_units * unit * c.scale_px_per_m() < 40) len_units *= 10;
  while (len_units * unit * c.scale_px_per_m() > 120) len_units /= 2;
  const double px = len_units * unit * c.scale_px_per_m();
  c.screen_rect(x0, y, px, 4, {0, 0, 0});
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g %s", len_units, unit_name(sc.units));
  c.screen_text(x0, y + 8, buf, {0, 0, 0}, 12);
}

void draw_run_background(Canvas& c, const Scenario& sc, const sectors::SectorMap& sm,
                         const nav::Roadmap& rm, const SceneOptions& o) {
  const std::size_t vmax = std::max<std::size_t>(1, sm.max_visibility_number());
  if (o.sectors) {
    for (const sectors::Sector& s : sm.sectors()) {
      std::vector<Ring> rings{s.polygon.outer};
      rings.insert(rings.end(), s.polygon.holes.begin(), s.polygon.holes.end());
      const Rgb v = visibility_color(s.visibility_number(), vmax);
      // Pale tints, so that the run stays readable on top.
      c.fill(rings,
             {std::uint8_t(155 + v.r * 100 / 255), std::uint8_t(155 + v.g * 100 / 255),
              std::uint8_t(155 + v.b * 100 / 255)},
             1.0);
    }
  }
  if (o.roadmap)
    for (const auto& [a, b] : rm.edges())
      c.line({rm.nodes()[a].position, rm.nodes()[b].position}, false, {222, 222, 230}, 1.0);
  for (std::size_t k = 0; k < sc.map.obstacle_count(); ++k)
    c.fill({sc.map.obstacle(k)}, {90, 90, 90}, 1.0);
  for (const Ring& r : sc.map.rings()) c.line(r, true, {0, 0, 0}, 2);
  if (!o.hardware)
    for (const UnknownObstacle& u : sc.world.unknown_obstacles) {
      if (u.shape == UnknownObstacle::Shape::Circle)
        c.circle(u.center, u.radius_m, {235, 160, 160}, 0);
      else
        c.fill({u.polygon}, {235, 160, 160}, 1.0);
    }
  const double mark = 6.0 / c.scale_px_per_m();
  c.circle(sc.robot.start.position(), mark, {0, 140, 0}, 2);
  c.circle(sc.robot.goal, mark * 1.4, {220, 120, 0}, 2);
  c.circle(sc.robot.goal, mark * 0.4, {220, 120, 0}, 0);
}

void draw_run_legend(Canvas& c, const Scenario& sc, const sectors::SectorMap& sm,
                     const SceneOptions& o) {
  const std::size_t vmax = std::max<std::size_t>(1, sm.max_visibility_number());
  // The column is cleared first: beams and ghosts may reach past the map.
  c.screen_rect(c.width_px() - legend_px(c, sc) + 4, 0, legend_px(c, sc) - 4, c.height_px(),
                {255, 255, 255});
  const double x0 = c.width_px() - legend_px(c, sc) + 12;
  double y = 16.0 * 7 + 14;
  const auto item = [&](Rgb col, const std::string& s, bool swatch = false) {
    if (swatch)
      c.screen_rect(x0, y + 2, 16, 10, col);
    else
      c.screen_rect(x0, y + 6, 16, 3, col);
    c.screen_text(x0 + 24, y, s, {0, 0, 0}, 12);
    y += 17;
  };
  if (o.truth) {
    item(kTruth, "true footprint and trail");
    item(kOdometry, "odometry pose and trail");
  }
  item(kBelief, "belief, 3-sigma ellipse");
  item(kPath, "path");
  item(kSubgoal, "subgoal");
  item(kMatched, "echo: matched feature");
  if (!o.hardware) {
    item(kUnmatched, "echo: feature, unmatched");
    item(kUnknown, "echo: unknown obstacle");
    item(kGhost, "echo: ghost");
  } else {
    item(kEcho, "echo");
  }
  item(kNoEcho, "no echo");
  if (!o.hardware) item({235, 160, 160}, "unknown obstacle", true);
  if (!o.hardware && !sc.world.movers.empty()) item(kMover, "moving obstacle", true);
  item({200, 40, 40}, "bump");
  item(kEvidence, "obstacle evidence (sonar)", true);
  if (o.sectors) {
    y += 6;
    c.screen_text(x0, y, "sectors by visibility number", {0, 0, 0}, 12);
    y += 17;
    const auto hist = sm.visibility_histogram();
    double x = x0;
    for (std::size_t k = 0; k < hist.size(); ++k) {
      if (hist[k] == 0) continue;
      const Rgb v = visibility_color(k, vmax);
      c.screen_rect(x, y, 16, 12,
                    {std::uint8_t(155 + v.r * 100 / 255), std::uint8_t(155 + v.g * 100 / 255),
                     std::uint8_t(155 + v.b * 100 / 255)});
      c.screen_text(x + 3, y + 14, std::to_string(k), {0, 0, 0}, 10);
      x += 19;
    }
    y += 34;
  }
  draw_scale_bar(c, sc, x0, y + 6);
}

void draw_run_frame(Canvas& c, const Scenario& sc, const nav::RunRecord& rec, const RunTimeline& tl,
                    double t, const Ring& footprint, const SceneOptions& o) {
  const RunTimeline::Sample now = tl.at(t);
  const int k = tl.iteration_at(t);
  const nav::IterationRecord* it = k >= 0 ? &rec.iterations[static_cast<std::size_t>(k)] : nullptr;

  for (const nav::BlockedSpot& s : rec.blocked)
    if (s.t_s <= t && t < s.forgotten_s) c.circle(s.center, s.radius_m, {200, 40, 40}, 2);

  // What the obstacle layer held when the current cycle planned.
  if (it)
    for (const Vec2& cell : it->obstacles) c.circle(cell, it->obstacle_radius_m, kEvidence, 0);

  // Movers where their paths put them at t (their motion is a function of
  // time: kinematic bodies that nothing pushes).
  if (!o.hardware)
    for (const Mover& m : sc.world.movers) {
      if (m.shape == UnknownObstacle::Shape::Circle) {
        c.circle(m.position_at(t), m.radius_m, kMover, 0);
        c.circle(m.position_at(t), m.radius_m, {200, 40, 40}, 2);
      } else {
        c.fill({m.polygon_at(t)}, kMover, 1.0);
        c.line(m.polygon_at(t), true, {200, 40, 40}, 2);
      }
    }

  if (it && !it->path.points.empty()) {
    c.line(it->path.points, false, kPath, 2);
    c.circle(it->subgoal.point, 5.0 / c.scale_px_per_m(), kSubgoal, 0);
  }

  // Trails.
  std::vector<Vec2> truth, odo, believed;
  for (const RunTimeline::Sample* s : tl.until(t)) {
    if (s->truth) truth.push_back(s->truth->position());
    odo.push_back(s->odometry.position());
    believed.push_back(s->believed.position());
  }
  if (o.truth) {
    truth.push_back(now.truth ? now.truth->position() : now.believed.position());
    c.line(odo, false, kOdometry, 1);
    c.line(truth, false, kTruth, 2);
  }
  c.line(believed, false, kBelief, 1);

  // The current scan's beams, in the frame of its localization (or prior).
  std::string status =
      it ? "driving to subgoal (" + std::string(nav::reason_name(it->subgoal.reason)) + ")"
         : "starting";
  if (it && it->scanned && !it->scan.readings.empty() &&
      it->scan.readings.front().reading.t_s <= t) {
    const bool ok = it->localization.kind != nav::LocalizationKind::Failed;
    const Pose2 frame = ok ? it->localization.belief.pose() : it->belief_at_scan.pose();
    std::set<int> matched;
    for (const nav::Match& m : it->localization.matches)
      matched.insert(static_cast<int>(m.feature));
    bool done = true;
    for (const robot::ScanReading& r : it->scan.readings) {
      if (r.reading.t_s > t) {
        done = false;
        break;
      }
      const Pose2 o_pose = robot::compose(
          frame, robot::between(it->scan.start, {r.origin.x, r.origin.y, r.bearing_rad}));
      const Vec2 from = o_pose.position();
      const Vec2 dir{std::cos(o_pose.heading_rad), std::sin(o_pose.heading_rad)};
      Rgb col = kEcho;
      if (r.reading.truth) {
        switch (r.reading.truth->source) {
          case robot::EchoSource::Wall:
          case robot::EchoSource::Corner:
            col = matched.count(r.reading.truth->feature_id) ? kMatched : kUnmatched;
            break;
          case robot::EchoSource::UnknownObstacle:
            col = kUnknown;
            break;
          case robot::EchoSource::Ghost:
            col = kGhost;
            break;
          case robot::EchoSource::None:
            col = kNoEcho;
            break;
        }
      }
      if (r.reading.range_m) {
        const Vec2 hit = from + dir * *r.reading.range_m;
        c.line({from, hit}, false, col, 1);
        c.circle(hit, 2.5 / c.scale_px_per_m(), col, 0);
      } else {
        // No echo: a faint mark where the beam's range ends.
        c.circle(from + dir * sc.sonar.max_range_m, 2.0 / c.scale_px_per_m(), kNoEcho, 0);
      }
    }
    if (!done)
      status = "scanning";
    else
      status = std::string("localization ") + nav::kind_name(it->localization.kind) + ", " +
               std::to_string(it->localization.matches.size()) + " matches";
  }

  // Robot: true footprint, odometry arrow, belief and its ellipse.
  const double arrow_m = 12.0 / c.scale_px_per_m();
  if (o.truth && now.truth) {
    c.fill({placed(footprint, *now.truth)}, {170, 215, 170}, 1.0);
    c.line(placed(footprint, *now.truth), true, kTruth, 2);
    c.fill({arrow(*now.truth, arrow_m)}, kTruth, 1.0);
    c.fill({arrow(now.odometry, arrow_m * 0.8)}, kOdometry, 1.0);
  }
  c.line(now.ellipse.outer_polygon(48), true, kBelief, 2);
  c.fill({arrow(now.believed, arrow_m)}, kBelief, 1.0);

  draw_run_legend(c, sc, *o.sectors_map, o);

  // Heads-up lines.
  char buf[256];
  const double to_goal = norm(now.believed.position() - sc.robot.goal);
  std::vector<std::pair<std::string, Rgb>> lines;
  std::snprintf(buf, sizeof buf, "t %.1f s, iteration %d of %zu", t, k + 1, rec.iterations.size());
  lines.emplace_back(buf, Rgb{0, 0, 0});
  lines.emplace_back(status, Rgb{0, 0, 0});
  lines.emplace_back("believed " + in_unit(to_goal, sc) + " from the goal", Rgb{0, 0, 0});
  if (now.truth)
    lines.emplace_back("true error of the belief " +
                           in_unit(norm(now.believed.position() - now.truth->position()), sc, 2),
                       Rgb{0, 0, 0});
  if (t >= tl.end_s() - 1e-9)
    lines.emplace_back(std::string(rec.reached ? "reached: " : "not reached: ") + rec.reason,
                       rec.reached ? Rgb{0, 120, 0} : Rgb{190, 0, 0});
  // Each line wrapped to the column, as measured by the canvas; seven at most.
  constexpr std::size_t kLines = 7;
  const double x0 = c.width_px() - legend_px(c, sc) + 12;
  const double column = c.width_px() - 6 - x0;
  c.screen_rect(x0 - 6, 4, legend_px(c, sc) - 8, 16.0 * kLines + 4, {255, 255, 255});
  std::size_t row = 0;
  for (const auto& [text, colour] : lines) {
    for (const std::string& part : wrap_text(c, text, column, 12)) {
      if (row == kLines) return;
      c.screen_text(x0, 6 + 16.0 * static_cast<double>(row++), part, colour, 12);
    }
  }
}

std::vector<std::string> wrap_text(const Canvas& c, const std::string& text, double width_px,
                                   double height_px) {
  std::vector<std::string> out;
  std::string rest = text;
  auto fits = [&](const std::string& s) {
    return c.screen_text_width_px(s, height_px) <= width_px;
  };
  while (!rest.empty()) {
    if (fits(rest)) {
      out.push_back(rest);
      break;
    }
    // The longest prefix that fits, ended at a space when there is one.
    std::size_t n = 1;
    while (n < rest.size() && fits(rest.substr(0, n + 1))) ++n;
    const std::size_t space = rest.rfind(' ', n);
    const std::size_t cut = space != std::string::npos && space > 0 ? space : n;
    out.push_back(rest.substr(0, cut));
    rest = rest.substr(cut);
    if (!rest.empty() && rest.front() == ' ') rest.erase(0, 1);
  }
  return out;
}

}  // namespace sectornav::tools
