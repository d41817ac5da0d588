#pragma once
/// \file
/// The sonar obstacle layer: what the readings say about objects the map
/// does not have, in the belief frame, as an occupancy grid in the manner of
/// Elfes and Moravec's sonar grids and of Nav2's obstacle layer.
///
/// A reading is *unexplained* when its echo is nearer than any wall of the
/// map inside the beam's cone, by more than a margin that grows with the
/// belief's uncertainty: nothing the map has can have made it (a ghost is
/// longer than the true range, never shorter). Its arc — the cells at the
/// echo's range across the beam — gains evidence; every echo, explained or
/// not, clears the cells inside its cone nearer than the echo, since a
/// surface there would have answered first. Arcs from several places
/// intersect on the object and are carved away elsewhere; a cell whose
/// evidence reaches `confirm` is an obstacle. Evidence halves every
/// `half_life_s`, so that a person who walked away stops blocking.
///
/// A scan, whose readings all come from one place, is used differently: its
/// readings only clear, and its regions of constant depth that the map
/// cannot explain give evidence where each region's centre bearing points
/// (add_region), so that a rotation does not smear an object into an arc.
///
/// The layer sees only the map and the readings (range, transducer pose):
/// never the simulator's echo labels. Deterministic: a flat grid over the
/// map's bounds, updated in the order of the readings.
#include <cstdint>
#include <optional>
#include <vector>

#include "sectornav/core/geometry.hpp"
#include "sectornav/core/map.hpp"
#include "sectornav/core/sonar.hpp"

namespace sectornav::nav {

struct ObstacleLayerDef {
  double cell_m = 0.08;                ///< Grid resolution.
  double hit = 1.0;                    ///< Evidence an unexplained echo gives its arc's cells.
  double clear = 0.6;                  ///< Evidence an echo takes from the cells nearer than it.
  double confirm = 2.5;                ///< Evidence at which a cell is an obstacle.
  double max_evidence = 8.0;           ///< Ceiling, so that clearing and decay catch up.
  double half_life_s = 20.0;           ///< Evidence halves in this time...
  double contact_half_life_s = 120.0;  ///< ...and that of a contact in this.
  double margin_m = 0.08;              ///< Unexplained: nearer than the map in the cone by this...
  double max_range_m = 2.0;  ///< Echoes farther than this (or the sonar's range) are not used.
  /// A confirmed cell that echoes then clear (or that a wait forgets) is
  /// where something stood and moved on: *traffic*, remembered this long.
  /// Echoes clear a traffic cell at once (what was seen to move is gone as
  /// soon as the sonar hears past it), and the navigator does not stop in
  /// traffic (a lane people walk). 0: no traffic.
  double traffic_memory_s = 300.0;
};

/// One obstacle cell: its centre and evidence.
struct ObstacleCell {
  Vec2 center;
  double evidence = 0.0;
};

class ObstacleLayer {
 public:
  /// `map` must outlive the layer; the grid covers its bounds. A reading's
  /// cone is the sonar's beam; echoes beyond the sonar's range or the
  /// definition's are not used.
  ObstacleLayer(const Map& map, const SonarDef& sonar, ObstacleLayerDef def = {});

  /// One reading of a transducer at `mount` (belief frame: position and beam
  /// axis) fired at `t_s`; `slack_m` widens the margin (the belief's
  /// position uncertainty). Returns true when the echo was unexplained.
  /// `still_since_s`: since when the robot has stood where it fired from
  /// (turning on the spot counts as standing). A confirmed cell that an echo
  /// clears becomes traffic only when an echo from there had supported it:
  /// the world changed, not the vantage point (a reading misplaced by a
  /// belief that was off is carved away from elsewhere, and is no traffic).
  bool add_reading(const Pose2& mount, std::optional<double> range_m, double t_s, double slack_m,
                   bool arcs = true, double still_since_s = kNever);
  /// A region of constant depth of a scan from `center` (belief frame):
  /// `range_m` along `bearing_rad`. A region the map cannot explain is an
  /// object at that one place (a scan fixes the bearing of what it hears to
  /// the region's centre, far better than a single beam does): the cells of
  /// a disc of a cell's radius there are confirmed. Returns true when it
  /// was unexplained.
  bool add_region(Vec2 center, double bearing_rad, double range_m, double t_s, double slack_m);
  /// A contact: the cells of a disc of `radius_m` at `p` confirmed at once.
  void add_contact(Vec2 p, double radius_m, double t_s);

  /// "Since never": a robot that has not stood anywhere.
  static constexpr double kNever = 1e300;

  /// Forgets the sonar evidence (not that of contacts) of every cell within
  /// `radius_m` of `center` that no echo has supported since `since_s`: what
  /// the robot has been watching from there and no longer hears has moved
  /// on or was never there (a person's trail, the smear of a reading placed
  /// by a belief that was off). With `contacts`, contacts older than
  /// `since_s` too (the last resort before a run gives up on the way: what
  /// was touched may have been a person). A forgotten cell becomes traffic
  /// as add_reading() says.
  void forget_unsupported(Vec2 center, double radius_m, double since_s, double t_s,
                          bool contacts = false, double still_since_s = kNever);

