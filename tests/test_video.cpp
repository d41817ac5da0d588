// Videos of runs decode in a standard reader: OpenCV reads the MP4 back
// (H.264 through FFmpeg) with the frame count and size that were written, and
// the final frame's PNG has the frame's size.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <filesystem>

#include "backends/robots.hpp"
#include "backends/run_exec.hpp"
#include "render/opencv_canvas.hpp"
#include "render/run_scene.hpp"
#include "render/run_video.hpp"
#include "render/style.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/robot/description.hpp"
#include "sectornav/sectors/sector_map.hpp"

namespace sectornav::tools {
namespace {

TEST(Video, TheMp4DecodesWithTheFramesAndSizeWritten) {
  Scenario sc = load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/paper_lab.yaml");
  sc.navigator.max_iterations = 1;
  const auto dir = std::filesystem::temp_directory_path() / "sectornav_test_video";
  std::filesystem::create_directories(dir);
  VideoOutput v;
  v.mp4 = (dir / "lab.mp4").string();
  v.png = (dir / "lab.png").string();
  v.def.width_px = 480;
  v.def.height_px = 320;
  v.def.fps = 10;
  v.def.speed = 20;
  const RunOutcome r = execute_run(sc, BackendOptions{}, nullptr, false, &v);
  ASSERT_EQ(r.rec.iterations.size(), 1u);
  // One frame per speed / fps seconds of the run, plus a second held at the end.
  const double run_s = r.rec.trail.back().t_s - r.rec.trail.front().t_s;
  EXPECT_NEAR(r.video.frames, std::floor(run_s / 2.0) + 1 + 10, 2);

  cv::VideoCapture cap(v.mp4);
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH)), 480);
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT)), 320);
  const int fourcc = static_cast<int>(cap.get(cv::CAP_PROP_FOURCC));
  EXPECT_EQ(fourcc, cv::VideoWriter::fourcc('a', 'v', 'c', '1'));
  int decoded = 0;
  cv::Mat frame, first;
  while (cap.read(frame)) {
    if (decoded == 0) first = frame.clone();
    ++decoded;
  }
  EXPECT_EQ(decoded, r.video.frames);
  // Not a blank video: the first frame has the map's black walls and white paper.
  ASSERT_FALSE(first.empty());
  double lo = 0, hi = 0;
  cv::minMaxLoc(first.reshape(1), &lo, &hi);
  EXPECT_LT(lo, 40);
  EXPECT_GT(hi, 215);

  const cv::Mat png = cv::imread(v.png);
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.cols, 480);
  EXPECT_EQ(png.rows, 320);
  std::filesystem::remove_all(dir);
}

// The heads-up column: a long outcome ("no path from (x, y) to the goal
// (x, y)") and a word longer than the column are wrapped so that every line,
// as OpenCV draws it, fits; nothing is lost but the spaces broken at.
TEST(Video, HeadsUpLinesAreWrappedInsideTheColumn) {
  const OpenCvCanvas c(1280, 720, Box2{{0, 0}, {5, 5}}, 330);
  const double column = 330 - 18;
  const std::string outcome =
      "not reached: no path from (3.694, 0.718) m to the goal (11.200, 0.900) m after 2 bumps";
  const std::string word(120, 'x');
  for (const std::string& text : {outcome, word, std::string("short")}) {
    const auto lines = wrap_text(c, text, column, 12);
    ASSERT_FALSE(lines.empty());
    std::string joined;
    for (const std::string& l : lines) {
      EXPECT_LE(c.screen_text_width_px(l, 12), column) << l;
      EXPECT_FALSE(l.empty());
      joined += l;
    }
    std::string squeezed = text;
    squeezed.erase(std::remove(squeezed.begin(), squeezed.end(), ' '), squeezed.end());
    joined.erase(std::remove(joined.begin(), joined.end(), ' '), joined.end());
    EXPECT_EQ(joined, squeezed);
  }
  EXPECT_GT(wrap_text(c, outcome, column, 12).size(), 1u);
  EXPECT_EQ(wrap_text(c, "short", column, 12).size(), 1u);
}

// A frame draws each mover where its path puts it at the frame's time (the
// filled colour of moving obstacles at its centre), and not where it was.
TEST(Video, MoversAreDrawnWhereTheyAreAtTheFramesTime) {
  Scenario sc = parse_scenario(R"(units: m
map: {boundary: [[0,0],[8,0],[8,4],[0,4]]}
world: {movers: [{circle: {radius: 0.3}, path: [[5, 3], [7, 3]], speed: 0.5}]}
robot: {start: [1, 1, 0], goal: [2, 1]}
sonar: {min_range: 0.1, max_range: 3, max_incidence: 15}
)",
                               "movers.yaml");
  sc.navigator.max_iterations = 1;
  const RunOutcome r = execute_run(sc, BackendOptions{}, nullptr, false);
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const RunTimeline tl(r.rec, sc.localizer.k);
  OpenCvCanvas c(800, 480, sc.map.bounds(), kRunLegendPx);
  SceneOptions o;
  o.sectors_map = &sm;
  o.echoes = r.echoes.get();
  o.sectors = false;
  draw_run_frame(c, sc, r.rec, tl, 4.0, robot::amigobot().footprint, o);
  auto color_at = [&](Vec2 p) {
    const cv::Point2d px = c.to_px(p);
    return c.image().at<cv::Vec3b>(static_cast<int>(px.y), static_cast<int>(px.x));
  };
  const cv::Vec3b mover(style::kMoverFill.b, style::kMoverFill.g,
                        style::kMoverFill.r);  // BGR of the moving obstacles' fill
  EXPECT_EQ(color_at(sc.world.movers[0].position_at(4.0)), mover);  // at (7, 3)
  EXPECT_NE(color_at({5, 3}), mover);                               // where it started
}

TEST(Video, AnUnwritableFileIsAClearError) {
  Scenario sc = load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/paper_lab.yaml");
  sc.navigator.max_iterations = 1;
  VideoOutput v;
  v.mp4 = "/nonexistent-dir/run.mp4";
  try {
    execute_run(sc, BackendOptions{}, nullptr, false, &v);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/run.mp4"), std::string::npos);
  }
}

}  // namespace
}  // namespace sectornav::tools
