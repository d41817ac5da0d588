// Videos of runs decode in a standard reader: OpenCV reads the MP4 back
// (H.264 through FFmpeg) with the frame count and size that were written, and
// the final frame's PNG has the frame's size.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <filesystem>

#include "opencv_canvas.hpp"
#include "run_exec.hpp"
#include "run_scene.hpp"
#include "run_video.hpp"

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
