#pragma once
// Drawing a navigation run through the Canvas interface: the static scene
// (map, sectors, roadmap, legend) and, at any time of the run, what the robot
// believed, where it truly was, the path, the subgoal and the current scan.
#include <optional>
#include <string>
#include <vector>

#include "render/style.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/core/canvas.hpp"
#include "sectornav/nav/navigator.hpp"
#include "sectornav/nav/roadmap.hpp"
#include "sectornav/sectors/sector_map.hpp"
#include "sectornav/sim/echo_truth.hpp"

namespace sectornav::tools {

/// The robot's poses over the run, from the trail and, during scans, from
/// the readings' odometry (the trail has no samples while a scan turns).
class RunTimeline {
 public:
  struct Sample {
    double t_s = 0.0;
    Pose2 believed, odometry;
    std::optional<Pose2> truth;
    Ellipse ellipse;
  };
  /// `k`: the size of the uncertainty ellipse, sigmas.
  RunTimeline(const nav::RunRecord& rec, double k);
  /// The state at time t, interpolated (clamped to the run).
  Sample at(double t_s) const;
  /// The samples up to time t (for trails).
  std::vector<const Sample*> until(double t_s) const;
  double start_s() const { return samples_.empty() ? 0.0 : samples_.front().t_s; }
  double end_s() const { return samples_.empty() ? 0.0 : samples_.back().t_s; }
  /// Index of the iteration running at time t (-1 before the first).
  int iteration_at(double t_s) const;

 private:
  const nav::RunRecord& rec_;
  double k_;
  std::vector<Sample> samples_;
};

/// Pixels on the right of a run's frame for the heads-up lines and legend.
constexpr double kRunLegendPx = 330;

/// What a frame shows.
struct SceneOptions {
  bool sectors = true;    ///< Tint the sectors by visibility number.
  bool roadmap = false;   ///< Draw the roadmap's edges (the plan PNG shows them).
  bool hardware = false;  ///< A robot outside our simulator: no echo labels, no unknown obstacles.
  bool truth = true;      ///< Draw the true footprint and trail (hardware: only from an ARCOS
                          ///< simulator's SIMSTAT).
  const sectors::SectorMap* sectors_map = nullptr;  ///< For the legend's visibility swatches.
  /// The simulator's truth of the readings (their echo classes); none: unlabelled.
  const sim::EchoLog* echoes = nullptr;
  std::string title;  ///< The title line above the map (scenario, strategy, seed).
};

/// The legend of a run's frames: one row for each thing some frame of the
/// run draws (an echo class only if some scan heard one, blocked spots only
/// if the run bumped, ...), each with its own colour. A frame fills the rows
/// of what it draws and leaves the others empty, so that rows never move.
std::vector<style::LegendEntry> run_legend(const Scenario& sc, const nav::RunRecord& rec,
                                           const SceneOptions& o);
/// The left edge of a frame's right-hand column (heads-up lines, legend):
/// beside the map, at most kRunLegendPx from the frame's right edge.
double run_legend_x(const Canvas& c, const Scenario& sc);

/// The static part: sectors (optional, tinted), the roadmap faintly, the
/// map, unknown obstacles (not on hardware), start and goal markers.
void draw_run_background(Canvas& c, const Scenario& sc, const sectors::SectorMap& sm,
                         const nav::Roadmap& rm, const SceneOptions& o);

/// The moving part at time t: blocked spots, path and subgoal of the current
/// iteration, trails, true footprint, odometry pose, belief and ellipse, the
/// current scan's beams coloured by what produced the echo, and a heads-up
/// line with time, iteration, localization status and errors, the legend
/// and the scale bar (drawn last, over anything that reached past the map).
/// `o.sectors_map` must be set.
/// Returns the legend entries the frame shows: exactly what it draws.
std::vector<style::LegendEntry> draw_run_frame(Canvas& c, const Scenario& sc,
                                               const nav::RunRecord& rec,
                                               const RunTimeline& timeline, double t_s,
                                               const Ring& footprint, const SceneOptions& o);

/// `text` in lines no wider than `width_px` as the canvas draws them at
/// `height_px`: broken at spaces, or inside a word longer than the width.
std::vector<std::string> wrap_text(const Canvas& c, const std::string& text, double width_px,
                                   double height_px);

}  // namespace sectornav::tools
