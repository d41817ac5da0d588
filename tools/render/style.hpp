#pragma once
// The visual style of every picture the tools draw (videos, run, plan and
// sectors PNGs, the report's maps): one colour per meaning, the fixed sector
// scale, markers for start, goal and subgoal, legends and titles.
//
// Colours come from palettes made for colour-blind viewers: Okabe & Ito's
// eight ("Color Universal Design", 2008) for the main meanings and Paul Tol's
// "muted" scheme (SRON, 2021) for the second rank; where two meanings still
// come close for some viewer, they differ in shape (dot, ring, square, line).
// Every pair of legend colours stays at least 7 CIELAB units apart for normal
// vision and for simulated deuteranopia, protanopia and tritanopia (Machado
// et al. 2009, full severity); tests/test_pictures.cpp checks it.
// The sector scale is viridis (perceptually uniform, readable in grey),
// sampled at the visibility numbers 1 ... 12 once for all scenarios.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "sectornav/core/canvas.hpp"

namespace sectornav::tools::style {

// One meaning, one colour.
inline constexpr Rgb kWall{0, 0, 0};
inline constexpr Rgb kKnownObstacle{96, 96, 96};    ///< Fill of the map's obstacles.
inline constexpr Rgb kTruth{0, 158, 115};           ///< Okabe-Ito bluish green.
inline constexpr Rgb kTruthFill{178, 226, 213};     ///< The true footprint's fill.
inline constexpr Rgb kOdometry{119, 119, 119};      ///< Dead reckoning.
inline constexpr Rgb kBelief{230, 159, 0};          ///< Okabe-Ito orange.
inline constexpr Rgb kPath{0, 114, 178};            ///< Okabe-Ito blue.
inline constexpr Rgb kSubgoal{204, 121, 167};       ///< Okabe-Ito reddish purple.
inline constexpr Rgb kStart{86, 180, 233};          ///< Okabe-Ito sky blue.
inline constexpr Rgb kGoal{213, 94, 0};             ///< Okabe-Ito vermillion.
inline constexpr Rgb kEchoMatched{51, 34, 136};     ///< Tol indigo.
inline constexpr Rgb kEchoUnmatched{153, 153, 51};  ///< Tol olive.
inline constexpr Rgb kEchoUnknown{150, 0, 240};     ///< Violet.
inline constexpr Rgb kEchoGhost{240, 228, 66};      ///< Okabe-Ito yellow, dark-edged dots.
inline constexpr Rgb kEcho{34, 34, 34};             ///< An echo without a label (hardware).
inline constexpr Rgb kNoEcho{200, 200, 200};        ///< Faint short ticks.
inline constexpr Rgb kBeam{160, 160, 160};          ///< A beam up to its echo (1 px).
inline constexpr Rgb kUnknownFill{225, 200, 245};   ///< Objects the map lacks (the world's).
inline constexpr Rgb kMoverFill{221, 204, 119};     ///< Tol sand: moving obstacles.
inline constexpr Rgb kUnknownEdge{135, 120, 147};   ///< Their outlines: the fills darkened.
inline constexpr Rgb kMoverEdge{133, 122, 71};
inline constexpr Rgb kBump{136, 34, 85};         ///< Tol wine: a bumped, blocked spot.
inline constexpr Rgb kEvidence{140, 81, 10};     ///< The sonar obstacle layer's cells.
inline constexpr Rgb kTrackFailed{204, 51, 17};  ///< The way a failed run took (report).
inline constexpr Rgb kRoadmap{172, 172, 208};    ///< Roadmap edges, faint.
inline constexpr Rgb kFeatureId{0, 0, 0};        ///< Wall and corner ids, on a halo.
inline constexpr Rgb kText{0, 0, 0};
inline constexpr Rgb kPaper{255, 255, 255};

/// The sector scale's last number: 12 and above share its colour.
inline constexpr std::size_t kMaxVisibility = 12;
/// The colour of visibility number k (0: light grey; 1 ... 12: viridis).
Rgb visibility(std::size_t k);
/// The same scale mixed half with white: under a run, which stays readable.
Rgb visibility_tint(std::size_t k);
/// `a` moved towards `b` by `f` in [0, 1].
Rgb mix(Rgb a, Rgb b, double f);

/// The glyph a legend entry shows, as it is drawn in the picture.
enum class Glyph { Line, ThickLine, Swatch, Dot, Ring, Square, Tick, Start, Goal, Subgoal, Arrow };

struct LegendEntry {
  std::string label;
  Rgb colour;
  Glyph glyph = Glyph::Line;
};

/// Draws `glyph` centred at screen point `at` (pixels), `size_px` across,
/// pointing along `heading_rad` (world angle; screen y grows downwards).
void draw_glyph(Canvas& c, Glyph glyph, Vec2 at, Rgb colour, double size_px,
                double heading_rad = 0.0);

/// The start: a sky-blue triangle along the start heading, black-edged.
void draw_start(Canvas& c, const Pose2& start, double size_px);
/// The goal: a vermillion target, with a stroke along its heading if it has one.
void draw_goal(Canvas& c, Vec2 goal, std::optional<double> heading_rad, double size_px);
/// The subgoal: a reddish-purple diamond, black-edged.
void draw_subgoal(Canvas& c, Vec2 at, double size_px);

/// Text at a world point with a white halo, so that it reads on any fill.
void halo_text(Canvas& c, Vec2 at, const std::string& s, Rgb colour, double height_px);

/// Sizes that follow the picture: text and rows of legends.
struct Layout {
  double text_px = 13.0;  ///< Legend and heads-up text.
  double row_px = 18.0;   ///< One legend row.
  double title_px = 16.0;
  /// For a picture `height_px` tall (text 11-18 px).
  static Layout for_height(double height_px);
  /// The same proportions at text `text_px`.
  static Layout with_text(double text_px);
};

/// The largest layout up to for_height(height_px), text down to 8 px, whose
/// `needed` height (of a column drawn with it) is at most `available_px`.
template <class Needed>
Layout fitting_layout(double height_px, double available_px, Needed needed) {
  Layout l = Layout::for_height(height_px);
  while (l.text_px > 8.0 && needed(l) > available_px) l = Layout::with_text(l.text_px - 0.5);
  return l;
}

/// screen_text made smaller (to 8 px) where it would reach past `width_px`.
void column_text(Canvas& c, double x, double y, const std::string& s, Rgb colour, double width_px,
                 double text_px);

/// Legend rows from (x, y): glyph then label, the text made smaller (to 8
/// px) where a label would reach past `width_px`; returns the y below the last.
/// With `shown`, only the entries it marks are drawn; the others' rows stay
/// empty.
double draw_legend(Canvas& c, double x, double y, const std::vector<LegendEntry>& entries,
                   const Layout& l, double width_px, const std::vector<bool>* shown = nullptr);

/// The largest text height up to `text_px` (down to 8 px) at which every
/// line is at most `width_px` wide.
double fitting_text_px(const Canvas& c, const std::vector<std::string>& lines, double width_px,
                       double text_px);

/// The sector scale 0 ... 12 as a row of swatches `width_px` wide with its
/// numbers; `present` (optional, by number) greys the numbers a map lacks.
/// `tint`: the run frames' mixed scale. Returns the y below it.
double draw_visibility_scale(Canvas& c, double x, double y, double width_px, bool tint,
                             const std::vector<std::size_t>* present, const Layout& l);

/// A title line at the top left of the picture, cut to `width_px`.
void draw_title(Canvas& c, const std::string& title, double width_px, const Layout& l);

/// The vertical room a title takes above a picture's map.
inline constexpr int kTitlePx = 28;

}  // namespace sectornav::tools::style
