#include "render/style.hpp"

#include <algorithm>
#include <cmath>

namespace sectornav::tools::style {

namespace {

// matplotlib's viridis at (k - 1) / 11 for k = 1 ... 12.
constexpr Rgb kViridis[kMaxVisibility] = {
    {68, 1, 84},    {72, 33, 115},  {67, 62, 133},  {56, 88, 140},  {45, 112, 142}, {37, 133, 142},
    {30, 155, 138}, {42, 176, 127}, {82, 197, 105}, {134, 213, 73}, {194, 223, 35}, {253, 231, 37}};
constexpr Rgb kNone{222, 222, 222};

// A screen polygon from unit-size points turned by `heading` (world angle).
std::vector<Vec2> shape(const std::vector<Vec2>& unit, Vec2 at, double size, double heading) {
  std::vector<Vec2> out;
  for (const Vec2 p : unit) {
    const Vec2 q = rotated(p, heading) * size;
    out.push_back({at.x + q.x, at.y - q.y});
  }
  return out;
}

}  // namespace

Rgb visibility(std::size_t k) {
  if (k == 0) return kNone;
  return kViridis[std::min(k, kMaxVisibility) - 1];
}

Rgb visibility_tint(std::size_t k) {
  return mix(visibility(k), kPaper, k == 0 ? 0.3 : 0.5);
}

Rgb mix(Rgb a, Rgb b, double f) {
  const auto m = [f](std::uint8_t u, std::uint8_t v) {
    return static_cast<std::uint8_t>(std::lround(u + (v - u) * f));
  };
  return {m(a.r, b.r), m(a.g, b.g), m(a.b, b.b)};
}

void draw_glyph(Canvas& c, Glyph g, Vec2 at, Rgb colour, double size, double heading) {
  const double h = size / 2;
  switch (g) {
    case Glyph::Line:
      c.screen_rect(at.x - h, at.y - 1, size, 2, colour);
      break;
    case Glyph::ThickLine:
      c.screen_rect(at.x - h, at.y - 2, size, 4, colour);
      break;
    case Glyph::Swatch:
      c.screen_rect(at.x - h, at.y - h * 0.65, size, size * 0.65, colour);
      break;
    case Glyph::Dot:
      c.screen_circle(at.x, at.y, std::max(2.0, size * 0.2), colour, 0);
      if (colour.r + colour.g + colour.b > 600)  // light dots get a dark edge
        c.screen_circle(at.x, at.y, std::max(2.0, size * 0.2), {60, 60, 60}, 1);
      break;
    case Glyph::Ring:
      c.screen_circle(at.x, at.y, h * 0.7, colour, 2);
      break;
    case Glyph::Square:
      c.screen_rect(at.x - h * 0.45, at.y - h * 0.45, size * 0.45, size * 0.45, colour);
      break;
    case Glyph::Tick:
      c.screen_rect(at.x - h * 0.5, at.y - 0.5, size * 0.5, 1, colour);
      break;
    case Glyph::Start:
      c.screen_polygon(shape({{0.6, 0}, {-0.45, 0.42}, {-0.45, -0.42}}, at, size, heading), colour,
                       0);
      c.screen_polygon(shape({{0.6, 0}, {-0.45, 0.42}, {-0.45, -0.42}}, at, size, heading), kWall,
                       1);
      break;
    case Glyph::Goal: {
      c.screen_circle(at.x, at.y, h * 0.8, colour, std::max(2.0, size / 7));
      c.screen_circle(at.x, at.y, std::max(2.0, size * 0.14), colour, 0);
      break;
    }
    case Glyph::Subgoal:
      c.screen_polygon(shape({{0.55, 0}, {0, 0.55}, {-0.55, 0}, {0, -0.55}}, at, size, 0), colour,
                       0);
      c.screen_polygon(shape({{0.55, 0}, {0, 0.55}, {-0.55, 0}, {0, -0.55}}, at, size, 0), kWall,
                       1);
      break;
    case Glyph::Arrow:
      c.screen_polygon(shape({{0.6, 0}, {-0.4, 0.35}, {-0.4, -0.35}}, at, size, heading), colour,
                       0);
      break;
  }
}

void draw_start(Canvas& c, const Pose2& start, double size_px) {
  draw_glyph(c, Glyph::Start, c.to_screen(start.position()), kStart, size_px, start.heading_rad);
}

void draw_goal(Canvas& c, Vec2 goal, std::optional<double> heading, double size_px) {
  const Vec2 at = c.to_screen(goal);
  draw_glyph(c, Glyph::Goal, at, kGoal, size_px);
  if (heading) {
    const Vec2 d = rotated({1, 0}, *heading);
    const double r = size_px * 0.4, len = size_px * 0.95;
    const std::vector<Vec2> stroke{{at.x + d.x * r - d.y * 1.2, at.y - d.y * r - d.x * 1.2},
                                   {at.x + d.x * len - d.y * 1.2, at.y - d.y * len - d.x * 1.2},
                                   {at.x + d.x * len + d.y * 1.2, at.y - d.y * len + d.x * 1.2},
                                   {at.x + d.x * r + d.y * 1.2, at.y - d.y * r + d.x * 1.2}};
    c.screen_polygon(stroke, kGoal, 0);
  }
}

void draw_subgoal(Canvas& c, Vec2 at, double size_px) {
  draw_glyph(c, Glyph::Subgoal, c.to_screen(at), kSubgoal, size_px);
}

void halo_text(Canvas& c, Vec2 at, const std::string& s, Rgb colour, double height_px) {
  const double px = 1.0 / c.scale_px_per_m();
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      if (dx || dy) c.text(at + Vec2{dx * 1.5 * px, dy * 1.5 * px}, s, kPaper, height_px);
  c.text(at, s, colour, height_px);
}

Layout Layout::for_height(double height_px) {
  return with_text(std::clamp(height_px / 46.0, 11.0, 18.0));
}

Layout Layout::with_text(double text_px) {
  Layout l;
  l.text_px = text_px;
  l.row_px = std::round(text_px * 1.5);
  l.title_px = std::min(16.0, std::round(text_px * 1.2));
  return l;
}

void column_text(Canvas& c, double x, double y, const std::string& s, Rgb colour, double width_px,
                 double text_px) {
  c.screen_text(x, y, s, colour, fitting_text_px(c, {s}, width_px, text_px));
}

double fitting_text_px(const Canvas& c, const std::vector<std::string>& lines, double width_px,
                       double text_px) {
  double t = text_px;
  const auto widest = [&](double size) {
    double w = 0;
    for (const std::string& s : lines) w = std::max(w, c.screen_text_width_px(s, size));
    return w;
  };
  while (t > 8.0 && widest(t) > width_px) t -= 0.5;
  return t;
}

double draw_legend(Canvas& c, double x, double y, const std::vector<LegendEntry>& entries,
                   const Layout& l, double width_px, const std::vector<bool>* shown) {
  const double glyph = l.row_px * 0.95;
  std::vector<std::string> labels;
  for (const LegendEntry& e : entries) labels.push_back(e.label);
  const double text = fitting_text_px(c, labels, width_px - glyph - 8, l.text_px);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    if (shown && !(*shown)[i]) {
      y += l.row_px;
      continue;
    }
    draw_glyph(c, e.glyph, {x + glyph / 2, y + l.row_px / 2}, e.colour, glyph);
    c.screen_text(x + glyph + 8, y + (l.row_px - text) / 2, e.label, kText, text);
    y += l.row_px;
  }
  return y;
}

