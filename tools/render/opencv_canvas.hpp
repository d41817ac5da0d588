#pragma once
// The Canvas implemented with OpenCV (the only place OpenCV is used).

#include <opencv2/core.hpp>

#include "sectornav/core/canvas.hpp"

namespace sectornav::tools {

class OpenCvCanvas final : public Canvas {
 public:
  /// An image of width x height pixels showing `world` with a margin, leaving
  /// `legend_px` pixels free on the right for screen-space drawing. With
  /// `keep_aspect` false, x and y scale independently (charts).
  /// `top_px` more pixels are left free above the map (a title line).
  OpenCvCanvas(int width, int height, const Box2& world, int legend_px, bool keep_aspect = true,
               int top_px = 0);

  void fill(const std::vector<Ring>& rings, Rgb color, double opacity) override;
  void line(const std::vector<Vec2>& points, bool closed, Rgb color, double width_px) override;
  void circle(Vec2 center, double radius_m, Rgb color, double width_px) override;
  void text(Vec2 at, const std::string& s, Rgb color, double height_px) override;
  void screen_rect(double x, double y, double w, double h, Rgb color) override;
  void screen_text(double x, double y, const std::string& s, Rgb color, double height_px) override;
  void screen_polygon(const std::vector<Vec2>& points_px, Rgb color, double width_px) override;
  void screen_circle(double x, double y, double radius_px, Rgb color, double width_px) override;
  Vec2 to_screen(Vec2 world) const override {
    const cv::Point2d p = to_px(world);
    return {p.x, p.y};
  }
  std::vector<bool> colours_present(const std::vector<Rgb>& colours, double x0, double y0,
                                    double x1, double y1) const override;
  double screen_text_width_px(const std::string& s, double height_px) const override;
  double width_px() const override { return image_.cols; }
  double height_px() const override { return image_.rows; }
  double scale_px_per_m() const override { return scale_; }

  const cv::Mat& image() const { return image_; }
  /// Replaces the pixels with `image` (same size; a pre-drawn background),
  /// keeping the world transform.
  void set_image(const cv::Mat& image) { image.copyTo(image_); }
  /// The image as PNG bytes.
  std::string png_bytes() const;
  /// Writes the image; throws std::runtime_error naming the file on failure.
  void write_png(const std::string& path) const;
  /// Where a world point lands on the image, in pixels.
  cv::Point2d to_px(Vec2 p) const;

 private:
  cv::Mat image_;
  double scale_ = 1.0;    // pixels per metre along x
  double scale_y_ = 1.0;  // pixels per metre along y
  Vec2 origin_;           // world point at pixel (offset_x, height - offset_y)
  double offset_x_ = 0.0, offset_y_ = 0.0;
};

}  // namespace sectornav::tools
