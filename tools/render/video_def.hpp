#pragma once
/// \file
/// Videos of runs: the scenario's `video` section. Command-line options
/// override these.

namespace sectornav::tools {

/// How a run's video is made.
struct VideoDef {
  double fps = 30.0;    ///< Frames per second.
  double speed = 10.0;  ///< Simulated seconds per second of video.
  int width_px = 1280;  ///< Frame size.
  int height_px = 720;
  bool sectors = true;  ///< Tint the sectors by visibility number.
};

}  // namespace sectornav::tools