  /// Forgets all evidence (sonar and contacts): after a relocalization that
  /// moved the belief, what was placed in the old frame is wrong. The counts
  /// of readings stay.
  void clear();

  /// The cells whose evidence at `t_s` is at least `confirm`, in grid order.
  std::vector<ObstacleCell> confirmed(double t_s) const;
  /// The confirmed cells within `within_m` of p, in grid order.
  std::vector<ObstacleCell> confirmed_within(Vec2 p, double t_s, double within_m) const;
  /// Distance from p to the nearest confirmed cell's centre (infinity: none
  /// within `within_m`).
  double nearest_confirmed(Vec2 p, double t_s, double within_m) const;
  /// Distance from p to the nearest traffic cell's centre (a cell vacated
  /// within `traffic_memory_s` of `t_s`; infinity: none within `within_m`).
  double nearest_traffic(Vec2 p, double t_s, double within_m) const;
  /// When the traffic cells within `within_m` of p were last vacated (the
  /// latest; -infinity: none within traffic_memory_s of `t_s`).
  double last_vacated(Vec2 p, double t_s, double within_m) const;
  /// True when a confirmed cell not in `known` (centres in the order
  /// confirmed() gives them: by y, then x) lies within `within_m` of p.
  bool new_confirmed_within(Vec2 p, double t_s, double within_m,
                            const std::vector<Vec2>& known) const;
  /// True when a cell whose evidence at `t_s` (sonar or contact) is at
  /// least `at_least` lies in the cone of half-angle `half_angle_rad` about
  /// `axis_rad` from `origin` out to `range_m`: something the map lacks may
  /// stand in the beam (and its face, met at a slant, send a ghost).
  bool evidence_in_cone(Vec2 origin, double axis_rad, double half_angle_rad, double range_m,
                        double t_s, double at_least) const;
  /// The map distance to the nearest wall inside the cone of half-angle
  /// `half_angle_rad` about `axis_rad` from `origin`, up to `max_m`
  /// (infinity: none).
  double map_range_in_cone(Vec2 origin, double axis_rad, double half_angle_rad, double max_m) const;

  const ObstacleLayerDef& def() const { return def_; }
  double cell_m() const { return def_.cell_m; }
  /// Readings seen and unexplained, for records and benchmarks.
  long readings() const { return readings_; }
  long unexplained() const { return unexplained_; }

 private:
  struct Cell {
    float evidence = 0.0f;
    /// Evidence of contacts: decays like the rest but echoes do not clear
    /// it (what the robot touched may be silent to the sonar: a box's corner
    /// met at a slant).
    float contact = 0.0f;
    double t_s = 0.0;             ///< When both were last brought up to date.
    double supported_s = -1e300;  ///< When an echo last added to its sonar evidence...
    double touched_s = -1e300;    ///< ...and a contact to its contact evidence.
    double vacated_s = -1e300;  ///< When its sonar evidence last fell below `confirm` by clearing.
  };
  double evidence_at(const Cell& c, double t_s) const;
  /// Adds `delta` to a cell's sonar evidence (or, with `contact`, to its
  /// contact evidence), after bringing both up to date.
  void update(int index, double t_s, double delta, bool contact = false);
  /// Takes sonar evidence from a cell that an echo has heard past (or a wait
  /// has forgotten): `amount`, or all of it from a traffic cell; a
  /// confirmed cell brought below `confirm` becomes traffic when an echo
  /// had supported it since `still_since_s`.
  void vacate(int index, double t_s, double amount, double still_since_s);
  Vec2 center_of(int ix, int iy) const;
  /// The cells (inclusive index ranges, clamped to the grid) of a box.
  struct Span {
    int x0, x1, y0, y1;
  };
  Span span(Vec2 lo, Vec2 hi) const;
  /// Visits the cells whose centres lie in the cone from `origin` out to
  /// `range_m`: f(index, distance of the centre).
  template <class F>
  void for_cells_in_cone(Vec2 origin, double axis, double half_angle, double range_m, F&& f) const;
  /// Visits the traffic cells (vacated within traffic_memory_s of `t_s`)
  /// whose centres lie within `within_m` of p: f(distance of the centre,
  /// when the cell was vacated).
  template <class F>
  void for_traffic_within(Vec2 p, double t_s, double within_m, F&& f) const;

  const Map& map_;
  ObstacleLayerDef def_;
  double beam_half_angle_rad_;  ///< The sonar's.
  double max_range_m_;          ///< The nearer of the sonar's and the definition's.
  Vec2 origin_;
  int nx_ = 1, ny_ = 1;
  std::vector<Cell> cells_;
  long active_ = 0;  ///< Cells with evidence (bounded above by the grid's size).
  long readings_ = 0, unexplained_ = 0;
};

}  // namespace sectornav::nav
