#pragma once
// Videos and final frames of navigation runs (OpenCV: H.264 through FFmpeg).
#include <optional>
#include <string>

#include "scenario/scenario.hpp"
#include "sectornav/nav/navigator.hpp"
#include "sectornav/nav/roadmap.hpp"
#include "sectornav/sectors/sector_map.hpp"
#include "sectornav/sim/echo_truth.hpp"

namespace sectornav::tools {

struct VideoOutput {
  std::string mp4;  ///< Video file; empty: none.
  std::string png;  ///< Final frame; empty: none.
  std::optional<double>
      png_at_s;  ///< The PNG's robot time (the frames' t), clamped to the run; none: the end.
  tools::VideoDef def;  ///< Frame rate, speed-up, size, sector tint.
  bool hardware = false;
  const sim::EchoLog* echoes = nullptr;  ///< The simulator's truth of the readings.
};

/// Figures of a written video.
struct VideoStats {
  int frames = 0;
  double seconds = 0.0;   ///< Length of the video.
  double render_s = 0.0;  ///< Wall time spent drawing and encoding.
};

/// Renders the run in simulated time: one frame every def.speed / def.fps
/// seconds of the robot's clock, from the run's start to its end, and the
/// final frame as PNG. Throws std::runtime_error naming the file when it
/// cannot be written.
VideoStats write_run_video(const Scenario& sc, const sectors::SectorMap& sm, const nav::Roadmap& rm,
                           const nav::RunRecord& rec, const VideoOutput& out);

}  // namespace sectornav::tools
