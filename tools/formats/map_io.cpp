#include "formats/map_io.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "cli/common.hpp"
#include "sectornav/core/length_text.hpp"
#include "sectornav/core/map.hpp"
#include "sectornav/core/simplify.hpp"

namespace sectornav::tools {

namespace fs = std::filesystem;

namespace {

constexpr double kMm = 0.001;
// An imported scenario's navigator limits per metre of the way from the
// start to the goal (measured on an imported 33 m route: 20 cycles, 990 s
// with a known start; a start anywhere took longer than the default 1200 s).
constexpr double kSecondsPerWayMetre = 60.0;
constexpr double kCyclesPerWayMetre = 1.5;
// The largest raster an import makes (cells): 400 m x 400 m at 2.5 cm.
constexpr double kMaxCells = 256e6;
// Where a traced wall turns by at most this, its facets merge into one wall
// while every vertex they had stays within this many --simplify of it where
// the turns zigzag (an outline that keeps turning one way stays within
// --simplify, as Douglas-Peucker keeps it).
// Measured on AMRISim's scanned maps (docs/maps.md): AMROffice's global
// localization 49.0 -> 51.0 % over three seeds, columbia's 64 -> 72 %.
constexpr double kShallowTurn_rad = 30.0 * std::numbers::pi / 180.0;
constexpr double kShallowTolerance = 3.0;

std::string read_text(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw ScenarioError(path, 0, 0, "is a directory, not a map file");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ScenarioError(
        path, 0, 0,
        std::string("cannot open the map file: ") + (err ? std::strerror(err) : "unreadable"));
  }
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// One whitespace-separated token of a line, with its column (from 1);
// quoted tokens keep their text without the quotes.
struct Token {
  std::string text;
  int column = 0;
  bool quoted = false;
};

std::vector<Token> tokens_of(const std::string& line) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < line.size()) {
    if (line[i] == ' ' || line[i] == '\t') {
      ++i;
      continue;
    }
    Token t;
    t.column = static_cast<int>(i) + 1;
    if (line[i] == '"') {
      const std::size_t end = line.find('"', i + 1);
      t.quoted = true;
      t.text = line.substr(i + 1, end == std::string::npos ? std::string::npos : end - i - 1);
      i = end == std::string::npos ? line.size() : end + 1;
    } else {
      std::size_t end = i;
      while (end < line.size() && line[end] != ' ' && line[end] != '\t') ++end;
      t.text = line.substr(i, end - i);
      i = end;
    }
    out.push_back(std::move(t));
  }
  return out;
}

// ArMap: the header's cairns, then LINES and DATA sections (mm).
MapSource read_armap(const std::string& path, const std::string& text) {
  MapSource m;
  m.file = path;
  m.format = "armap";
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  enum class Section { Header, Lines, Points } section = Section::Header;
  std::optional<Pose2> dock;
  const auto number = [&](const Token& t, const std::string& what) {
    char* end = nullptr;
    const double v = std::strtod(t.text.c_str(), &end);
    if (t.text.empty() || end != t.text.c_str() + t.text.size() || !std::isfinite(v) ||
        std::abs(v) > 1e9)
      throw ScenarioError(path, line_no, t.column,
                          "expected " + what + " (a number), got '" + t.text + "'");
    return v;
  };
  const auto numbers = [&](const std::vector<Token>& tok, std::size_t from, std::size_t count,
                           const std::string& what) {
    if (tok.size() < from + count)
      throw ScenarioError(
          path, line_no,
          tok.empty() ? 1 : tok.back().column + static_cast<int>(tok.back().text.size()),
          "expected " + what);
    std::vector<double> v;
    for (std::size_t k = 0; k < count; ++k) v.push_back(number(tok[from + k], what));
    return v;
  };
  // A rectangle from two corners, turned by `th` about its centre moved by (x, y).
  const auto rectangle = [](double x, double y, double th_deg, const std::vector<double>& c) {
    const Vec2 a{c[0] * kMm, c[1] * kMm}, b{c[2] * kMm, c[3] * kMm};
    const Vec2 mid = (a + b) * 0.5;
    Ring r;
    for (const Vec2 p : {Vec2{a.x, a.y}, Vec2{b.x, a.y}, Vec2{b.x, b.y}, Vec2{a.x, b.y}})
      r.push_back(mid + Vec2{x * kMm, y * kMm} + rotated(p - mid, th_deg * kDeg));
    return r;
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::vector<Token> tok = tokens_of(line);
    if (tok.empty()) continue;
    const std::string& head = tok[0].text;
    const auto ends_with = [&](const char* s) {
      const std::size_t n = std::strlen(s);
      return head.size() >= n && head.compare(head.size() - n, n, s) == 0;
    };
    if (tok.size() == 1 && (head == "LINES" || ends_with("_LINES"))) {
      section = Section::Lines;
      continue;
    }
    if (tok.size() == 1 && (head == "DATA" || ends_with("_DATA"))) {
      section = Section::Points;
      continue;
    }
    if (line_no == 1) continue;  // 2D-Map...
    if (section == Section::Lines) {
      const auto v = numbers(tok, 0, 4, "a line x1 y1 x2 y2 in mm");
      if (tok.size() > 4)
        throw ScenarioError(path, line_no, tok[4].column, "a LINES entry has four numbers");
      m.lines.push_back({{v[0] * kMm, v[1] * kMm}, {v[2] * kMm, v[3] * kMm}});
      continue;
    }
    if (section == Section::Points) {
      const auto v = numbers(tok, 0, 2, "a point x y in mm");
      if (tok.size() > 2)
        throw ScenarioError(path, line_no, tok[2].column, "a DATA entry has two numbers");
      m.points.push_back({v[0] * kMm, v[1] * kMm});
      continue;
    }
    if (head != "Cairn:") continue;  // other metadata: MinPos, MapInfo, ...
    if (tok.size() < 5)
      throw ScenarioError(path, line_no, 1, "a Cairn needs a type, x, y and theta");
    const std::string& type = tok[1].text;
    const auto pose = numbers(tok, 2, 3, "the cairn's x y theta");
    // Type-specific numbers follow the internal name, icon and label.
    const auto extras = [&](const std::string& what) {
      std::size_t at = 5;
      for (int k = 0; k < 3 && at < tok.size(); ++k) ++at;
      return numbers(tok, at, 4, what);
    };
    if (type == "RobotHome" && !m.home) {
      m.home = Pose2{pose[0] * kMm, pose[1] * kMm, wrap_angle(pose[2] * kDeg)};
    } else if (type == "Dock" && !dock) {
      dock = Pose2{pose[0] * kMm, pose[1] * kMm, wrap_angle(pose[2] * kDeg)};
    } else if (type == "Goal" || type == "GoalWithHeading") {
      MapGoal goal{Vec2{pose[0] * kMm, pose[1] * kMm}, std::nullopt, line_no};
      if (type == "GoalWithHeading") goal.heading_rad = wrap_angle(pose[2] * kDeg);
      m.goals.push_back(goal);
    } else if (type == "ForbiddenLine") {
      const auto v = extras("the forbidden line's x1 y1 x2 y2 after its label");
      m.lines.push_back({{v[0] * kMm, v[1] * kMm}, {v[2] * kMm, v[3] * kMm}});
    } else if (type == "ForbiddenArea") {
      m.filled.push_back(
          rectangle(pose[0], pose[1], pose[2], extras("the area's corners x1 y1 x2 y2")));
    } else if (type == "Sim.BoxObstacle") {
      m.objects.push_back(
          rectangle(pose[0], pose[1], pose[2], extras("the box's corners x1 y1 x2 y2")));
    }
  }
  if (!m.home) m.home = dock;
  if (m.lines.empty() && m.points.empty())
    throw ScenarioError(path, 0, 0, "the map holds no LINES and no DATA points");
  return m;
}

