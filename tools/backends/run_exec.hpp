#pragma once
// One navigation run on a backend, shared by `run` and `batch`.
#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include "backends/robots.hpp"
#include "cli/common.hpp"
#include "render/run_video.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/nav/navigator.hpp"
#include "sectornav/nav/roadmap.hpp"
#include "sectornav/sectors/sector_map.hpp"
#include "sectornav/sim/world.hpp"

namespace sectornav::tools {

struct RunOutcome {
  nav::RunRecord rec;
  /// Contacts from the physics at every step (simulator only).
  std::optional<sim::Contacts> contacts;
  /// The truth of every reading (simulator only), for echo classes.
  std::shared_ptr<const sim::EchoLog> echoes;
  bool hardware = false;
  double wall_s = 0.0;    ///< Sectors, roadmap and navigation.
  nlohmann::json record;  ///< The full run record (when asked for).
  VideoStats video;       ///< When a video or final frame was asked for.
};

/// The roadmap of `sc` for the AmigoBot, as `run`, `plan` and `batch` build it.
nav::Roadmap build_roadmap(const Scenario& sc, const sectors::SectorMap& sm);

/// Builds the sectors and roadmap of `sc` and runs the navigator on the
/// backend; per-iteration lines go to `log` when given; `video` (optional)
/// asks for a video and/or a final frame of the run.
/// `global_scans` > 0: the robot's start is unknown to the navigator, which
/// localizes globally with up to that many scans first (run --start unknown).
RunOutcome execute_run(const Scenario& sc, const BackendOptions& backend, std::ostream* log,
                       bool want_record, const VideoOutput* video = nullptr, int global_scans = 0);
/// The contact fields of a run record: `collisions_known`,
/// `collisions_unknown`, `collisions_mover` (contacts begun), `contact_*_s`
/// (time touching) and `max_penetration_*_m`; null where the backend cannot
/// tell (hardware).
nlohmann::json contact_fields(const std::optional<sim::Contacts>& contacts);
/// Every contact's start: `with` (known, unknown, mover), `t_s`, `point`.
nlohmann::json contact_events_json(const sim::Contacts& contacts);
/// The path a run took, for overlays: `[[x_mm, y_mm], ...]`, a point every
/// 10 cm of the true trail (the believed one on a robot without ground truth).
nlohmann::json track_json(const nav::RunRecord& rec);
/// The one-line record of a run (batch JSON Lines), with `units` (the
/// scenario's) and `track`.
nlohmann::json run_summary(const Scenario& sc, const RunOutcome& r);
/// Applies --strategy (empty: keep the scenario's). Throws UsageError.
void apply_strategy(Scenario& sc, const std::string& strategy);

}  // namespace sectornav::tools
