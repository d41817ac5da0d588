#pragma once
/// \file
/// The sonar's definition: its physical limits, which the sectors are built
/// from (DESIGN.md, "Sonar limits"), and the acoustic model of the simulator.
/// The one part of a scenario that sectors/, sim/ and nav/ all read.

#include <numbers>
#include <vector>

namespace sectornav {

/// The sonar: its physical limits (DESIGN.md, "Sonar limits") and the
/// acoustic model of the simulator.
struct SonarDef {
  /// How the simulator makes a reading. Acoustic: the fan of rays with the
  /// incidence limit, specular bounces and retroreflecting corners. Ray: one
  /// ray along the beam's axis, the nearest surface at any incidence, no
  /// corners or ghosts (the model of MobileSim, AMRISim and Stage). Both keep
  /// the range limits, the noise and the dropouts.
  enum class Model { Acoustic, Ray };
  Model model = Model::Acoustic;
  double min_range_m = 0.0;        ///< Echoes nearer than this are lost (blanking).
  double max_range_m = 0.0;        ///< No echo from farther than this.
  double max_incidence_rad = 0.0;  ///< Largest angle between beam and wall normal that echoes.
  double beam_half_angle_rad = 15.0 * std::numbers::pi / 180.0;  ///< Half-width of a beam.
  int fan_rays = 9;                    ///< Rays cast across the beam per firing.
  double firing_rate_hz = 10.0;        ///< Firings per second of each transducer.
  std::vector<int> firing_order;       ///< Transducers in firing order; empty: 0, 1, ..., n-1.
  double range_noise_m = 0.005;        ///< Range noise standard deviation, constant part.
  double range_noise_fraction = 0.01;  ///< Range noise standard deviation per metre of range.
  double dropout_probability = 0.01;   ///< Chance that a firing hears nothing.
  int max_bounces = 2;                 ///< Specular reflections before a ray is lost.
  /// Echoes that arrive within this distance of the first merge into one
  /// reading; a concave corner among them names it (the strongest return).
  double echo_resolution_m = 0.05;

  /// The three limits of DESIGN.md with every other field at its default.
  static SonarDef limits(double min_range_m, double max_range_m, double max_incidence_rad) {
    SonarDef s;
    s.min_range_m = min_range_m;
    s.max_range_m = max_range_m;
    s.max_incidence_rad = max_incidence_rad;
    return s;
  }
};

}  // namespace sectornav