// ROS map_server: the YAML and its image (trinary: occupied, free, unknown).
MapSource read_ros(const std::string& path, const std::string& text) {
  MapSource m;
  m.file = path;
  m.format = "ros";
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(path, e.mark.line + 1, e.mark.column + 1, "malformed YAML: " + e.msg);
  }
  const auto fail = [&](const YAML::Node& at, const std::string& msg) {
    const YAML::Mark k = at.Mark();
    throw ScenarioError(path, k.line + 1, k.column + 1, msg);
  };
  const auto need = [&](const char* key) {
    const YAML::Node n = root[key];
    if (!n) fail(root, std::string("a ROS map needs '") + key + "'");
    return n;
  };
  const auto num = [&](const YAML::Node& n, const std::string& what) {
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, what + " must be a number");
    }
    if (!std::isfinite(v)) fail(n, what + " must be a finite number");
    return v;
  };
  const YAML::Node image = need("image");
  if (!image.IsScalar()) fail(image, "image must be a file name");
  m.resolution_m = num(need("resolution"), "resolution");
  // As --resolution's lower bound: finer, the gap-closing disc alone would
  // take gigabytes (a 1e-9 m resolution ran OpenCV out of memory).
  if (!(m.resolution_m >= 0.005 && m.resolution_m <= 10.0))
    fail(root["resolution"], "resolution must be from 0.005 to 10 (metres per pixel)");
  const YAML::Node origin = need("origin");
  if (!origin.IsSequence() || origin.size() != 3)
    fail(origin, "origin must be [x, y, yaw] (metres, radians)");
  m.origin = {num(origin[0], "origin x"), num(origin[1], "origin y")};
  m.yaw_rad = num(origin[2], "origin yaw");
  const double occ_t =
      root["occupied_thresh"] ? num(root["occupied_thresh"], "occupied_thresh") : 0.65;
  const double free_t = root["free_thresh"] ? num(root["free_thresh"], "free_thresh") : 0.196;
  if (!(free_t >= 0.0 && free_t < occ_t && occ_t <= 1.0))
    fail(root["occupied_thresh"] ? root["occupied_thresh"]
         : root["free_thresh"]   ? root["free_thresh"]
                                 : root,
         "thresholds must satisfy 0 <= free_thresh < occupied_thresh <= 1");
  // negate: 0 or 1 as map_server writes it; true or false as YAML people write.
  bool negate = false;
  if (const YAML::Node n = root["negate"]) {
    const std::string t = n.IsScalar() ? n.Scalar() : std::string();
    if (t == "true" || t == "false") {
      negate = t == "true";
    } else {
      const double v = num(n, "negate");
      if (v != 0.0 && v != 1.0) fail(n, "negate must be 0 or 1");
      negate = v == 1.0;
    }
  }
  // mode: trinary (the default) and scale give the same walls (scale's
  // shades between the thresholds are neither free nor occupied); raw takes
  // the pixel as map_server's occupancy value, 0-100, anything else unknown.
  enum class Mode { Trinary, Scale, Raw } mode = Mode::Trinary;
  if (const YAML::Node n = root["mode"]) {
    const std::string t = n.IsScalar() ? n.Scalar() : std::string();
    if (t == "scale")
      mode = Mode::Scale;
    else if (t == "raw")
      mode = Mode::Raw;
    else if (t != "trinary")
      fail(n, "mode must be trinary, scale or raw" +
                  (n.IsScalar() ? ", got '" + t + "'" : std::string(" (a word)")));
  }
  fs::path img = image.as<std::string>();
  if (img.is_relative()) img = fs::path(path).parent_path() / img;
  cv::Mat pixels = cv::imread(img.string(), cv::IMREAD_UNCHANGED);
  if (pixels.empty()) fail(image, "the image " + img.string() + " does not load (PGM or PNG)");
  if (pixels.depth() == CV_16U) pixels.convertTo(pixels, CV_8U, 1.0 / 257.0);
  if (pixels.depth() != CV_8U)
    fail(image, "the image " + img.string() + " has neither 8 nor 16 bits a channel");
  // As map_server: the mean of the colour channels (an alpha channel, the
  // last of two or four, is not one of them).
  const int channels = pixels.channels();
  const int colours = channels == 2 || channels == 4 ? channels - 1 : channels;
  m.rows = pixels.rows;
  m.cols = pixels.cols;
  m.cells.resize(static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(m.cols));
  for (int r = 0; r < m.rows; ++r) {
    const unsigned char* row = pixels.ptr<unsigned char>(r);
    for (int c = 0; c < m.cols; ++c) {
      int sum = 0;
      for (int k = 0; k < colours; ++k) sum += row[c * channels + k];
      double v = static_cast<double>(sum) / colours;
      if (negate) v = 255.0 - v;
      // The occupancy probability; none where raw says unknown.
      std::optional<double> p;
      if (mode != Mode::Raw)
        p = (255.0 - v) / 255.0;
      else if (const long value = std::lround(v); value <= 100)
        p = value / 100.0;
      m.cells[static_cast<std::size_t>(r) * static_cast<std::size_t>(m.cols) +
              static_cast<std::size_t>(c)] = !p            ? 128
                                             : *p > occ_t  ? 255
                                             : *p < free_t ? 0
                                                           : 128;
    }
  }
  return m;
}

