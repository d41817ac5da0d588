#pragma once
/// \file
/// What produced a simulated echo: ground truth that only a simulator has.
/// It is not part of the Robot interface (a real robot's readings carry
/// none, and the navigator must not depend on it); a SimRobot keeps the truth
/// of every reading it gave in its EchoLog, where tools and tests look it up.

#include <cstddef>
#include <map>
#include <optional>
#include <utility>

#include "sectornav/robot/robot.hpp"

namespace sectornav::sim {

/// What produced an echo.
enum class EchoSource { Wall, Corner, UnknownObstacle, Ghost, None };

/// The ground truth of a reading.
struct EchoTruth {
  EchoSource source = EchoSource::None;
  int feature_id = -1;  ///< Wall or corner id (as in the sector map), else -1.
};

/// The truth of every reading a simulated robot gave, by transducer and
/// firing time (one transducer fires at a time).
class EchoLog {
 public:
  void add(const robot::SonarReading& r, EchoTruth t) { truth_[{r.sonar, r.t_s}] = t; }
  /// The truth of `r`; std::nullopt for a reading this robot did not give.
  std::optional<EchoTruth> find(const robot::SonarReading& r) const {
    const auto it = truth_.find({r.sonar, r.t_s});
    if (it == truth_.end()) return std::nullopt;
    return it->second;
  }
  std::size_t size() const { return truth_.size(); }

 private:
  std::map<std::pair<int, double>, EchoTruth> truth_;
};

}  // namespace sectornav::sim
