// Videos of runs decode in a standard reader: OpenCV reads the MP4 back
// (H.264 through FFmpeg) with the frame count and size that were written, and
// the final frame's PNG has the frame's size.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>

#include "run_exec.hpp"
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