// A raster over the map: cell (row, col) covers [x0 + col r, x0 + (col+1) r)
// x [top - (row+1) r, top - row r) of the image's frame, which is the map's
// turned by `yaw` about `about` (a ROS map's origin; else not turned).
struct Grid {
  double x0 = 0, top = 0, res = 0.05;
  int rows = 0, cols = 0;
  Vec2 about;
  double yaw = 0.0;
  // A point of the map in the image's frame, and back.
  Vec2 to_image(Vec2 p) const { return yaw == 0.0 ? p : about + rotated(p - about, -yaw); }
  Vec2 to_map(Vec2 q) const { return yaw == 0.0 ? q : about + rotated(q - about, yaw); }
  // The cell that holds a point of the map.
  cv::Point cell(Vec2 p) const {
    const Vec2 q = to_image(p);
    return {static_cast<int>(std::floor((q.x - x0) / res)),
            static_cast<int>(std::floor((top - q.y) / res))};
  }
  // A cell's centre in the image's frame, and in the map's.
  Vec2 image_centre(int col, int row) const {
    return {x0 + (col + 0.5) * res, top - (row + 0.5) * res};
  }
  Vec2 centre(int col, int row) const { return to_map(image_centre(col, row)); }
  bool inside(cv::Point c) const { return c.x >= 0 && c.y >= 0 && c.x < cols && c.y < rows; }
};

std::string metres(Vec2 p) {
  char b[64];
  std::snprintf(b, sizeof b, "(%.2f, %.2f) m", p.x, p.y);
  return b;
}

// The component of `mask` (4-connected) that holds `seed`, as 255s.
cv::Mat component_of(const cv::Mat& mask, cv::Point seed) {
  cv::Mat labels;
  cv::connectedComponents(mask, labels, 4, CV_32S);
  const int id = labels.at<int>(seed);
  cv::Mat out = labels == id;
  if (id == 0) out.setTo(0);
  return out;
}

// Frees no pixel pair that touches only at a corner: a traced contour then
// never passes through one pixel twice.
void break_diagonal_pinches(cv::Mat& m, cv::Point keep) {
  bool changed = true;
  while (changed) {
    changed = false;
    for (int r = 0; r + 1 < m.rows; ++r) {
      unsigned char* a = m.ptr<unsigned char>(r);
      unsigned char* b = m.ptr<unsigned char>(r + 1);
      for (int c = 0; c + 1 < m.cols; ++c) {
        if (a[c] && b[c + 1] && !a[c + 1] && !b[c]) {
          (cv::Point(c, r) == keep ? b[c + 1] : a[c]) = 0;
          changed = true;
        } else if (a[c + 1] && b[c] && !a[c] && !b[c + 1]) {
          (cv::Point(c + 1, r) == keep ? b[c] : a[c + 1]) = 0;
          changed = true;
        }
      }
    }
  }
}

