// Every scenario file shipped in scenarios/ loads and gives a short run: the
// sectors, the roadmap, a path from start to goal and two navigator cycles
// on the simulated robot.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "sectornav/nav/navigator.hpp"
#include "sectornav/robot/description.hpp"
#include "sectornav/sectors/sector_map.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav {
namespace {

std::vector<std::string> scenario_files() {
  std::vector<std::string> out;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios"))
    if (e.path().extension() == ".yaml") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Scenarios, EveryFileLoadsPlansAndRunsTwoCycles) {
  const auto files = scenario_files();
  ASSERT_GE(files.size(), 8u);
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    Scenario sc = load_scenario(f);
    // Every file opens with a comment saying what it exercises.
    std::ifstream in(f);
    std::string first;
    std::getline(in, first);
    EXPECT_EQ(first.rfind("# ", 0), 0u);
    const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
    EXPECT_GT(sm.sectors().size(), 0u);
    nav::Roadmap rm =
        nav::Roadmap::build(sc.map, sm, robot::amigobot().radius_m, sc.planner, sc.sim.seed);
    EXPECT_TRUE(rm.plan(sc.robot.start.position(), sc.robot.goal).has_value());
    sc.navigator.max_iterations = 2;
    sim::SimRobot robot(sc);
    nav::Navigator navigator(robot, sc, sm, rm);
    const nav::RunRecord rec = navigator.run();
    EXPECT_GE(rec.iterations.size(), 1u);
    EXPECT_FALSE(rec.reason.empty());
    EXPECT_GT(rec.travelled_m, 0.0);
  }
}

}  // namespace
}  // namespace sectornav
