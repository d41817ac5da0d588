#include "render/run_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "render/draw.hpp"
#include "sectornav/core/length_text.hpp"
#include "sectornav/core/ray_cast.hpp"
#include "sectornav/robot/description.hpp"

namespace sectornav::tools {

namespace {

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

namespace {

// Which echo class a reading falls in (the simulator's labels; none on hardware).
enum class EchoClass { Matched, Unmatched, Unknown, Ghost, None, Unlabelled };

EchoClass echo_class(const robot::ScanReading& r, const std::set<int>& matched,
                     const sim::EchoLog* echoes) {
  if (!r.reading.range_m) return EchoClass::None;
  const std::optional<sim::EchoTruth> truth =
      echoes ? echoes->find(r.reading) : std::optional<sim::EchoTruth>{};
  if (!truth) return EchoClass::Unlabelled;
  switch (truth->source) {
    case sim::EchoSource::Wall:
    case sim::EchoSource::Corner:
      return matched.count(truth->feature_id) ? EchoClass::Matched : EchoClass::Unmatched;
    case sim::EchoSource::UnknownObstacle:
      return EchoClass::Unknown;
    case sim::EchoSource::Ghost:
      return EchoClass::Ghost;
    case sim::EchoSource::None:
      return EchoClass::Unlabelled;
  }
  return EchoClass::Unlabelled;
}

Rgb echo_colour(EchoClass e) {
  switch (e) {
    case EchoClass::Matched:
      return style::kEchoMatched;
    case EchoClass::Unmatched:
      return style::kEchoUnmatched;
    case EchoClass::Unknown:
      return style::kEchoUnknown;
    case EchoClass::Ghost:
      return style::kEchoGhost;
    case EchoClass::None:
      return style::kNoEcho;
    case EchoClass::Unlabelled:
      return style::kEcho;
  }
  return style::kEcho;
}

std::set<int> matched_features(const nav::IterationRecord& it) {
  std::set<int> out;
  for (const nav::Match& m : it.localization.matches) out.insert(static_cast<int>(m.feature));
  return out;
}

// The frame in which a scan's beams are drawn: its localization, else its prior.
Pose2 scan_frame(const nav::IterationRecord& it) {
  return it.localization.kind != nav::LocalizationKind::Failed ? it.localization.belief.pose()
                                                               : it.belief_at_scan.pose();
}

}  // namespace

std::vector<style::LegendEntry> run_legend(const Scenario& sc, const nav::RunRecord& rec,
                                           const SceneOptions& o) {
  using style::Glyph;
  std::vector<style::LegendEntry> e;
  if (o.truth) {
    e.push_back({"true footprint and trail", style::kTruth, Glyph::Line});
    e.push_back({"odometry pose and trail", style::kOdometry, Glyph::Line});
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "belief, %g-sigma ellipse", sc.localizer.k);
  e.push_back({buf, style::kBelief, Glyph::Ring});
  bool path = false;
  std::set<EchoClass> echoes;
  bool evidence = false;
  for (const nav::IterationRecord& it : rec.iterations) {
    path = path || !it.path.points.empty();
    evidence = evidence || !it.obstacles.empty();
    if (!it.scanned) continue;
    const std::set<int> matched = matched_features(it);
    for (const robot::ScanReading& r : it.scan.readings)
      echoes.insert(echo_class(r, matched, o.echoes));
  }
  if (path) {
    e.push_back({"path", style::kPath, Glyph::ThickLine});
    e.push_back({"subgoal", style::kSubgoal, Glyph::Subgoal});
  }
  e.push_back({"start (heading)", style::kStart, Glyph::Start});
  e.push_back({"goal", style::kGoal, Glyph::Goal});
  const std::pair<EchoClass, const char*> names[] = {
      {EchoClass::Matched, "echo: matched feature"},
      {EchoClass::Unmatched, "echo: feature, not matched"},
      {EchoClass::Unknown, "echo: object the map lacks"},
      {EchoClass::Ghost, "echo: ghost (multipath)"},
      {EchoClass::Unlabelled, "echo"},
      {EchoClass::None, "beam without an echo"}};
  for (const auto& [cls, name] : names)
    if (echoes.count(cls))
      e.push_back({name, echo_colour(cls), cls == EchoClass::None ? Glyph::Tick : Glyph::Dot});
  if (!o.hardware && !sc.world.unknown_obstacles.empty())
    e.push_back({"object the map lacks", style::kUnknownFill, Glyph::Swatch});
  if (!o.hardware && !sc.world.movers.empty())
    e.push_back({"moving obstacle", style::kMoverFill, Glyph::Swatch});
  if (!rec.blocked.empty()) e.push_back({"bumped, blocked spot", style::kBump, Glyph::Ring});
  if (evidence) e.push_back({"obstacle evidence (sonar)", style::kEvidence, Glyph::Square});
  return e;
}

double run_legend_x(const Canvas& c, const Scenario& sc) {
  const double map_right = c.to_screen({sc.map.bounds().max.x, sc.map.bounds().min.y}).x;
  return std::min(c.width_px() - kRunLegendPx, map_right + 24) + 12;
}

void draw_run_background(Canvas& c, const Scenario& sc, const sectors::SectorMap& sm,
                         const nav::Roadmap& rm, const SceneOptions& o) {
  if (o.sectors) draw_sectors(c, sm, true);
  if (o.roadmap)
    for (const auto& [a, b] : rm.edges())
      c.line({rm.nodes()[a].position, rm.nodes()[b].position}, false,
             style::mix(style::kRoadmap, style::kPaper, 0.4), 1.0);
  draw_map(c, sc, !o.hardware);
  const style::Layout l = style::Layout::for_height(c.height_px());
  style::draw_start(c, sc.robot.start, l.row_px);
  style::draw_goal(c, sc.robot.goal, sc.robot.goal_heading_rad, l.row_px);
}

namespace {

// The height the legend below the heads-up lines takes with layout `l`.
double legend_height(std::size_t entries, bool sectors, const style::Layout& l) {
  double h = l.row_px * 0.5 + static_cast<double>(entries) * l.row_px;
  if (sectors) h += l.row_px * 0.4 + l.row_px + l.row_px * 0.8 + l.text_px + 6;
  return h + l.row_px * 0.3 + 8 + l.text_px + 4;
}

void draw_run_legend(Canvas& c, const Scenario& sc, const std::vector<style::LegendEntry>& legend,
                     const std::vector<bool>& shown, const sectors::SectorMap& sm,
                     const SceneOptions& o, double y, const style::Layout& l) {
  const double x0 = run_legend_x(c, sc);
  y = style::draw_legend(c, x0, y, legend, l, c.width_px() - x0 - 6, &shown);
  if (o.sectors) {
    y += l.row_px * 0.4;
    style::column_text(c, x0, y, "sectors by visibility number", style::kText,
                       c.width_px() - x0 - 6, l.text_px);
    y += l.row_px;
    const auto hist = sm.visibility_histogram();
    y = style::draw_visibility_scale(c, x0, y, c.width_px() - x0 - 8, true, &hist, l);
  }
  draw_scale_bar(c, sc, x0, y + l.row_px * 0.3, l);
}

}  // namespace

std::vector<style::LegendEntry> draw_run_frame(Canvas& c, const Scenario& sc,
                                               const nav::RunRecord& rec, const RunTimeline& tl,
                                               double t, const Ring& footprint,
                                               const SceneOptions& o) {
  const style::Layout big = style::Layout::for_height(c.height_px());
  const RunTimeline::Sample now = tl.at(t);
  const int k = tl.iteration_at(t);
  const nav::IterationRecord* it = k >= 0 ? &rec.iterations[static_cast<std::size_t>(k)] : nullptr;
  // The meanings this frame draws, by their colour (one per legend entry):
  // the legend shows those and leaves the others' rows empty.
  std::vector<Rgb> drawn{style::kBelief, style::kStart, style::kGoal};
  const auto mark = [&](Rgb col) { drawn.push_back(col); };
  if (!o.hardware && !sc.world.unknown_obstacles.empty()) mark(style::kUnknownFill);

  for (const nav::BlockedSpot& s : rec.blocked)
    if (s.t_s <= t && t < s.forgotten_s) {
      c.circle(s.center, s.radius_m, style::kBump, 2);
      mark(style::kBump);
    }

  // What the obstacle layer held when the current cycle planned: small squares.
  if (it && !it->obstacles.empty()) mark(style::kEvidence);
  if (it)
    for (const Vec2& cell : it->obstacles) {
      const double h = it->obstacle_radius_m * 0.7;
      c.fill({{cell + Vec2{-h, -h}, cell + Vec2{h, -h}, cell + Vec2{h, h}, cell + Vec2{-h, h}}},
             style::kEvidence, 1.0);
    }

  // Movers where their paths put them at t (their motion is a function of
  // time: kinematic bodies that nothing pushes).
  if (!o.hardware)
    for (const sim::Mover& m : sc.world.movers) {
      mark(style::kMoverFill);
      if (m.shape == sim::UnknownObstacle::Shape::Circle) {
        c.circle(m.position_at(t), m.radius_m, style::kMoverFill, 0);
        c.circle(m.position_at(t), m.radius_m, style::kMoverEdge, 1.5);
      } else {
        c.fill({m.polygon_at(t)}, style::kMoverFill, 1.0);
        c.line(m.polygon_at(t), true, style::kMoverEdge, 1.5);
      }
    }

  if (it && !it->path.points.empty()) {
    // Wider than the trails drawn over it, so that it shows beside them.
    c.line(it->path.points, false, style::kPath, 4);
    mark(style::kPath);
    mark(style::kSubgoal);
  }

  // Trails.
  std::vector<Vec2> truth, odo, believed;
  for (const RunTimeline::Sample* s : tl.until(t)) {
    if (s->truth) truth.push_back(s->truth->position());
    odo.push_back(s->odometry.position());
    believed.push_back(s->believed.position());
  }
  if (o.truth) {
    mark(style::kOdometry);
    truth.push_back(now.truth ? now.truth->position() : now.believed.position());
    c.line(odo, false, style::kOdometry, 1);
    c.line(truth, false, style::kTruth, 2);
  }
  c.line(believed, false, style::kBelief, 1);

  // The current scan's beams (thin, neutral; the dot at the echo carries
  // its class), in the frame of its localization (or prior), each cut at its
  // echo and at the first wall of the map: an echo that the
  // frame puts more than 5 cm behind a wall is drawn only up to the wall,
  // without its dot.
  std::string status =
      it ? "driving to subgoal (" + std::string(nav::reason_name(it->subgoal.reason)) + ")"
         : "starting";
  const Box2 box = sc.map.bounds();
  if (it && it->scanned && !it->scan.readings.empty() &&
      it->scan.readings.front().reading.t_s <= t) {
    const Pose2 frame = scan_frame(*it);
    const std::set<int> matched = matched_features(*it);
    const double dot = 2.6 / c.scale_px_per_m();
    bool done = true;
    for (const robot::ScanReading& r : it->scan.readings) {
      if (r.reading.t_s > t) {
        done = false;
        break;
      }
      const Pose2 o_pose = robot::compose(
          frame, robot::between(it->scan.start, {r.origin.x, r.origin.y, r.bearing_rad}));
      const Vec2 from = o_pose.position();
      if (!box.contains(from)) continue;
      const Vec2 dir{std::cos(o_pose.heading_rad), std::sin(o_pose.heading_rad)};
      const EchoClass cls = echo_class(r, matched, o.echoes);
      const Rgb col = echo_colour(cls);
      const double reach = r.reading.range_m ? *r.reading.range_m : sc.sonar.max_range_m;
      const std::optional<double> wall = ray_cast(sc.map.rings(), from, dir, reach);
      // An echo at most this far behind the wall is the wall's, heard with
      // range noise from a pose a little off: its dot is drawn.
      constexpr double kBehindWallM = 0.05;
      if (r.reading.range_m) {
        const double end = wall ? std::min(*wall, reach) : reach;
        c.line({from, from + dir * end}, false, style::kBeam, 1);
        if (!wall || *wall >= reach - kBehindWallM) {
          c.circle(from + dir * reach, dot, col, 0);
          mark(col);
          if (cls == EchoClass::Ghost) c.circle(from + dir * reach, dot, {60, 60, 60}, 1);
        }
      } else {
        // No echo: a faint short tick along the beam, inside the free space.
        const double len = std::min(0.18, wall ? *wall : 0.18);
        if (len > 0.03) {
          c.line({from + dir * 0.03, from + dir * len}, false, col, 2);
          mark(col);
        }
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
    mark(style::kTruth);
    c.fill({placed(footprint, *now.truth)}, style::kTruthFill, 1.0);
    c.line(placed(footprint, *now.truth), true, style::kTruth, 2);
    c.fill({arrow(*now.truth, arrow_m)}, style::kTruth, 1.0);
  }
  c.line(now.ellipse.outer_polygon(48), true, style::kBelief, 2);
  c.fill({arrow(now.believed, arrow_m)}, style::kBelief, 1.0);
  // Odometry's arrow smaller, on top: until the first localization it is
  // where the belief is.
  if (o.truth) c.fill({arrow(now.odometry, arrow_m * 0.55)}, style::kOdometry, 1.0);
  // The subgoal on top of the robot and the path, so that it is always seen.
  if (it && !it->path.points.empty()) style::draw_subgoal(c, it->subgoal.point, big.row_px * 0.85);

  // The right-hand column (cleared first: what reached past the map stops
  // at its edge), the title above the map.
  const double x0 = run_legend_x(c, sc);
  c.screen_rect(x0 - 8, 0, c.width_px() - x0 + 8, c.height_px(), style::kPaper);
  c.screen_rect(0, 0, c.width_px(), style::kTitlePx, style::kPaper);
  if (!o.title.empty()) style::draw_title(c, o.title, c.width_px() - 30, big);

  // Heads-up lines.
  char buf[256];
  const double to_goal = norm(now.believed.position() - sc.robot.goal);
  std::vector<std::pair<std::string, Rgb>> lines;
  std::snprintf(buf, sizeof buf, "t %.1f s, iteration %d/%zu", t, k + 1, rec.iterations.size());
  lines.emplace_back(buf, style::kText);
  lines.emplace_back(status, style::kText);
  lines.emplace_back("goal " + format_length(to_goal, sc.units, -1) + " away (belief)",
                     style::kText);
  if (now.truth)
    lines.emplace_back(
        "belief's true error " +
            format_length(norm(now.believed.position() - now.truth->position()), sc.units),
        style::kText);
  if (t >= tl.end_s() - 1e-9)
    lines.emplace_back(std::string(rec.reached ? "reached: " : "not reached: ") + rec.reason,
                       rec.reached ? Rgb{0, 110, 60} : Rgb{170, 0, 0});
  // Each line wrapped to the column, as measured by the canvas; seven at most.
  // The column's text is made smaller where the frame is too low for it.
  constexpr std::size_t kLines = 7;
  const double column = c.width_px() - 8 - x0;
  const auto wrapped = [&](const style::Layout& l) {
    std::vector<std::pair<std::string, Rgb>> out;
    for (const auto& [text, colour] : lines)
      for (const std::string& part : wrap_text(c, text, column, l.text_px))
        if (out.size() < kLines) out.emplace_back(part, colour);
    return out;
  };
  const std::vector<style::LegendEntry> legend = run_legend(sc, rec, o);
  const style::Layout l = style::fitting_layout(
      c.height_px(), c.height_px() - style::kTitlePx - 4, [&](const style::Layout& f) {
        return static_cast<double>(wrapped(f).size()) * f.text_px * 1.3 +
               legend_height(legend.size(), o.sectors, f);
      });
  double y = style::kTitlePx + 4;
  for (const auto& [part, colour] : wrapped(l)) {
    c.screen_text(x0, y, part, colour, l.text_px);
    y += l.text_px * 1.3;
  }
  // A row for what the frame drew and what can still be seen of it (the
  // robot standing on the start hides it, the goal at the end).
  std::vector<Rgb> colours;
  for (const style::LegendEntry& e : legend) colours.push_back(e.colour);
  const std::vector<bool> visible =
      c.colours_present(colours, 0, style::kTitlePx, x0 - 8, c.height_px());
  std::vector<bool> shown;
  std::vector<style::LegendEntry> out;
  for (std::size_t i = 0; i < legend.size(); ++i) {
    const Rgb e = legend[i].colour;
    const bool here = visible[i] && std::any_of(drawn.begin(), drawn.end(), [&](Rgb d) {
                        return d.r == e.r && d.g == e.g && d.b == e.b;
                      });
    shown.push_back(here);
    if (here) out.push_back(legend[i]);
  }
  draw_run_legend(c, sc, legend, shown, *o.sectors_map, o, y + l.row_px * 0.5, l);
  return out;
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