// The area of a ring's convex hull (Andrew's monotone chain).
double hull_area(Ring pts) {
  std::sort(pts.begin(), pts.end(),
            [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  if (pts.size() < 3) return 0.0;
  Ring hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {  // lower hull
    while (k >= 2 && cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, lower = k + 1; i-- > 0;) {  // upper hull
    while (k >= lower && cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return std::abs(signed_area(hull));
}

// The farthest of `ring`'s vertices from the outline `traced`.
double farthest_off(const Ring& ring, const Ring& traced) {
  double worst = 0.0;
  for (const Vec2 v : ring) worst = std::max(worst, distance_to_ring(traced, v));
  return worst;
}

// A hole whose traced outline fills this share of its convex hull is convex
// (a pillar, a box): the gap closing rounds none of its corners, so a fitted
// wall's corner that stands more than kInventedCorner --simplify off its
// outline was made up (a round pillar fitted as a square, docs/maps.md).
constexpr double kConvexShare = 0.9;
constexpr double kInventedCorner = 1.5;

// A traced ring as walls at `tol` (its room corners restored), valid on its
// own; plain Douglas–Peucker at smaller tolerances, then the plain contour,
// where it is not. A convex `hole` whose fitted walls make up a corner is
// Douglas–Peucker's at `tol` (its facets merged as a wall's).
// Each is moved by `offset` from the traced cell centres onto the walls; a
// ring that does not stay simple so is taken without the offset.
Ring simplified(const Ring& raw, double tol, double close_m, double res, double offset, int level,
                bool hole) {
  const auto valid = [](const Ring& r) { return r.size() >= 3 && !check_ring(r, 1e-6); };
  if (level == 0) {
    // The facets of a jagged scanned wall, one wall (docs/maps.md).
    Ring walls = merge_shallow_turns(vectorize_ring(raw, tol, close_m, 0.5 * close_m),
                                     kShallowTurn_rad, kShallowTolerance * tol, tol);
    if (hole && farthest_off(walls, raw) > kInventedCorner * tol &&
        std::abs(signed_area(raw)) >= kConvexShare * hull_area(raw))
      walls = merge_shallow_turns(simplify_ring(raw, tol), kShallowTurn_rad,
                                  kShallowTolerance * tol, tol);
    if (Ring s = untangle_ring(offset_ring(walls, offset)); valid(s)) return s;
    if (valid(walls)) return walls;
  }
  for (int k = std::max(level, 1); k < 6; ++k) {
    const double t = tol / std::pow(2.0, k);
    if (t < res * 0.25) break;
    const Ring dp = simplify_ring(raw, t);
    if (Ring s = untangle_ring(offset_ring(dp, offset)); valid(s)) return s;
    if (valid(dp)) return dp;
  }
  return simplify_ring(raw, 0.0);
}

}  // namespace

MapSource read_map_file(const std::string& path) {
  const std::string text = read_text(path);
  std::istringstream in(text);
  std::string first;
  while (std::getline(in, first) && first.find_first_not_of(" \t\r") == std::string::npos) {
  }
  const std::size_t at = first.find_first_not_of(" \t");
  if (at != std::string::npos && first.compare(at, 6, "2D-Map") == 0) return read_armap(path, text);
  bool ros = false;
  try {
    const YAML::Node n = YAML::Load(text);
    ros = n.IsMap() && n["image"] && n["resolution"];
  } catch (const YAML::Exception&) {
  }
  if (ros) return read_ros(path, text);
  throw ScenarioError(path, 1, 1,
                      "neither a MobileRobots map (its first line is 2D-Map) nor a ROS "
                      "map_server YAML (with image, resolution and origin)");
}

namespace {

// The occupancy raster of the source (its cells and their placement in `g`):
// lines, points and areas drawn at the import's resolution, or the ROS image.
cv::Mat occupancy(const MapSource& src, const ImportDef& def, const Pose2& start, Grid& g,
                  cv::Mat* edge_free) {
  cv::Mat occ;
  if (src.format == "ros") {
    g.res = src.resolution_m;
    g.x0 = src.origin.x;
    g.rows = src.rows;
    g.cols = src.cols;
    g.top = src.origin.y + src.rows * g.res;
    g.about = src.origin;
    g.yaw = src.yaw_rad;
    // Unknown cells are no free space: the region ends where the mapping did,
    // and so at the image's edge, beyond which the map knows nothing (a map
    // cropped close, a simulator's world drawn to its frame): the image's
    // outermost cells count as occupied, which changes nothing where the
    // mapping ended inside the image. `edge_free` keeps those that were free.
    occ = cv::Mat(src.rows, src.cols, CV_8U, const_cast<unsigned char*>(src.cells.data())) != 0;
    *edge_free = cv::Mat::zeros(occ.size(), CV_8U);
    cv::Mat ring = edge_free->clone();
    cv::rectangle(ring, cv::Rect{0, 0, occ.cols, occ.rows}, 255, 1);
    edge_free->setTo(255, (occ == 0) & (ring != 0));
    occ.setTo(255, ring);
  } else {
    g.res = def.resolution_m;
    Box2 b{{1e300, 1e300}, {-1e300, -1e300}};
    const auto grow = [&](Vec2 p) {
      b.min = {std::min(b.min.x, p.x), std::min(b.min.y, p.y)};
      b.max = {std::max(b.max.x, p.x), std::max(b.max.y, p.y)};
    };
    for (const auto& [a, c] : src.lines) grow(a), grow(c);
    for (const Vec2 p : src.points) grow(p);
    for (const Ring& r : src.filled)
      for (const Vec2 p : r) grow(p);
    grow(start.position());
    const double margin = def.close_m + 4 * g.res;
    g.x0 = b.min.x - margin;
    g.top = b.max.y + margin;
    const double cols = std::ceil((b.max.x - b.min.x + 2 * margin) / g.res);
    const double rows = std::ceil((b.max.y - b.min.y + 2 * margin) / g.res);
    if (cols * rows > kMaxCells)
      throw ScenarioError(src.file, 0, 0,
                          "the map spans " + fixed(b.max.x - b.min.x, 1) + " x " +
                              fixed(b.max.y - b.min.y, 1) + " m: too large at --resolution " +
                              fixed(g.res, 3) + " m");
    g.cols = static_cast<int>(cols);
    g.rows = static_cast<int>(rows);
    occ = cv::Mat::zeros(g.rows, g.cols, CV_8U);
    for (const auto& [a, c] : src.lines) cv::line(occ, g.cell(a), g.cell(c), 255, 1, cv::LINE_8);
    for (const Vec2 p : src.points)
      if (const cv::Point c = g.cell(p); g.inside(c)) occ.at<unsigned char>(c) = 255;
    for (const Ring& r : src.filled) {
      std::vector<cv::Point> poly;
      for (const Vec2 p : r) poly.push_back(g.cell(p));
      cv::fillPoly(occ, std::vector<std::vector<cv::Point>>{poly}, 255);
    }
  }
  return occ;
}
// The free region that holds the start cell `s`: the free cells a disc of
// --close's diameter sweeps from the start, gaps narrower than it shut; an
// error when the start is not in free space or the region is not enclosed.
cv::Mat free_region(const MapSource& src, const ImportDef& def, const Grid& g, const cv::Mat& occ,
                    const Pose2& start) {
  // Where a disc of the gap's diameter fits: walls grown by its radius, so
  // that gaps narrower than --close are shut.
  const int k = std::max(3, 2 * static_cast<int>(std::lround(def.close_m / g.res / 2.0)) + 1);
  const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k});
  cv::Mat grown;
  cv::dilate(occ, grown, disc, {-1, -1}, 1, cv::BORDER_CONSTANT, 0);
  const cv::Point s = g.cell(start.position());
  const std::string where = "(" + fixed(start.x_m, 2) + ", " + fixed(start.y_m, 2) + ") m";
  if (!g.inside(s))
    throw ScenarioError(src.file, 0, 0, "the start " + where + " lies outside the map");
  if (occ.at<unsigned char>(s))
    throw ScenarioError(src.file, 0, 0,
                        "the start " + where +
                            " is not in free space: it lies on a wall, an obstacle or unknown "
                            "ground");
  // The disc's centre nearest to the start (the start may be closer to a wall).
  cv::Point seed{-1, -1};
  for (int rad = 0; rad <= k / 2 && seed.x < 0; ++rad)
    for (int dy = -rad; dy <= rad && seed.x < 0; ++dy)
      for (int dx = -rad; dx <= rad && seed.x < 0; ++dx) {
        const cv::Point c{s.x + dx, s.y + dy};
        if (std::max(std::abs(dx), std::abs(dy)) == rad && g.inside(c) &&
            !grown.at<unsigned char>(c))
          seed = c;
      }
  if (seed.x < 0)
    throw ScenarioError(src.file, 0, 0,
                        "the start " + where +
                            " is not in free space: it lies in a passage "
                            "narrower than --close " +
                            fixed(def.close_m, 2) + " m");
  const cv::Mat centres = component_of(grown == 0, seed);
  // The region must be enclosed: reaching the raster's edge, it leaks to infinity.
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      if ((r != 0 && r != g.rows - 1 && c != 0 && c != g.cols - 1) ||
          !centres.at<unsigned char>(r, c))
        continue;
      throw ScenarioError(src.file, 0, 0,
                          "the free space around the start " + where +
                              " is not enclosed: it reaches the edge of the map at " +
                              metres(g.centre(c, r)) + " (a gap in the walls wider than --close " +
                              fixed(def.close_m, 2) + " m?)");
    }
  // What the disc sweeps there, within the map's free cells: the walls back in
  // place, gaps shut (a bulge of under a cell through a gap of half the disc).
  cv::Mat region;
  cv::dilate(centres, region, disc);
  region.setTo(0, occ != 0);
  region = component_of(region, s);
  // No parts one or two cells thin, no corner-to-corner contacts.
  cv::morphologyEx(region, region, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  if (!region.at<unsigned char>(s))
    throw ScenarioError(src.file, 0, 0, "the start " + where + " is in a passage one cell wide");
  region = component_of(region, s);
  break_diagonal_pinches(region, s);
  region = component_of(region, s);

  return region;
}
// Steps (4-connected, through the region's cells) from the start cell `s`
// to every cell, -1 where unreachable; `visit(cell, steps)` sees each
// reachable cell in order of its steps.
template <class Visit>
std::vector<int> steps_from(const cv::Mat& region, const Grid& g, cv::Point s, Visit&& visit) {
  const auto at = [&](cv::Point p) {
    return static_cast<std::size_t>(p.y) * static_cast<std::size_t>(g.cols) +
           static_cast<std::size_t>(p.x);
  };
  std::vector<int> dist(static_cast<std::size_t>(g.rows) * static_cast<std::size_t>(g.cols), -1);
  std::deque<cv::Point> q{s};
  dist[at(s)] = 0;
  while (!q.empty()) {
    const cv::Point p = q.front();
    q.pop_front();
    const int d = dist[at(p)];
    visit(p, d);
    for (const cv::Point n : {cv::Point(p.x + 1, p.y), cv::Point(p.x - 1, p.y),
                              cv::Point(p.x, p.y + 1), cv::Point(p.x, p.y - 1)}) {
      if (!g.inside(n) || !region.at<unsigned char>(n) || dist[at(n)] >= 0) continue;
      dist[at(n)] = d + 1;
      q.push_back(n);
    }
  }
  return dist;
}
// The reachable cell farthest (in steps) from the start cell `s`, preferring
// cells with room for the robot.
cv::Point farthest_reachable(const cv::Mat& region, const Grid& g, cv::Point s) {
  cv::Mat clearance;
  cv::distanceTransform(region, clearance, cv::DIST_L2, 3);
  const float room = static_cast<float>((0.2 + 0.1) / g.res);
  cv::Point best = s;
  int best_d = -1;
  bool best_roomy = false;
  steps_from(region, g, s, [&](cv::Point p, int d) {
    const bool roomy = clearance.at<float>(p) >= room;
    if ((roomy && (!best_roomy || d > best_d)) || (!best_roomy && !roomy && d > best_d)) {
      best = p;
      best_d = d;
      best_roomy = roomy;
    }
  });
  return best;
}
// The region's boundary and obstacles as simplified rings that pass the
// map's checks as written, into `out`.
void trace_rings(const MapSource& src, const ImportDef& def, const Grid& g, const cv::Mat& region,
                 ImportedMap& out) {
  // The region's outline and its holes, traced at cell centres and simplified.
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> tree;
  cv::findContours(region.clone(), contours, tree, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  int outer = -1;
  double outer_area = -1.0;
  for (std::size_t i = 0; i < contours.size(); ++i)
    if (tree[i][3] < 0)
      if (const double a = std::abs(cv::contourArea(contours[i])); a > outer_area) {
        outer_area = a;
        outer = static_cast<int>(i);
      }
  const auto ring_of = [&](const std::vector<cv::Point>& c) {
    Ring r;
    r.reserve(c.size());
    for (const cv::Point p : c) r.push_back(g.image_centre(p.x, p.y));
    return r;
  };
  std::vector<Ring> raw{ring_of(contours[static_cast<std::size_t>(outer)])};
  for (std::size_t i = 0; i < contours.size(); ++i)
    if (tree[i][3] == outer) raw.push_back(ring_of(contours[i]));
  // Free space on the left of every ring: the boundary counter-clockwise.
  for (std::size_t i = 0; i < raw.size(); ++i)
    if ((signed_area(raw[i]) < 0.0) == (i == 0)) std::reverse(raw[i].begin(), raw[i].end());
  // Cell centres next to a wall lie a cell from a drawn line's cells and half
  // a cell from an occupied cell's edge.
  const double offset = src.format == "ros" ? 0.5 * g.res : g.res;
  std::vector<int> level(raw.size(), 0);
  std::vector<Ring> rings;
  for (std::size_t i = 0; i < raw.size(); ++i)
    rings.push_back(simplified(raw[i], def.simplify_m, def.close_m, g.res, offset, 0, i > 0));
  std::vector<std::size_t> kept;  // indices of raw obstacles kept
  for (std::size_t i = 1; i < rings.size(); ++i)
    if (std::abs(signed_area(rings[i])) >= def.min_area_m2 && rings[i].size() >= 3)
      kept.push_back(i);
    else
      ++out.dropped_obstacles;
  // Traced and simplified in the image's frame (its cells' staircases
  // along the axes), the rings are turned into the map's as written.
  const auto written = [&](const Ring& r) {
    Ring m(r.size());
    std::transform(r.begin(), r.end(), m.begin(), [&](Vec2 q) { return g.to_map(q); });
    return as_written(m, def.units);
  };
  // Rings that cross or touch another are simplified less until none does.
  for (int round = 0;; ++round) {
    std::vector<Ring> obstacles;
    for (const std::size_t i : kept) obstacles.push_back(written(rings[i]));
    const Ring boundary = written(rings[0]);
    const std::optional<MapProblem> p = check_map(boundary, obstacles);
    if (!p) {
      out.boundary = boundary;
      out.obstacles = std::move(obstacles);
      break;
    }
    const std::size_t i = p->polygon < 0 ? 0 : kept[static_cast<std::size_t>(p->polygon)];
    if (round > 200 || level[i] > 6)
      throw ScenarioError(src.file, 0, 0,
                          "the traced map is not valid (" + p->message +
                              "); try a finer --resolution or a smaller --simplify");
    ++level[i];
    rings[i] = level[i] > 5 ? simplify_ring(raw[i], 0.0)
                            : simplified(raw[i], def.simplify_m, def.close_m, g.res, offset,
                                         level[i], i > 0);
  }
}

}  // namespace

ImportedMap import_map(const MapSource& src, const ImportDef& def) {
  ImportedMap out;
  const std::optional<Pose2> start = def.start ? def.start : src.home;
  if (!start)
    throw ScenarioError(src.file, 0, 0,
                        "no start: the map has no RobotHome or Dock cairn; give --start X,Y,H");
  Grid g;
  cv::Mat edge_free;
  const cv::Mat occ = occupancy(src, def, *start, g, &edge_free);
  out.raster_cols = g.cols;
  out.raster_rows = g.rows;
  const cv::Mat region = free_region(src, def, g, occ, *start);
  if (!edge_free.empty()) {
    // The region beside an edge cell that was free: closed at the image's edge.
    cv::Mat near;
    cv::dilate(region, near, cv::Mat::ones(3, 3, CV_8U));
    out.closed_at_image_edge = cv::countNonZero(near & edge_free) > 0;
  }
  const cv::Point s = g.cell(start->position());

  // The goal: given, the map's, or the reachable point farthest from the start
  // with room for the robot.
  const auto reachable = [&](Vec2 p) {
    const cv::Point c = g.cell(p);
    return g.inside(c) && region.at<unsigned char>(c) != 0;
  };
  if (def.goal) {
    out.goal = *def.goal;
    if (!reachable(out.goal))
      throw ScenarioError(
          src.file, 0, 0,
          "the goal " + metres(out.goal) + " is not in the free space that holds the start");
  } else if (!src.goals.empty()) {
    // A building's map may hold goals in places the robot's free space does
    // not reach (outdoors, behind a closed door): the first one it does.
    const auto taken = std::find_if(src.goals.begin(), src.goals.end(),
                                    [&](const MapGoal& goal) { return reachable(goal.point); });
    if (taken == src.goals.end()) {
      const MapGoal& first = src.goals.front();
      throw ScenarioError(
          src.file, first.line, 1,
          src.goals.size() == 1
              ? "the map's goal " + metres(first.point) +
                    " is not in the free space that holds the start; give --goal X,Y"
              : "none of the map's " + std::to_string(src.goals.size()) +
                    " goals is in the free space that holds the start (this one at " +
                    metres(first.point) + " is the first); give --goal X,Y");
    }
    out.goal = taken->point;
    out.goal_heading_rad = taken->heading_rad;
    out.goal_line = taken->line;
    out.goals_skipped = static_cast<std::size_t>(taken - src.goals.begin());
  } else {
    const cv::Point best = farthest_reachable(region, g, s);
    out.goal = g.centre(best.x, best.y);
    out.goal_chosen = true;
  }
  out.start = *start;
  {
    const cv::Point c = g.cell(out.goal);
    const std::vector<int> steps = steps_from(region, g, s, [](cv::Point, int) {});
    const int n = steps[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(g.cols) +
                        static_cast<std::size_t>(c.x)];
    out.way_m = std::max(norm(out.goal - out.start.position()), std::max(0, n) * g.res);
  }
  trace_rings(src, def, g, region, out);
  // The map's boxes that stand in free space become the world's objects.
  const Map known(out.boundary, out.obstacles);
  for (const Ring& box : src.objects) {
    bool inside = !check_ring(box, 1e-6).has_value();
    for (const Vec2 v : box) inside = inside && known.in_free_space(v);
    inside = inside && !inside_ring(box, out.start.position()) && !inside_ring(box, out.goal);
    if (inside)
      out.objects.push_back(box);
    else
      ++out.dropped_objects;
  }
  return out;
}

Ring as_written(const Ring& r, LengthUnit units) {
  const double per = metres_per(units);
  const int dec = length_decimals(units);
  const auto written = [&](double metres) {
    return std::strtod(fixed(metres / per, dec).c_str(), nullptr) * per;
  };
  Ring out;
  out.reserve(r.size());
  for (const Vec2 v : r) {
    const Vec2 w{written(v.x), written(v.y)};
    if (out.empty() || out.back().x != w.x || out.back().y != w.y) out.push_back(w);
  }
  while (out.size() > 1 && out.front().x == out.back().x && out.front().y == out.back().y)
    out.pop_back();
  return out;
}

std::string scenario_yaml(const ImportedMap& m, LengthUnit units, const std::string& name,
                          const std::string& from) {
  const double per = metres_per(units);
  const int dec = length_decimals(units);
  const auto num = [&](double metres) {
    std::string s = fixed(metres / per, dec);
    if (s == "-0" || s.find_first_not_of("-0.") == std::string::npos) s = fixed(0.0, dec);
    return s;
  };
  const auto ring = [&](const Ring& r, const std::string& indent) {
    std::string s = "[";
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (i) s += (i % 6 == 0) ? ",\n" + indent : ", ";
      s += "[" + num(r[i].x) + ", " + num(r[i].y) + "]";
    }
    return s + "]";
  };
  std::ostringstream y;
  y << "# " << from << "\n";
  if (m.closed_at_image_edge)
    y << "# The free space reached the image's edge: the boundary closes it there.\n";
  y << "name: " << name << "\n";
  y << "units: " << unit_name(units) << "\n";
  y << "map:\n  boundary: " << ring(m.boundary, "    ") << "\n";
  if (!m.obstacles.empty()) {
    y << "  obstacles:\n";
    for (const Ring& r : m.obstacles) y << "    - " << ring(r, "      ") << "\n";
  }
  if (!m.objects.empty()) {
    y << "world:\n  unknown_obstacles:\n";
    for (const Ring& r : m.objects) y << "    - polygon: " << ring(r, "        ") << "\n";
  }
  y << "robot:\n  start: [" << num(m.start.x_m) << ", " << num(m.start.y_m) << ", "
    << fixed(m.start.heading_rad / kDeg, 1) << "]\n";
  y << "  goal: [" << num(m.goal.x) << ", " << num(m.goal.y);
  if (m.goal_heading_rad) y << ", " << fixed(*m.goal_heading_rad / kDeg, 1);
  y << "]" << (m.goal_chosen ? "  # the reachable point farthest from the start" : "") << "\n";
  // A long way needs more time and cycles than the navigator's defaults
  // give (1200 s, 40): a run drives, scans and localizes about every 1.5 m,
  // half a minute each. Written only where the way asks for more.
  const double time_s = std::ceil(kSecondsPerWayMetre * m.way_m / 100.0) * 100.0;
  const int cycles = static_cast<int>(std::ceil(kCyclesPerWayMetre * m.way_m));
  if (time_s > nav::NavigatorDef{}.max_time_s || cycles > nav::NavigatorDef{}.max_iterations)
    y << "navigator:  # for a way of " << fixed(m.way_m, 1) << " m from the start to the goal\n"
      << "  max_time: " << fixed(std::max(time_s, nav::NavigatorDef{}.max_time_s), 0) << "\n"
      << "  max_iterations: " << std::max(cycles, nav::NavigatorDef{}.max_iterations) << "\n";
  // The paper's sonar: 5 in to 100 in, walls heard within 15 degrees of normal.
  y << "sonar:\n  min_range: " << num(5 * 0.0254) << "\n  max_range: " << num(100 * 0.0254)
    << "\n  max_incidence: 15\n";
  return y.str();
}

std::string armap_text(const Scenario& sc, bool with_unknown) {
  std::vector<std::pair<Vec2, Vec2>> lines;
  for (const Ring& r : sc.map.rings())
    for (std::size_t i = 0; i < r.size(); ++i) lines.push_back({r[i], r[(i + 1) % r.size()]});
  std::vector<Ring> boxes;
  if (with_unknown)
    for (const sim::UnknownObstacle& u : sc.world.unknown_obstacles) {
      Box2 b;
      if (u.shape == sim::UnknownObstacle::Shape::Circle)
        b = {{u.center.x - u.radius_m, u.center.y - u.radius_m},
             {u.center.x + u.radius_m, u.center.y + u.radius_m}};
      else
        b = bounding_box(u.polygon);
      boxes.push_back({b.min, b.max});
    }
  const auto mm = [](double m) { return std::to_string(std::lround(m / kMm)); };
  const Box2 bounds = sc.map.bounds();
  std::ostringstream t;
  t << "2D-Map\n";
  t << "MinPos: " << mm(bounds.min.x) << " " << mm(bounds.min.y) << "\n";
  t << "MaxPos: " << mm(bounds.max.x) << " " << mm(bounds.max.y) << "\n";
  t << "NumPoints: 0\n";
  t << "LineMinPos: " << mm(bounds.min.x) << " " << mm(bounds.min.y) << "\n";
  t << "LineMaxPos: " << mm(bounds.max.x) << " " << mm(bounds.max.y) << "\n";
  t << "NumLines: " << lines.size() << "\n";
  if (!boxes.empty())
    // AMRISim makes a SectorType an obstacle when Sim.Obstacle=yes is its last parameter.
    t << "MapInfo: SectorType Name=Sim.BoxObstacle \"Label=Sim.BoxObstacle\" \"Desc=An object "
         "the robot's map does not have\" Shape=Plain \"Color0=0x00FF00\" Sim.Obstacle=yes\n";
  const auto deg = [](double rad) { return fixed(rad / kDeg, 1); };
  t << "Cairn: RobotHome " << mm(sc.robot.start.x_m) << " " << mm(sc.robot.start.y_m) << " "
    << deg(sc.robot.start.heading_rad) << " \"\" ICON \"start\"\n";
  if (sc.robot.goal_heading_rad)
    t << "Cairn: GoalWithHeading " << mm(sc.robot.goal.x) << " " << mm(sc.robot.goal.y) << " "
      << deg(*sc.robot.goal_heading_rad) << " \"\" ICON \"goal\"\n";
  else
    t << "Cairn: Goal " << mm(sc.robot.goal.x) << " " << mm(sc.robot.goal.y)
      << " 0.0 \"\" ICON \"goal\"\n";
  for (const Ring& b : boxes)
    t << "Cairn: Sim.BoxObstacle 0 0 0.0 \"\" ICON \"\" " << mm(b[0].x) << " " << mm(b[0].y) << " "
      << mm(b[1].x) << " " << mm(b[1].y) << "\n";
  t << "LINES\n";
  for (const auto& [a, b] : lines)
    t << mm(a.x) << " " << mm(a.y) << " " << mm(b.x) << " " << mm(b.y) << "\n";
  t << "DATA\n";
  return t.str();
}

}  // namespace sectornav::tools
