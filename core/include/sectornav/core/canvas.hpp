#pragma once
/// \file
/// The drawing interface every renderer goes through (DESIGN.md: no library
/// below tools/ links a graphics library). World-space calls take metres; the
/// implementation owns the world-to-pixel transform. Screen-space calls take
/// pixels from the top-left corner and are meant for legends and captions.

#include <cstdint>
#include <string>
#include <vector>

#include "sectornav/core/geometry.hpp"

namespace sectornav {

/// An 8-bit RGB colour.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

class Canvas {
 public:
  virtual ~Canvas() = default;
  /// Fills the region bounded by `rings` (outer boundaries and holes, even-odd rule).
  virtual void fill(const std::vector<Ring>& rings, Rgb color, double opacity) = 0;
  /// Strokes a chain of points, closed or open; width in pixels.
  virtual void line(const std::vector<Vec2>& points, bool closed, Rgb color, double width_px) = 0;
  /// A circle of radius in metres: outlined with width_px > 0, filled otherwise.
  virtual void circle(Vec2 center, double radius_m, Rgb color, double width_px) = 0;
  /// Text centred at a world point, with a pixel height.
  virtual void text(Vec2 at, const std::string& s, Rgb color, double height_px) = 0;
  /// A filled screen-space rectangle.
  virtual void screen_rect(double x_px, double y_px, double w_px, double h_px, Rgb color) = 0;
  /// Screen-space text with its top-left corner at (x, y).
  virtual void screen_text(double x_px, double y_px, const std::string& s, Rgb color,
                           double height_px) = 0;
  /// A screen-space polygon (points in pixels): filled with width_px <= 0,
  /// outlined otherwise. For legend glyphs and markers of a fixed size.
  virtual void screen_polygon(const std::vector<Vec2>& points_px, Rgb color, double width_px) = 0;
  /// A screen-space circle: filled with width_px <= 0, outlined otherwise.
  virtual void screen_circle(double x_px, double y_px, double radius_px, Rgb color,
                             double width_px) = 0;
  /// Where a world point lands, in pixels from the top-left corner.
  virtual Vec2 to_screen(Vec2 world) const = 0;
  /// For each colour, whether some pixel of the screen rectangle [x0, x1) x
  /// [y0, y1) has exactly that colour (what of a drawing can still be seen).
  virtual std::vector<bool> colours_present(const std::vector<Rgb>& colours, double x0_px,
                                            double y0_px, double x1_px, double y1_px) const = 0;
  /// How wide screen_text draws `s` at that height, in pixels.
  virtual double screen_text_width_px(const std::string& s, double height_px) const = 0;
  virtual double width_px() const = 0;
  virtual double height_px() const = 0;
  /// Pixels per metre of the world transform.
  virtual double scale_px_per_m() const = 0;
};

}  // namespace sectornav
