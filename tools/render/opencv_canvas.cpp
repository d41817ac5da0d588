#include "render/opencv_canvas.hpp"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace sectornav::tools {

namespace {
cv::Scalar bgr(Rgb c) {
  return {double(c.b), double(c.g), double(c.r)};
}
constexpr int kShift = 4;  // sub-pixel bits for anti-aliased drawing
cv::Point fixed(cv::Point2d p) {
  return {int(std::lround(p.x * (1 << kShift))), int(std::lround(p.y * (1 << kShift)))};
}
}  // namespace

OpenCvCanvas::OpenCvCanvas(int width, int height, const Box2& world, int legend_px,
                           bool keep_aspect, int top_px)
    : image_(height, width, CV_8UC3, cv::Scalar(255, 255, 255)) {
  const double margin = 24.0;
  const double w = std::max(world.max.x - world.min.x, 1e-9);
  const double h = std::max(world.max.y - world.min.y, 1e-9);
  const double room_y = height - 2 * margin - top_px;
  const double sx = (width - legend_px - 2 * margin) / w, sy = room_y / h;
  scale_ = keep_aspect ? std::min(sx, sy) : sx;
  scale_y_ = keep_aspect ? scale_ : sy;
  origin_ = world.min;
  offset_x_ = margin;
  offset_y_ = margin + (room_y - h * scale_y_) / 2.0;
}

cv::Point2d OpenCvCanvas::to_px(Vec2 p) const {
  return {offset_x_ + (p.x - origin_.x) * scale_,
          image_.rows - offset_y_ - (p.y - origin_.y) * scale_y_};
}

void OpenCvCanvas::fill(const std::vector<Ring>& rings, Rgb color, double opacity) {
  std::vector<std::vector<cv::Point>> contours;
  for (const Ring& r : rings) {
    if (r.size() < 3) continue;
    std::vector<cv::Point> c;
    for (Vec2 p : r) c.push_back(fixed(to_px(p)));
    contours.push_back(std::move(c));
  }
  if (contours.empty()) return;
  if (opacity >= 1.0) {
    cv::fillPoly(image_, contours, bgr(color), cv::LINE_AA, kShift);
    return;
  }
  cv::Mat layer = image_.clone();
  cv::fillPoly(layer, contours, bgr(color), cv::LINE_AA, kShift);
  cv::addWeighted(layer, opacity, image_, 1.0 - opacity, 0.0, image_);
}

void OpenCvCanvas::line(const std::vector<Vec2>& points, bool closed, Rgb color, double width_px) {
  if (points.size() < 2) return;
  std::vector<cv::Point> c;
  for (Vec2 p : points) c.push_back(fixed(to_px(p)));
  cv::polylines(image_, c, closed, bgr(color), std::max(1, int(std::lround(width_px))), cv::LINE_AA,
                kShift);
}

void OpenCvCanvas::circle(Vec2 center, double radius_m, Rgb color, double width_px) {
  const int r = int(std::lround(radius_m * scale_ * (1 << kShift)));
  cv::circle(image_, fixed(to_px(center)), std::max(r, 1 << kShift), bgr(color),
             width_px > 0 ? std::max(1, int(std::lround(width_px))) : cv::FILLED, cv::LINE_AA,
             kShift);
}

void OpenCvCanvas::text(Vec2 at, const std::string& s, Rgb color, double height_px) {
  const double font_scale = height_px / 22.0;
  int base = 0;
  const cv::Size size = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, font_scale, 1, &base);
  const cv::Point2d p = to_px(at);
  cv::putText(image_, s, cv::Point(int(p.x - size.width / 2.0), int(p.y + size.height / 2.0)),
              cv::FONT_HERSHEY_SIMPLEX, font_scale, bgr(color), 1, cv::LINE_AA);
}

void OpenCvCanvas::screen_rect(double x, double y, double w, double h, Rgb color) {
  cv::rectangle(image_, cv::Rect(int(x), int(y), int(w), int(h)), bgr(color), cv::FILLED);
}

void OpenCvCanvas::screen_text(double x, double y, const std::string& s, Rgb color,
                               double height_px) {
  const double font_scale = height_px / 22.0;
  int base = 0;
  const cv::Size size = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, font_scale, 1, &base);
  cv::putText(image_, s, cv::Point(int(x), int(y + size.height)), cv::FONT_HERSHEY_SIMPLEX,
              font_scale, bgr(color), 1, cv::LINE_AA);
}

void OpenCvCanvas::screen_polygon(const std::vector<Vec2>& points, Rgb color, double width_px) {
  if (points.size() < 2) return;
  std::vector<cv::Point> c;
  for (Vec2 p : points) c.push_back(fixed({p.x, p.y}));
  if (width_px <= 0)
    cv::fillPoly(image_, std::vector<std::vector<cv::Point>>{c}, bgr(color), cv::LINE_AA, kShift);
  else
    cv::polylines(image_, c, true, bgr(color), std::max(1, int(std::lround(width_px))), cv::LINE_AA,
                  kShift);
}

void OpenCvCanvas::screen_circle(double x, double y, double radius_px, Rgb color, double width_px) {
  cv::circle(image_, fixed({x, y}), std::max(1, int(std::lround(radius_px * (1 << kShift)))),
             bgr(color), width_px > 0 ? std::max(1, int(std::lround(width_px))) : cv::FILLED,
             cv::LINE_AA, kShift);
}

std::vector<bool> OpenCvCanvas::colours_present(const std::vector<Rgb>& colours, double x0,
                                                double y0, double x1, double y1) const {
  // One pass over the rectangle against a small table of the wanted colours.
  std::vector<std::uint32_t> wanted;
  for (const Rgb c : colours) wanted.push_back(std::uint32_t(c.b) << 16 | c.g << 8 | c.r);
  std::vector<bool> found(colours.size(), false);
  const int xa = std::clamp(int(x0), 0, image_.cols), xb = std::clamp(int(x1), 0, image_.cols);
  const int ya = std::clamp(int(y0), 0, image_.rows), yb = std::clamp(int(y1), 0, image_.rows);
  std::size_t left = colours.size();
  for (int y = ya; y < yb && left > 0; ++y) {
    const cv::Vec3b* row = image_.ptr<cv::Vec3b>(y);
    for (int x = xa; x < xb; ++x) {
      const std::uint32_t key = std::uint32_t(row[x][0]) << 16 | row[x][1] << 8 | row[x][2];
      for (std::size_t i = 0; i < wanted.size(); ++i)
        if (key == wanted[i] && !found[i]) {
          found[i] = true;
          --left;
        }
    }
  }
  return found;
}

double OpenCvCanvas::screen_text_width_px(const std::string& s, double height_px) const {
  int base = 0;
  return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, height_px / 22.0, 1, &base).width;
}

std::string OpenCvCanvas::png_bytes() const {
  std::vector<unsigned char> buf;
  cv::imencode(".png", image_, buf);
  return std::string(buf.begin(), buf.end());
}

void OpenCvCanvas::write_png(const std::string& path) const {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image_);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write the PNG: " + e.what());
  }
  if (!ok) throw std::runtime_error(path + ": cannot write the PNG");
}

}  // namespace sectornav::tools