double draw_visibility_scale(Canvas& c, double x, double y, double width_px, bool tint,
                             const std::vector<std::size_t>* present, const Layout& l) {
  const double n = kMaxVisibility + 1;
  const double w = std::floor(width_px / n);
  for (std::size_t k = 0; k <= kMaxVisibility; ++k) {
    const double at = x + w * static_cast<double>(k);
    c.screen_rect(at, y, w - 2, l.row_px * 0.7, tint ? visibility_tint(k) : visibility(k));
    const bool here = !present || (k < present->size() && (*present)[k] > 0);
    const std::string label = std::to_string(k) + (k == kMaxVisibility ? "+" : "");
    const double text = fitting_text_px(c, {"12+"}, w - 3, l.text_px * 0.8);
    c.screen_text(at + (w - 2 - c.screen_text_width_px(label, text)) / 2, y + l.row_px * 0.8, label,
                  here ? kText : Rgb{170, 170, 170}, text);
  }
  return y + l.row_px * 0.8 + l.text_px + 6;
}

void draw_title(Canvas& c, const std::string& title, double width_px, const Layout& l) {
  std::string s = title;
  while (s.size() > 4 && c.screen_text_width_px(s, l.title_px) > width_px)
    s = s.substr(0, s.size() - 4) + "...";
  c.screen_text(24, 6, s, kText, l.title_px);
}

}  // namespace sectornav::tools::style
