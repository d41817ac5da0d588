#include "render/run_video.hpp"

#include <opencv2/videoio.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "render/opencv_canvas.hpp"
#include "render/run_scene.hpp"
#include "sectornav/robot/description.hpp"

namespace sectornav::tools {

VideoStats write_run_video(const Scenario& sc, const sectors::SectorMap& sm, const nav::Roadmap& rm,
                           const nav::RunRecord& rec, const VideoOutput& out) {
  const auto t0 = std::chrono::steady_clock::now();
  const tools::VideoDef& d = out.def;
  // H.264 wants even frame sizes.
  const int w = d.width_px & ~1, h = d.height_px & ~1;
  SceneOptions so;
  so.sectors = d.sectors;
  so.hardware = out.hardware;
  // An ARCOS simulator reports the true pose (SIMSTAT); a real robot does not.
  so.truth = !out.hardware || rec.final_true.has_value();
  so.sectors_map = &sm;
  so.echoes = out.echoes;
  so.title = sc.name + ", " + nav::strategy_name(sc.navigator.strategy) + " strategy, " +
             (out.hardware ? std::string("ARCOS robot") : "seed " + std::to_string(sc.sim.seed));
  OpenCvCanvas canvas(w, h, sc.map.bounds(), static_cast<int>(kRunLegendPx), true, style::kTitlePx);
  draw_run_background(canvas, sc, sm, rm, so);
  const cv::Mat background = canvas.image().clone();
  const RunTimeline timeline(rec, sc.localizer.k);
  const Ring footprint = robot::amigobot().footprint;

  VideoStats stats;
  const auto frame_at = [&](double t) {
    canvas.set_image(background);
    draw_run_frame(canvas, sc, rec, timeline, t, footprint, so);
  };
  if (!out.mp4.empty()) {
    cv::VideoWriter writer(out.mp4, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), d.fps,
                           cv::Size(w, h));
    if (!writer.isOpened())
      throw std::runtime_error("cannot write the video " + out.mp4 +
                               " (H.264 through FFmpeg, fourcc avc1)");
    const double step = d.speed / d.fps;
    const double start = timeline.start_s(), end = timeline.end_s();
    const int n = std::max(1, static_cast<int>(std::floor((end - start) / step)) + 1);
    for (int i = 0; i < n; ++i) {
      frame_at(std::min(end, start + i * step));
      writer.write(canvas.image());
    }
    // Hold the last frame for a second so that the outcome can be read.
    frame_at(end);
    const int hold = static_cast<int>(std::lround(d.fps));
    for (int i = 0; i < hold; ++i) writer.write(canvas.image());
    writer.release();
    stats.frames = n + hold;
    stats.seconds = stats.frames / d.fps;
  }
  if (!out.png.empty()) {
    frame_at(out.png_at_s ? std::clamp(*out.png_at_s, timeline.start_s(), timeline.end_s())
                          : timeline.end_s());
    canvas.write_png(out.png);
  }
  stats.render_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return stats;
}

}  // namespace sectornav::tools
