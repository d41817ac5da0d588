// The pictures guarded by what can be measured in them: legend colours that
// differ (also for colour-blind viewers, by an independent simulation), every
// legend entry drawn in the frames, beams that end at their echo and at the
// map's walls, text that stays inside the picture.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "backends/robots.hpp"
#include "backends/run_exec.hpp"
#include "batch/run_stats.hpp"
#include "render/draw.hpp"
#include "render/opencv_canvas.hpp"
#include "render/run_scene.hpp"
#include "render/style.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/robot/description.hpp"
#include "sectornav/sectors/sector_map.hpp"

namespace sectornav::tools {
namespace {

Scenario scenario(const std::string& name) {
  return load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/" + name);
}

// Draws through an OpenCvCanvas and records what it was asked to draw.
class RecordingCanvas final : public Canvas {
 public:
  struct Stroke {
    std::vector<Vec2> points;
    Rgb colour;
  };
  struct Disc {
    Vec2 centre;
    double radius_m;
    Rgb colour;
  };
  struct TextBox {
    double x0, y0, x1, y1;
    std::string s;
  };
  explicit RecordingCanvas(OpenCvCanvas& c) : c_(c) {}
  std::vector<Stroke> strokes;
  std::vector<Disc> discs;
  std::vector<TextBox> texts;

  void fill(const std::vector<Ring>& rings, Rgb color, double opacity) override {
    c_.fill(rings, color, opacity);
  }
  void line(const std::vector<Vec2>& points, bool closed, Rgb color, double width_px) override {
    strokes.push_back({points, color});
    c_.line(points, closed, color, width_px);
  }
  void circle(Vec2 center, double radius_m, Rgb color, double width_px) override {
    discs.push_back({center, radius_m, color});
    c_.circle(center, radius_m, color, width_px);
  }
  void text(Vec2 at, const std::string& s, Rgb color, double height_px) override {
    const Vec2 p = c_.to_screen(at);
    const double w = c_.screen_text_width_px(s, height_px);
    texts.push_back({p.x - w / 2, p.y - height_px / 2, p.x + w / 2, p.y + height_px / 2, s});
    c_.text(at, s, color, height_px);
  }
  void screen_rect(double x, double y, double w, double h, Rgb color) override {
    c_.screen_rect(x, y, w, h, color);
  }
  void screen_text(double x, double y, const std::string& s, Rgb color, double height_px) override {
    texts.push_back({x, y, x + c_.screen_text_width_px(s, height_px), y + height_px, s});
    c_.screen_text(x, y, s, color, height_px);
  }
  void screen_polygon(const std::vector<Vec2>& p, Rgb color, double width_px) override {
    c_.screen_polygon(p, color, width_px);
  }
  void screen_circle(double x, double y, double r, Rgb color, double width_px) override {
    c_.screen_circle(x, y, r, color, width_px);
  }
  Vec2 to_screen(Vec2 p) const override { return c_.to_screen(p); }
  std::vector<bool> colours_present(const std::vector<Rgb>& colours, double x0, double y0,
                                    double x1, double y1) const override {
    return c_.colours_present(colours, x0, y0, x1, y1);
  }
  double screen_text_width_px(const std::string& s, double h) const override {
    return c_.screen_text_width_px(s, h);
  }
  double width_px() const override { return c_.width_px(); }
  double height_px() const override { return c_.height_px(); }
  double scale_px_per_m() const override { return c_.scale_px_per_m(); }

 private:
  OpenCvCanvas& c_;
};

// --- Colour vision, independently of the style's own reasoning ------------
// sRGB -> linear RGB -> (Machado, Oliveira & Fernandes 2009, severity 1.0)
// -> sRGB -> CIELAB (D65); distances are CIE76 Delta E.
using Lab = std::array<double, 3>;
double linear(double c) {
  c /= 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
double gamma(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return 255.0 * (c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055);
}
Lab lab(std::array<double, 3> rgb) {
  const double r = linear(rgb[0]), g = linear(rgb[1]), b = linear(rgb[2]);
  const double x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
  const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  const double z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
  const auto f = [](double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; };
  return {116 * f(y) - 16, 500 * (f(x) - f(y)), 200 * (f(y) - f(z))};
}
using Matrix = std::array<std::array<double, 3>, 3>;
const Matrix kDeutan{{{0.367322, 0.860646, -0.227968},
                      {0.280085, 0.672501, 0.047413},
                      {-0.011820, 0.042940, 0.968881}}};
const Matrix kProtan{{{0.152286, 1.052583, -0.204868},
                      {0.114503, 0.786281, 0.099216},
                      {-0.003882, -0.048116, 1.051998}}};
const Matrix kTritan{{{1.255528, -0.076749, -0.178779},
                      {-0.078411, 0.930809, 0.147602},
                      {0.004733, 0.691367, 0.303900}}};
Lab seen(Rgb c, const Matrix* m) {
  if (!m) return lab({double(c.r), double(c.g), double(c.b)});
  const std::array<double, 3> l{linear(c.r), linear(c.g), linear(c.b)};
  std::array<double, 3> out{};
  for (int i = 0; i < 3; ++i)
    out[i] = gamma((*m)[i][0] * l[0] + (*m)[i][1] * l[1] + (*m)[i][2] * l[2]);
  return lab(out);
}
double delta_e(const Lab& a, const Lab& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

bool same(Rgb a, Rgb b) {
  return a.r == b.r && a.g == b.g && a.b == b.b;
}

// A run with unknown obstacles (their echoes, the sonar evidence) and its record.
struct BoxRun {
  Scenario sc = scenario("corridor_boxes.yaml");
  RunOutcome r;
  sectors::SectorMap sm;
  BoxRun() : sm(sectors::SectorMap::build(sc.map, sc.sonar)) {
    sc.sim.seed = 3;
    r = execute_run(sc, BackendOptions{}, nullptr, false);
  }
};
const BoxRun& box_run() {
  static const BoxRun run;
  return run;
}

// Each picture's legend has one colour per entry, and all the legend colours
// of the run frames, the plan and the sectors PNG stay at least 7 Delta E
// apart for normal vision and for each simulated colour-vision deficiency.
TEST(Pictures, LegendColoursDifferAlsoForColourBlindViewers) {
  const BoxRun& b = box_run();
  SceneOptions o;
  o.sectors_map = &b.sm;
  o.echoes = b.r.echoes.get();
  const auto run = run_legend(b.sc, b.r.rec, o);
  // A scenario with movers adds their entry.
  Scenario people = scenario("office_people.yaml");
  people.navigator.max_iterations = 2;
  const RunOutcome pr = execute_run(people, BackendOptions{}, nullptr, false);
  SceneOptions with_people = o;
  with_people.echoes = pr.echoes.get();
  const auto with_movers = run_legend(people, pr.rec, with_people);
  OpenCvCanvas c(1300, 1000, b.sc.map.bounds(), 270, true, style::kTitlePx);
  const nav::Roadmap rm = build_roadmap(b.sc, b.sm);
  const auto plan = draw_plan_scene(c, b.sc, b.sm, rm, nullptr);
  const auto sectors = draw_sector_scene(c, b.sc, b.sm);

  std::vector<style::LegendEntry> all;
  for (const auto* legend : {&run, &with_movers, &plan, &sectors}) {
    ASSERT_GE(legend->size(), 4u);
    for (std::size_t i = 0; i < legend->size(); ++i)
      for (std::size_t j = i + 1; j < legend->size(); ++j)
        EXPECT_FALSE(same((*legend)[i].colour, (*legend)[j].colour))
            << (*legend)[i].label << " / " << (*legend)[j].label;
    for (const auto& e : *legend)
      if (std::none_of(all.begin(), all.end(), [&](const auto& a) { return a.label == e.label; }))
        all.push_back(e);
  }
  EXPECT_GE(all.size(), 15u);
  const std::pair<const Matrix*, const char*> vision[] = {
      {nullptr, "normal"}, {&kDeutan, "deutan"}, {&kProtan, "protan"}, {&kTritan, "tritan"}};
  for (const auto& [m, name] : vision)
    for (std::size_t i = 0; i < all.size(); ++i)
      for (std::size_t j = i + 1; j < all.size(); ++j) {
        if (same(all[i].colour, all[j].colour)) continue;  // one meaning in two pictures
        EXPECT_GE(delta_e(seen(all[i].colour, m), seen(all[j].colour, m)), 7.0)
            << all[i].label << " / " << all[j].label << " (" << name << " vision)";
      }
}

// A frame's legend shows exactly what can be seen of the run in it: every
// entry it shows has its exact colour in the frame's map part (every glyph
// has a filled part or a stroke of 2 px), the legend column has the glyphs of
// those entries and of no other, and every entry of the run's legend is shown
// by some frame (the start hidden under the robot at t = 0 is not).
TEST(Pictures, EveryLegendEntryIsDrawnInItsFrame) {
  const BoxRun& b = box_run();
  SceneOptions o;
  o.sectors_map = &b.sm;
  o.echoes = b.r.echoes.get();
  o.sectors = true;
  const RunTimeline tl(b.r.rec, b.sc.localizer.k);
  const auto legend = run_legend(b.sc, b.r.rec, o);
  OpenCvCanvas c(1280, 720, b.sc.map.bounds(), static_cast<int>(kRunLegendPx), true,
                 style::kTitlePx);
  const nav::Roadmap rm = build_roadmap(b.sc, b.sm);
  draw_run_background(c, b.sc, b.sm, rm, o);
  const cv::Mat background = c.image().clone();
  // Times: the start, the middle and end of every scan, mid-drive, the end.
  std::vector<double> times{tl.start_s(), tl.end_s()};
  for (const nav::IterationRecord& it : b.r.rec.iterations) {
    times.push_back(it.t_start_s + 2.0);
    if (it.scanned && !it.scan.readings.empty()) {
      times.push_back(it.scan.readings[it.scan.readings.size() / 2].reading.t_s);
      times.push_back(it.scan.readings.back().reading.t_s);
    }
  }
  const double map_right = run_legend_x(c, b.sc) - 8;
  std::set<std::string> ever;
  for (const double t : times) {
    c.set_image(background);
    const auto shown = draw_run_frame(c, b.sc, b.r.rec, tl, t, robot::amigobot().footprint, o);
    const cv::Mat& img = c.image();
    std::vector<bool> found(shown.size(), false);
    for (int y = style::kTitlePx; y < img.rows; ++y)
      for (int x = 0; x < static_cast<int>(map_right); ++x) {
        const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
        for (std::size_t i = 0; i < shown.size(); ++i)
          if (!found[i] && p[2] == shown[i].colour.r && p[1] == shown[i].colour.g &&
              p[0] == shown[i].colour.b)
            found[i] = true;
      }
    for (std::size_t i = 0; i < shown.size(); ++i) {
      EXPECT_TRUE(found[i]) << "the frame at t = " << t << " s shows '" << shown[i].label
                            << "' in its legend and draws none";
      ever.insert(shown[i].label);
    }
    // The legend column has the glyph of exactly the entries shown; the
    // others' rows are empty. (Neutral greys left out: the column's
    // anti-aliased text has every grey.)
    for (const auto& e : legend) {
      if (e.colour.r == e.colour.g && e.colour.g == e.colour.b) continue;
      bool in_column = false;
      for (int y = style::kTitlePx; y < img.rows && !in_column; ++y)
        for (int x = static_cast<int>(map_right) + 8; x < img.cols && !in_column; ++x) {
          const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
          in_column = p[2] == e.colour.r && p[1] == e.colour.g && p[0] == e.colour.b;
        }
      const bool is_shown = std::any_of(shown.begin(), shown.end(),
                                        [&](const auto& x) { return x.label == e.label; });
      EXPECT_EQ(in_column, is_shown) << "t = " << t << " s: '" << e.label << "'";
    }
  }
  for (const auto& e : legend) EXPECT_TRUE(ever.count(e.label)) << e.label << ": in no frame";
  // The run had what the test is about: echoes off the boxes, sonar evidence.
  const auto has = [&](const std::string& label) {
    return std::any_of(legend.begin(), legend.end(),
                       [&](const auto& e) { return e.label == label; });
  };
  EXPECT_TRUE(has("echo: object the map lacks"));
  EXPECT_TRUE(has("obstacle evidence (sonar)"));
  EXPECT_TRUE(has("subgoal"));
}

// Beams end at their echo and at the first wall of the map: with the scan's
// frame moved 0.14 m off (a poor localization), no beam crosses a wall, every
// beam lies inside the map's bounding box, every echo dot drawn is in the
// map's free space or at most 5 cm into a wall (range noise), some echoes lose their dot, and
// no-echo marks are short.
TEST(Pictures, BeamsEndAtTheirEchoAndAtTheWalls) {
  Scenario sc = scenario("paper_lab.yaml");
  RunOutcome r = execute_run(sc, BackendOptions{}, nullptr, false);
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  nav::IterationRecord* scanned = nullptr;
  for (nav::IterationRecord& it : r.rec.iterations)
    if (it.scanned && it.localization.kind != nav::LocalizationKind::Failed) scanned = &it;
  ASSERT_NE(scanned, nullptr);
  scanned->localization.belief.mean(0) += 0.12;
  scanned->localization.belief.mean(1) += 0.08;
  const double t = scanned->scan.readings.back().reading.t_s;

  OpenCvCanvas inner(1280, 720, sc.map.bounds(), static_cast<int>(kRunLegendPx), true,
                     style::kTitlePx);
  RecordingCanvas c(inner);
  SceneOptions o;
  o.sectors_map = &sm;
  o.echoes = r.echoes.get();
  const RunTimeline tl(r.rec, sc.localizer.k);
  draw_run_frame(c, sc, r.rec, tl, t, robot::amigobot().footprint, o);

  const Rgb echo[] = {style::kEchoMatched, style::kEchoUnmatched, style::kEchoUnknown,
                      style::kEchoGhost, style::kEcho};
  const auto is_beam = [&](Rgb col) {
    return same(col, style::kNoEcho) || same(col, style::kBeam);
  };
  const Box2 box = sc.map.bounds();
  int beams = 0, ticks = 0;
  for (const auto& s : c.strokes) {
    if (!is_beam(s.colour)) continue;
    ASSERT_EQ(s.points.size(), 2u);
    ++beams;
    for (const Vec2 p : s.points) {
      EXPECT_GE(p.x, box.min.x - 1e-9);
      EXPECT_LE(p.x, box.max.x + 1e-9);
      EXPECT_GE(p.y, box.min.y - 1e-9);
      EXPECT_LE(p.y, box.max.y + 1e-9);
    }
    // Shortened by a micrometre at each end: a beam may end on a wall.
    const Vec2 d = normalized(s.points[1] - s.points[0]) * 1e-6;
    for (const Ring& ring : sc.map.rings())
      for (std::size_t i = 0; i < ring.size(); ++i)
        EXPECT_FALSE(segments_intersect(s.points[0] + d, s.points[1] - d, ring[i],
                                        ring[(i + 1) % ring.size()]))
            << "a beam crosses a wall";
    if (same(s.colour, style::kNoEcho)) {
      ++ticks;
      EXPECT_LE(norm(s.points[1] - s.points[0]), 0.18);
    }
  }
  int echoes = 0;
  for (const robot::ScanReading& rd : scanned->scan.readings) echoes += rd.reading.range_m ? 1 : 0;
  int dots = 0;
  for (const auto& d : c.discs)
    if (std::any_of(std::begin(echo), std::end(echo), [&](Rgb e) { return same(d.colour, e); })) {
      ++dots;
      EXPECT_TRUE(sc.map.in_closed_free_space(d.centre) || sc.map.clearance(d.centre) <= 0.05);
    }
  EXPECT_EQ(beams, static_cast<int>(scanned->scan.readings.size()));
  EXPECT_GT(ticks, 0);
  EXPECT_GT(dots, echoes / 4);
  EXPECT_LT(dots, echoes) << "the moved frame put no echo behind a wall: nothing was cut";
}

void expect_inside(const RecordingCanvas& c, const std::string& what) {
  ASSERT_FALSE(c.texts.empty());
  for (const auto& t : c.texts) {
    EXPECT_GE(t.x0, 0) << what << ": '" << t.s << "'";
    EXPECT_GE(t.y0, 0) << what << ": '" << t.s << "'";
    EXPECT_LE(t.x1, c.width_px()) << what << ": '" << t.s << "'";
    EXPECT_LE(t.y1, c.height_px()) << what << ": '" << t.s << "'";
  }
}

// Every text of a frame (title, heads-up lines, legend, scale) and of the plan
// and sectors PNGs (feature ids too) lies inside the picture, at any size.
TEST(Pictures, TextStaysInsideThePicture) {
  const BoxRun& b = box_run();
  Scenario office = scenario("office_floor.yaml");
  const RunOutcome ro = execute_run(office, BackendOptions{}, nullptr, false);
  const sectors::SectorMap office_sm = sectors::SectorMap::build(office.map, office.sonar);
  const std::pair<const Scenario*, const RunOutcome*> runs[] = {{&b.sc, &b.r}, {&office, &ro}};
  for (const auto& [sc, r] : runs) {
    const sectors::SectorMap& sm = sc == &b.sc ? b.sm : office_sm;
    const RunTimeline tl(r->rec, sc->localizer.k);
    for (const auto& [w, h] : {std::pair{640, 360}, {1280, 720}, {1920, 1080}, {800, 800}}) {
      OpenCvCanvas inner(w, h, sc->map.bounds(), static_cast<int>(kRunLegendPx), true,
                         style::kTitlePx);
      RecordingCanvas c(inner);
      SceneOptions o;
      o.sectors_map = &sm;
      o.echoes = r->echoes.get();
      o.title = sc->name + ", sectors strategy, seed 1";
      draw_run_frame(c, *sc, r->rec, tl, tl.end_s(), robot::amigobot().footprint, o);
      expect_inside(c, sc->name + " frame " + std::to_string(w) + "x" + std::to_string(h));
    }
    for (const auto& [w, h] : {std::pair{1300, 1000}, {800, 600}}) {
      OpenCvCanvas inner(w, h, sc->map.bounds(), 270, true, style::kTitlePx);
      RecordingCanvas c(inner);
      draw_sector_scene(c, *sc, sm);
      expect_inside(c, sc->name + " sectors PNG");
      RecordingCanvas p(inner);
      const nav::Roadmap rm = build_roadmap(*sc, sm);
      const auto path = rm.plan(sc->robot.start.position(), sc->robot.goal);
      draw_plan_scene(p, *sc, sm, rm, path ? &*path : nullptr);
      expect_inside(p, sc->name + " plan PNG");
    }
  }
}

// A map with more features than its picture has room for ids (a 12 x 8 m
// hall with 96 small boxes, 392 features, drawn 800 x 600): the ids drawn
// keep apart, every feature is named at most once, and the legend says how
// many of them are (on the lab, with room, all but one).
TEST(Pictures, FeatureIdsThatWouldOverlapAreLeftOutAndCounted) {
  std::string yaml = "units: m\nmap:\n  boundary: [[0,0],[12,0],[12,8],[0,8]]\n  obstacles:\n";
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 8; ++j) {
      const double x = 0.4 + i, y = 0.4 + j;
      char box[160];
      std::snprintf(box, sizeof box, "    - [[%g,%g],[%g,%g],[%g,%g],[%g,%g]]\n", x, y, x + 0.2, y,
                    x + 0.2, y + 0.2, x, y + 0.2);
      yaml += box;
    }
  yaml +=
      "robot: {start: [0.2, 0.2, 0], goal: [11.8, 7.8]}\n"
      "sonar: {min_range: 0.1, max_range: 2.5, max_incidence: 15}\n";
  const Scenario boxes = parse_scenario(yaml, "boxes.yaml");
  const Scenario lab = scenario("paper_lab.yaml");
  for (const Scenario* sc : {&boxes, &lab}) {
    const sectors::SectorMap sm = sectors::SectorMap::build(sc->map, sc->sonar);
    OpenCvCanvas inner(800, 600, sc->map.bounds(), 270, true, style::kTitlePx);
    RecordingCanvas c(inner);
    draw_sector_scene(c, *sc, sm);
    // An id is drawn as nine texts, its halo and itself, at one place; keep
    // the last of each (itself). The ids are the numbers over the map (the
    // legend's column to its right has numbers too).
    const double map_right = c.to_screen(sc->map.bounds().max).x;
    const auto is_id = [&](const RecordingCanvas::TextBox& t) {
      return !t.s.empty() && std::all_of(t.s.begin(), t.s.end(), ::isdigit) && t.x0 < map_right;
    };
    std::map<std::string, RecordingCanvas::TextBox> ids;
    std::string fit;
    for (const RecordingCanvas::TextBox& t : c.texts) {
      if (is_id(t)) ids[t.s] = t;
      if (t.s.rfind("ids where they fit: ", 0) == 0) fit = t.s;
    }
    // Halo copies of one id stand 1.5 px apart: the same id twice in one
    // place counts once, elsewhere it would be a second label.
    for (const RecordingCanvas::TextBox& t : c.texts)
      if (is_id(t)) {
        EXPECT_LT(std::abs(t.x0 - ids[t.s].x0), 3.0) << sc->name << " id " << t.s;
      }
    for (auto a = ids.begin(); a != ids.end(); ++a)
      for (auto b = std::next(a); b != ids.end(); ++b) {
        const RecordingCanvas::TextBox &p = a->second, &q = b->second;
        EXPECT_FALSE(p.x0 < q.x1 && q.x0 < p.x1 && p.y0 < q.y1 && q.y0 < p.y1)
            << sc->name << ": ids " << a->first << " and " << b->first << " overlap";
      }
    const std::size_t n = sm.features().size();
    if (sc == &boxes) {
      EXPECT_EQ(n, 8u + 96u * 4u);  // the hall's 4 walls and 4 corners, each box's 4 walls
      EXPECT_LT(ids.size(), n);
      EXPECT_GT(ids.size(), 30u);
    } else {
      EXPECT_GE(ids.size(), n - 1);
    }
    if (ids.size() < n)
      EXPECT_EQ(fit,
                "ids where they fit: " + std::to_string(ids.size()) + " of " + std::to_string(n));
    else
      EXPECT_TRUE(fit.empty());
  }
}

// The sector scale is fixed across scenarios, ordered in lightness (viridis),
// and its tint keeps neighbouring numbers apart.
TEST(Pictures, TheSectorScaleIsFixedAndOrdered) {
  for (std::size_t k = 2; k <= style::kMaxVisibility; ++k) {
    EXPECT_GT(seen(style::visibility(k), nullptr)[0], seen(style::visibility(k - 1), nullptr)[0]);
    EXPECT_GE(delta_e(seen(style::visibility_tint(k), nullptr),
                      seen(style::visibility_tint(k - 1), nullptr)),
              4.0);
  }
  EXPECT_TRUE(same(style::visibility(40), style::visibility(style::kMaxVisibility)));
}

}  // namespace
}  // namespace sectornav::tools

namespace sectornav::tools {
namespace {

// Wilson intervals against values worked out by hand from the score formula,
// McNemar's exact test against the binomial sums written out.
TEST(ReportStats, WilsonIntervalsAndMcNemarsExactTest) {
  const auto [lo0, hi0] = wilson_interval(0, 6);
  EXPECT_NEAR(lo0, 0.0, 1e-12);
  EXPECT_NEAR(hi0, 0.390, 5e-4);  // 3.8415 / (6 + 3.8415)
  const auto [lo6, hi6] = wilson_interval(6, 6);
  EXPECT_NEAR(lo6, 0.610, 5e-4);
  EXPECT_NEAR(hi6, 1.0, 1e-12);
  const auto [lo, hi] = wilson_interval(95, 100);  // 0.8882 ... 0.9785
  EXPECT_NEAR(lo, 0.8882, 5e-4);
  EXPECT_NEAR(hi, 0.9785, 5e-4);
  EXPECT_TRUE(std::isnan(wilson_interval(0, 0).first));

  EXPECT_DOUBLE_EQ(mcnemar_exact_p(0, 0), 1.0);
  EXPECT_NEAR(mcnemar_exact_p(0, 6), 2.0 / 64.0, 1e-12);
  EXPECT_NEAR(mcnemar_exact_p(9, 1), 2.0 * (1 + 10) / 1024.0, 1e-12);
  EXPECT_NEAR(mcnemar_exact_p(5, 5), 1.0, 1e-12);
  // Large counts stay finite: 400 vs 600 discordant pairs is far from even.
  EXPECT_LT(mcnemar_exact_p(400, 600), 1e-9);
  EXPECT_GT(mcnemar_exact_p(400, 600), 0.0);
}

}  // namespace
}  // namespace sectornav::tools
