#include "scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

namespace sectornav {

ScenarioError::ScenarioError(std::string file, int line, int column, std::string message)
    : std::runtime_error(line > 0 ? file + ":" + std::to_string(line) + ":" +
                                        std::to_string(column) + ": " + message
                                  : file + ": " + message),
      file_(std::move(file)),
      line_(line),
      column_(column),
      message_(std::move(message)) {}

namespace {

// Coordinates and lengths beyond this are rejected: the exact kernel's
// predicates stay fast and the simulator's single-precision physics keeps
// millimetres up to here (Box2D's float has 24 bits: 10 km at 1 mm).
constexpr double kMaxSpanM = 10000.0;
// The largest value of a key whose documented range is open above.
constexpr double kLarge = 1e6;

// Reads YAML nodes into definition structs, raising ScenarioError located at
// the node at fault.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const {
    // A node that an override put in: the override is the place to name.
    for (const Given& g : given_)
      for (const YAML::Node& n : g.nodes)
        if (at.IsDefined() && n.is(at))
          throw ScenarioError(source_, 0, 0, "--set " + g.text + ": " + message);
    std::string with;
    for (const Given& g : given_) with += (with.empty() ? " (with --set " : ", --set ") + g.text;
    const YAML::Mark m = at.Mark();
    throw ScenarioError(source_, m.line + 1, m.column + 1,
                        message + (with.empty() ? "" : with + ")"));
  }

  // Puts override `o` into `root`, remembering the nodes it made.
  void apply(YAML::Node root, const ScenarioOverride& o) {
    Given g{o.text(), {}};
    const auto refuse = [&](const std::string& why) {
      throw ScenarioError(source_, 0, 0, "--set " + g.text + ": " + why);
    };
    std::vector<std::string> path;
    for (std::size_t at = 0;;) {
      const std::size_t dot = o.key.find('.', at);
      path.push_back(o.key.substr(at, dot == std::string::npos ? std::string::npos : dot - at));
      if (path.back().empty())
        refuse("the key must be a dotted path of names such as slip.friction");
      if (dot == std::string::npos) break;
      at = dot + 1;
    }
    YAML::Node value;
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::ParserException& e) {
      refuse("malformed YAML value: " + e.msg);
    }
    YAML::Node node = root;
    std::string so_far;
    for (std::size_t i = 0; i < path.size(); ++i) {
      const std::string& name = path[i];
      const bool last = i + 1 == path.size();
      if (node.IsSequence()) {
        const bool digits = name.find_first_not_of("0123456789") == std::string::npos;
        const std::size_t k = digits && name.size() < 9 ? std::stoul(name) : node.size();
        if (k >= node.size())
          refuse(so_far + " is a list of " + std::to_string(node.size()) + " entries; '" + name +
                 "' is not an index from 0 to " + std::to_string(node.size() - 1));
        if (last) node[k] = value;
        node.reset(node[k]);
      } else if (node.IsMap() || node.IsNull()) {
        const bool fresh = !node[name];
        if (last)
          node[name] = value;
        else if (fresh || node[name].IsNull())
          node[name] = YAML::Node(YAML::NodeType::Map);
        if (fresh)
          for (auto it = node.begin(); it != node.end(); ++it)
            if (it->first.IsScalar() && it->first.Scalar() == name) g.nodes.push_back(it->first);
        YAML::Node child = node[name];
        if (fresh && !last) g.nodes.push_back(child);
        node.reset(child);
      } else {
        refuse(so_far + " is a value, not a mapping with '" + name + "'");
      }
      so_far += (so_far.empty() ? "" : ".") + name;
    }
    collect(value, g.nodes);
    given_.push_back(std::move(g));
  }

  // A mapping whose keys must all be in `allowed`.
  void expect_map(const YAML::Node& node, const std::string& what,
                  std::initializer_list<const char*> allowed) const {
    if (!node.IsMap()) fail(node, what + " must be a mapping");
    std::set<std::string> keys(allowed.begin(), allowed.end());
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) fail(it->first, "keys of " + what + " must be names");
      const std::string k = it->first.Scalar();
      if (!keys.count(k)) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        fail(it->first, "unknown key '" + k + "' in " + what + " (expected one of: " + list + ")");
      }
    }
  }

  YAML::Node require(const YAML::Node& map, const char* key, const std::string& what) const {
    const YAML::Node n = map[key];
    if (!n) fail(map, "missing required key '" + std::string(key) + "' in " + what);
    return n;
  }

  // A finite number: YAML's .inf and .nan are numbers to yaml-cpp, not to us.
  double number(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + " must be a number");
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, what + " must be a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(n, what + " must be a finite number, got '" + n.Scalar() + "'");
    return v;
  }

  // A length in metres (already scaled) within the span a map may have.
  double length(const YAML::Node& n, const std::string& what, double metres) const {
    if (std::abs(metres) > kMaxSpanM)
      fail(n, what + " is " + n.Scalar() + ", beyond the " + std::to_string(int(kMaxSpanM / 1000)) +
                  " km a scenario may span");
    return metres;
  }

  std::string text(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + " must be a string");
    return n.Scalar();
  }

  std::vector<double> numbers(const YAML::Node& n, const std::string& what, std::size_t min_count,
                              std::size_t max_count) const {
    if (!n.IsSequence()) fail(n, what + " must be a list of numbers");
    if (n.size() < min_count || n.size() > max_count) {
      const std::string count =
          min_count == max_count ? std::to_string(min_count)
                                 : std::to_string(min_count) + " or " + std::to_string(max_count);
      fail(n, what + " must have " + count + " numbers, got " + std::to_string(n.size()));
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back(number(n[i], what));
    return out;
  }

  Vec2 point(const YAML::Node& n, const std::string& what, double scale) const {
    const auto v = numbers(n, what, 2, 2);
    return {length(n[0], what, v[0] * scale), length(n[1], what, v[1] * scale)};
  }

  Ring ring(const YAML::Node& n, const std::string& what, double scale) const {
    if (!n.IsSequence()) fail(n, what + " must be a list of [x, y] vertices");
    Ring r;
    for (std::size_t i = 0; i < n.size(); ++i)
      r.push_back(point(n[i], what + " vertex " + std::to_string(i), scale));
    return r;
  }

  std::uint64_t seed(const YAML::Node& n, const std::string& what) const {
    const double v = number(n, what);
    if (v != std::floor(v) || v < 0 || v > 9007199254740992.0)
      fail(n, what + " must be a whole number from 0 to 2^53");
    return static_cast<std::uint64_t>(v);
  }

  const std::string& source() const { return source_; }

 private:
  // An override's text and the nodes it put into the tree.
  struct Given {
    std::string text;
    std::vector<YAML::Node> nodes;
  };

  static void collect(const YAML::Node& n, std::vector<YAML::Node>& out) {
    out.push_back(n);
    if (n.IsSequence())
      for (std::size_t i = 0; i < n.size(); ++i) collect(n[i], out);
    if (n.IsMap())
      for (auto it = n.begin(); it != n.end(); ++it) {
        out.push_back(it->first);
        collect(it->second, out);
      }
  }

  std::vector<Given> given_;
  std::string source_;
};

// Location of a map problem: the vertex if named, else the polygon.
YAML::Node problem_node(const YAML::Node& polygon, const MapProblem& p) {
  if (p.vertex >= 0 && polygon.IsSequence() && p.vertex < static_cast<int>(polygon.size()))
    return polygon[p.vertex];
  return polygon;
}

// An optional number with a range check; `lo_open`/`hi_open` exclude the ends.
struct Bounds {
  double lo = -1e300, hi = 1e300;
  bool lo_open = false, hi_open = false;
  std::string expected;  // e.g. "a probability in [0, 1]"
};

double optional_number(const Reader& r, const YAML::Node& map, const char* key,
                       const std::string& what, double fallback, const Bounds& b) {
  const YAML::Node n = map[key];
  if (!n) return fallback;
  const double v = r.number(n, what);
  const bool ok = (b.lo_open ? v > b.lo : v >= b.lo) && (b.hi_open ? v < b.hi : v <= b.hi);
  if (!ok) r.fail(n, what + " must be " + b.expected + ", got " + n.Scalar());
  return v;
}

int optional_int(const Reader& r, const YAML::Node& map, const char* key, const std::string& what,
                 int fallback, int lo, int hi) {
  const YAML::Node n = map[key];
  if (!n) return fallback;
  const double v = r.number(n, what);
  if (v != std::floor(v) || v < lo || v > hi)
    r.fail(n, what + " must be a whole number from " + std::to_string(lo) + " to " +
                  std::to_string(hi) + ", got " + n.Scalar());
  return static_cast<int>(v);
}

sim::Mover read_mover(const Reader& r, const YAML::Node& item, std::size_t k, const Map& map,
                      double scale) {
  const std::string what = "world.movers[" + std::to_string(k) + "]";
  r.expect_map(item, what, {"circle", "polygon", "path", "speed", "loop"});
  sim::Mover m;
  if (static_cast<bool>(item["circle"]) == static_cast<bool>(item["polygon"]))
    r.fail(item, what + " must have exactly one of 'circle' or 'polygon'");
  if (const YAML::Node c = item["circle"]) {
    r.expect_map(c, what + ".circle", {"radius"});
    m.shape = sim::UnknownObstacle::Shape::Circle;
    const YAML::Node rad = r.require(c, "radius", what + ".circle");
    m.radius_m =
        r.length(rad, what + ".circle.radius", r.number(rad, what + ".circle.radius") * scale);
    if (!(m.radius_m > 0.0)) r.fail(rad, what + ".circle.radius must be positive");
  } else {
    const YAML::Node pn = item["polygon"];
    m.shape = sim::UnknownObstacle::Shape::Polygon;
    m.polygon = r.ring(pn, what + ".polygon", scale);
    if (auto p = check_ring(m.polygon, 1e-9))
      r.fail(problem_node(pn, *p), what + ": " + p->message);
    if (!inside_ring(m.polygon, {0, 0}))
      r.fail(pn, what + ".polygon is about the mover's centre and must contain [0, 0]");
  }
  const YAML::Node path = r.require(item, "path", what);
  if (!path.IsSequence() || path.size() == 0)
    r.fail(path, what + ".path must be a list of [x, y] waypoints");
  for (std::size_t i = 0; i < path.size(); ++i) {
    const std::string wp = what + ".path[" + std::to_string(i) + "]";
    m.path.push_back(r.point(path[i], wp, scale));
    if (!inside_ring(map.boundary(), m.path.back()))
      r.fail(path[i], wp + " must lie inside the boundary");
  }
  const YAML::Node speed = r.require(item, "speed", what);
  m.speed_mps = r.length(speed, what + ".speed", r.number(speed, what + ".speed") * scale);
  if (!(m.speed_mps >= 0.0 && m.speed_mps <= 10.0))
    r.fail(speed, what + ".speed must be from 0 to 10 m/s, got " + speed.Scalar() +
                      " (scenario units per second)");
  if (const YAML::Node loop = item["loop"]) {
    if (!loop.IsScalar() || (loop.Scalar() != "true" && loop.Scalar() != "false"))
      r.fail(loop, what + ".loop must be true or false, got '" + loop.Scalar() + "'");
    m.loop = loop.Scalar() == "true";
  }
  return m;
}

SonarDef read_sonar(const Reader& r, const YAML::Node& n, double scale) {
  r.expect_map(n, "sonar",
               {"min_range", "max_range", "max_incidence", "beam_half_angle", "fan_rays",
                "firing_rate", "firing_order", "range_noise", "range_noise_fraction", "dropout",
                "max_bounces", "echo_resolution", "model"});
  SonarDef s;
  if (const YAML::Node m = n["model"]) {
    const std::string t = r.text(m, "sonar.model");
    if (t == "acoustic") {
      s.model = SonarDef::Model::Acoustic;
    } else if (t == "ray") {
      s.model = SonarDef::Model::Ray;
    } else {
      r.fail(m, "unknown sonar.model '" + t + "' (expected acoustic or ray)");
    }
  }
  const YAML::Node lo = r.require(n, "min_range", "sonar");
  const YAML::Node hi = r.require(n, "max_range", "sonar");
  const YAML::Node inc = r.require(n, "max_incidence", "sonar");
  s.min_range_m = r.length(lo, "sonar.min_range", r.number(lo, "sonar.min_range") * scale);
  s.max_range_m = r.length(hi, "sonar.max_range", r.number(hi, "sonar.max_range") * scale);
  const double inc_deg = r.number(inc, "sonar.max_incidence");
  if (!(s.min_range_m > 0.0)) r.fail(lo, "sonar.min_range must be positive");
  if (!(s.max_range_m > 0.0)) r.fail(hi, "sonar.max_range must be positive");
  if (!(s.min_range_m < s.max_range_m))
    r.fail(lo, "sonar.min_range must be smaller than sonar.max_range");
  if (!(inc_deg > 0.0 && inc_deg < 90.0))
    r.fail(inc, "sonar.max_incidence must lie strictly between 0 and 90 degrees");
  s.max_incidence_rad = inc_deg * kDeg;

  const Bounds angle{0, 90, true, true, "an angle strictly between 0 and 90 degrees"};
  const Bounds positive{0, kLarge, true, false, "positive (at most 1e6)"};
  const Bounds non_negative{0, kLarge, false, false, "zero or positive (at most 1e6)"};
  const Bounds probability{0, 1, false, false, "a probability in [0, 1]"};
  s.beam_half_angle_rad = optional_number(r, n, "beam_half_angle", "sonar.beam_half_angle",
                                          s.beam_half_angle_rad / kDeg, angle) *
                          kDeg;
  s.fan_rays = optional_int(r, n, "fan_rays", "sonar.fan_rays", s.fan_rays, 1, 1000);
  s.firing_rate_hz =
      optional_number(r, n, "firing_rate", "sonar.firing_rate", s.firing_rate_hz, positive);
  s.range_noise_m = optional_number(r, n, "range_noise", "sonar.range_noise",
                                    s.range_noise_m / scale, non_negative) *
                    scale;
  s.range_noise_fraction =
      optional_number(r, n, "range_noise_fraction", "sonar.range_noise_fraction",
                      s.range_noise_fraction, non_negative);
  s.dropout_probability =
      optional_number(r, n, "dropout", "sonar.dropout", s.dropout_probability, probability);
  s.echo_resolution_m = optional_number(r, n, "echo_resolution", "sonar.echo_resolution",
                                        s.echo_resolution_m / scale, non_negative) *
                        scale;
  s.max_bounces = optional_int(r, n, "max_bounces", "sonar.max_bounces", s.max_bounces, 0, 16);
  if (const YAML::Node order = n["firing_order"]) {
    if (!order.IsSequence() || order.size() == 0)
      r.fail(order, "sonar.firing_order must be a non-empty list of transducer indices");
    std::set<int> seen;
    for (std::size_t k = 0; k < order.size(); ++k) {
      const double v = r.number(order[k], "sonar.firing_order");
      if (v != std::floor(v) || v < 0 || v > 7)
        r.fail(order[k], "sonar.firing_order entries must be transducer indices 0 to 7");
      if (!seen.insert(static_cast<int>(v)).second)
        r.fail(order[k], "sonar.firing_order names transducer " +
                             std::to_string(static_cast<int>(v)) + " twice");
      s.firing_order.push_back(static_cast<int>(v));
    }
  }
  return s;
}

sim::SlipDef read_slip(const Reader& r, const YAML::Node& n, double scale) {
  r.expect_map(n, "slip",
               {"friction", "floor_patches", "wheel_diameter_ratio", "wheelbase_ratio",
                "slip_noise", "payload_offset"});
  sim::SlipDef s;
  const Bounds mu{0, 10, true, false, "a friction coefficient in (0, 10]"};
  const Bounds ratio{0.5, 2, false, false, "a ratio between 0.5 and 2"};
  s.friction = optional_number(r, n, "friction", "slip.friction", s.friction, mu);
  s.wheel_diameter_ratio = optional_number(
      r, n, "wheel_diameter_ratio", "slip.wheel_diameter_ratio", s.wheel_diameter_ratio, ratio);
  s.wheelbase_ratio =
      optional_number(r, n, "wheelbase_ratio", "slip.wheelbase_ratio", s.wheelbase_ratio, ratio);
  s.slip_noise = optional_number(r, n, "slip_noise", "slip.slip_noise", s.slip_noise,
                                 Bounds{0, 1, false, true, "a fraction in [0, 1)"});
  if (const YAML::Node off = n["payload_offset"]) {
    s.payload_offset = r.point(off, "slip.payload_offset [x, y]", scale);
    if (norm(s.payload_offset) > 0.1)
      r.fail(off, "slip.payload_offset must stay within 0.1 m of the robot's centre of mass");
  }
  if (const YAML::Node list = n["floor_patches"]; list && !list.IsNull()) {
    if (!list.IsSequence()) r.fail(list, "slip.floor_patches must be a list");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const YAML::Node item = list[k];
      const std::string what = "slip.floor_patches[" + std::to_string(k) + "]";
      r.expect_map(item, what, {"polygon", "friction"});
      sim::FloorPatch patch;
      const YAML::Node pn = r.require(item, "polygon", what);
      patch.polygon = r.ring(pn, what + ".polygon", scale);
      if (auto p = check_ring(patch.polygon, 1e-9))
        r.fail(problem_node(pn, *p), what + ": " + p->message);
      const YAML::Node f = r.require(item, "friction", what);
      patch.friction = r.number(f, what + ".friction");
      if (!(patch.friction > 0.0 && patch.friction <= 10.0))
        r.fail(f, what + ".friction must be a friction coefficient in (0, 10]");
      s.floor_patches.push_back(std::move(patch));
    }
  }
  return s;
}

// The `localizer` section: the odometry motion model and the localizer's k.
void read_localizer(const Reader& r, const YAML::Node& n, double scale, nav::MotionModelDef& d,
                    nav::LocalizerDef& loc) {
  r.expect_map(n, "localizer", {"alpha1", "alpha2", "alpha3", "alpha4", "sigma_k", "method"});
  if (const YAML::Node m = n["method"]) {
    const std::string t = r.text(m, "localizer.method");
    const auto& names = nav::localizer_names();
    if (std::find(names.begin(), names.end(), t) == names.end()) {
      std::string known;
      for (const std::string& name : names) known += (known.empty() ? "" : ", ") + name;
      r.fail(m, "unknown localizer.method '" + t + "' (expected " + known + ")");
    }
    loc.method = t;
  }
  const Bounds nn{0, kLarge, false, false, "zero or positive (at most 1e6)"};
  d.alpha1 = optional_number(r, n, "alpha1", "localizer.alpha1", d.alpha1, nn);
  // alpha2 is per squared length, alpha4 a squared length: convert from the file's unit.
  d.alpha2 = optional_number(r, n, "alpha2", "localizer.alpha2", d.alpha2 * scale * scale, nn) /
             (scale * scale);
  d.alpha3 = optional_number(r, n, "alpha3", "localizer.alpha3", d.alpha3, nn);
  d.alpha4 = optional_number(r, n, "alpha4", "localizer.alpha4", d.alpha4 / (scale * scale), nn) *
             scale * scale;
  loc.k = optional_number(r, n, "sigma_k", "localizer.sigma_k", loc.k,
                          Bounds{0, 100, true, false, "a positive number of sigmas"});
}

nav::PlannerDef read_planner(const Reader& r, const YAML::Node& n, double scale) {
  r.expect_map(n, "planner", {"nodes", "neighbours", "sampler", "sector_weight", "margin", "seed"});
  nav::PlannerDef d;
  d.nodes = optional_int(r, n, "nodes", "planner.nodes", d.nodes, 2, 1000000);
  d.neighbours = optional_int(r, n, "neighbours", "planner.neighbours", d.neighbours, 1, 1000);
  if (const YAML::Node s = n["sampler"]) {
    const std::string t = r.text(s, "planner.sampler");
    if (t == "medial-axis")
      d.sampler = nav::PlannerDef::Sampler::MedialAxis;
    else if (t == "uniform")
      d.sampler = nav::PlannerDef::Sampler::Uniform;
    else if (t == "max-clearance")
      d.sampler = nav::PlannerDef::Sampler::MaxClearance;
    else
      r.fail(s, "unknown planner.sampler '" + t +
                    "' (expected medial-axis, uniform or max-clearance)");
  }
  d.sector_weight = optional_number(r, n, "sector_weight", "planner.sector_weight", d.sector_weight,
                                    Bounds{0, 1e6, false, false, "zero or positive"});
  d.margin_m = optional_number(r, n, "margin", "planner.margin", d.margin_m / scale,
                               Bounds{0, kLarge, false, false, "zero or positive (at most 1e6)"}) *
               scale;
  if (const YAML::Node seed = n["seed"]) d.seed = r.seed(seed, "planner.seed");
  return d;
}

nav::NavigatorDef read_navigator(const Reader& r, const YAML::Node& n, double scale) {
  r.expect_map(n, "navigator",
               {"strategy", "interval", "max_subgoal_distance", "goal_tolerance", "goal_ellipse",
                "max_speed", "lookahead", "max_iterations", "max_time", "scan_steps", "backoff",
                "blocked_radius", "local_controller", "relocalize_after", "traffic", "lane_wait"});
  nav::NavigatorDef d;
  if (const YAML::Node s = n["local_controller"]) {
    const std::string t = r.text(s, "navigator.local_controller");
    if (t != "vfh" && t != "none")
      r.fail(s, "unknown navigator.local_controller '" + t + "' (expected vfh or none)");
    d.local_controller = t == "vfh";
  }
  if (const YAML::Node s = n["traffic"]) {
    const std::string t = r.text(s, "navigator.traffic");
    if (t != "avoid" && t != "ignore")
      r.fail(s, "unknown navigator.traffic '" + t + "' (expected avoid or ignore)");
    d.avoid_traffic = t == "avoid";
  }
  if (const YAML::Node s = n["strategy"]) {
    const auto st = nav::parse_strategy(r.text(s, "navigator.strategy"));
    if (!st)
      r.fail(s, "unknown navigator.strategy '" + s.Scalar() +
                    "' (expected sectors, fixed-interval or dead-reckoning)");
    d.strategy = *st;
  }
  const Bounds positive{0, kLarge, true, false, "positive (at most 1e6)"};
  const auto length = [&](const char* key, double fallback) {
    return optional_number(r, n, key, std::string("navigator.") + key, fallback / scale, positive) *
           scale;
  };
  d.interval_m = length("interval", d.interval_m);
  d.subgoal.max_distance_m = length("max_subgoal_distance", d.subgoal.max_distance_m);
  d.goal_tolerance_m = length("goal_tolerance", d.goal_tolerance_m);
  d.goal_ellipse_m = length("goal_ellipse", d.goal_ellipse_m);
  d.max_speed_mps = length("max_speed", d.max_speed_mps);
  d.lookahead_m = length("lookahead", d.lookahead_m);
  d.backoff_m = length("backoff", d.backoff_m);
  d.blocked_radius_m = length("blocked_radius", d.blocked_radius_m);
  d.max_iterations =
      optional_int(r, n, "max_iterations", "navigator.max_iterations", d.max_iterations, 1, 100000);
  d.max_time_s = optional_number(r, n, "max_time", "navigator.max_time", d.max_time_s,
                                 Bounds{0, 1e9, true, false, "a positive time in seconds"});
  d.scan_steps = optional_int(r, n, "scan_steps", "navigator.scan_steps", d.scan_steps, 0, 3600);
  d.relocalize_after = optional_int(r, n, "relocalize_after", "navigator.relocalize_after",
                                    d.relocalize_after, 0, 1000);
  d.lane_wait_s = optional_number(r, n, "lane_wait", "navigator.lane_wait", d.lane_wait_s,
                                  Bounds{0, 3600, false, false, "a time in seconds, 0 to 3600"});
  return d;
}

tools::VideoDef read_video(const Reader& r, const YAML::Node& n) {
  r.expect_map(n, "video", {"fps", "speed", "size", "sectors"});
  tools::VideoDef d;
  d.fps = optional_number(r, n, "fps", "video.fps", d.fps,
                          Bounds{0, 240, true, false, "a frame rate in (0, 240]"});
  d.speed = optional_number(r, n, "speed", "video.speed", d.speed,
                            Bounds{0, 1e6, true, false, "a positive speed-up"});
  if (const YAML::Node size = n["size"]) {
    const auto v = r.numbers(size, "video.size [width, height]", 2, 2);
    for (const double x : v)
      if (x != std::floor(x) || x < 64 || x > 7680)
        r.fail(size, "video.size must be two whole numbers of pixels from 64 to 7680");
    d.width_px = static_cast<int>(v[0]);
    d.height_px = static_cast<int>(v[1]);
  }
  if (const YAML::Node sec = n["sectors"]) {
    if (!sec.IsScalar() || (sec.Scalar() != "true" && sec.Scalar() != "false"))
      r.fail(sec, "video.sectors must be true or false");
    d.sectors = sec.Scalar() == "true";
  }
  return d;
}

sim::SimDef read_sim(const Reader& r, const YAML::Node& n) {
  r.expect_map(n, "sim", {"seed", "time_step"});
  sim::SimDef s;
  if (const YAML::Node seed = n["seed"]) s.seed = r.seed(seed, "sim.seed");
  s.time_step_s = optional_number(r, n, "time_step", "sim.time_step", s.time_step_s,
                                  Bounds{0, 0.1, true, false, "a time in (0, 0.1] seconds"});
  return s;
}

}  // namespace

Scenario parse_scenario(std::string_view yaml_text, const std::string& source,
                        const std::vector<ScenarioOverride>& overrides) {
  Reader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(source, e.mark.line + 1, e.mark.column + 1, "malformed YAML: " + e.msg);
  }
  if (!root || root.IsNull()) throw ScenarioError(source, 1, 1, "the scenario file is empty");
  for (const ScenarioOverride& o : overrides) r.apply(root, o);
  r.expect_map(root, "the scenario",
               {"name", "units", "map", "world", "robot", "sonar", "slip", "sim", "localizer",
                "planner", "navigator", "video"});

  Scenario sc;
  sc.source = source;
  sc.name = std::filesystem::path(source).stem().string();
  if (root["name"]) sc.name = r.text(root["name"], "name");

  const YAML::Node units = r.require(root, "units", "the scenario");
  const auto unit = parse_length_unit(r.text(units, "units"));
  if (!unit)
    r.fail(units, "unknown unit '" + units.Scalar() + "' (expected m, cm, mm, inch or ft)");
  sc.units = *unit;
  const double scale = metres_per(*unit);

  const YAML::Node map = r.require(root, "map", "the scenario");
  r.expect_map(map, "map", {"boundary", "obstacles"});
  const YAML::Node boundary_node = r.require(map, "boundary", "map");
  Ring boundary = r.ring(boundary_node, "map.boundary", scale);
  std::vector<Ring> obstacles;
  YAML::Node obstacles_node = map["obstacles"];
  if (obstacles_node && !obstacles_node.IsNull()) {
    if (!obstacles_node.IsSequence())
      r.fail(obstacles_node, "map.obstacles must be a list of polygons");
    for (std::size_t k = 0; k < obstacles_node.size(); ++k)
      obstacles.push_back(
          r.ring(obstacles_node[k], "map.obstacles[" + std::to_string(k) + "]", scale));
  }
  if (auto p = check_map(boundary, obstacles)) {
    if (p->polygon < 0) r.fail(problem_node(boundary_node, *p), "map.boundary: " + p->message);
    r.fail(problem_node(obstacles_node[p->polygon], *p),
           "map.obstacles[" + std::to_string(p->polygon) + "]: " + p->message);
  }
  sc.map = Map(std::move(boundary), std::move(obstacles));

  if (const YAML::Node world = root["world"]; world && !world.IsNull()) {
    r.expect_map(world, "world", {"unknown_obstacles", "movers", "kidnap"});
    if (const YAML::Node list = world["unknown_obstacles"]; list && !list.IsNull()) {
      if (!list.IsSequence()) r.fail(list, "world.unknown_obstacles must be a list");
      for (std::size_t k = 0; k < list.size(); ++k) {
        const YAML::Node item = list[k];
        const std::string what = "world.unknown_obstacles[" + std::to_string(k) + "]";
        r.expect_map(item, what, {"circle", "polygon"});
        if (item.size() != 1)
          r.fail(item, what + " must have exactly one of 'circle' or 'polygon'");
        sim::UnknownObstacle u;
        if (const YAML::Node c = item["circle"]) {
          r.expect_map(c, what + ".circle", {"center", "radius"});
          u.shape = sim::UnknownObstacle::Shape::Circle;
          u.center =
              r.point(r.require(c, "center", what + ".circle"), what + ".circle.center", scale);
          const YAML::Node rad = r.require(c, "radius", what + ".circle");
          u.radius_m = r.number(rad, what + ".circle.radius") * scale;
          if (!(u.radius_m > 0.0)) r.fail(rad, what + ".circle.radius must be positive");
          if (!inside_ring(sc.map.boundary(), u.center) ||
              distance_to_ring(sc.map.boundary(), u.center) < u.radius_m)
            r.fail(c, what + " must lie inside the boundary");
        } else {
          const YAML::Node pn = item["polygon"];
          u.shape = sim::UnknownObstacle::Shape::Polygon;
          u.polygon = r.ring(pn, what + ".polygon", scale);
          if (auto p = check_ring(u.polygon, 1e-9))
            r.fail(problem_node(pn, *p), what + ": " + p->message);
          for (const Vec2 v : u.polygon)
            if (!inside_ring(sc.map.boundary(), v))
              r.fail(pn, what + " must lie inside the boundary");
        }
        sc.world.unknown_obstacles.push_back(std::move(u));
      }
    }
    if (const YAML::Node list = world["movers"]; list && !list.IsNull()) {
      if (!list.IsSequence()) r.fail(list, "world.movers must be a list");
      for (std::size_t k = 0; k < list.size(); ++k)
        sc.world.movers.push_back(read_mover(r, list[k], k, sc.map, scale));
    }
    if (const YAML::Node list = world["kidnap"]; list && !list.IsNull()) {
      if (!list.IsSequence()) r.fail(list, "world.kidnap must be a list of {at, to}");
      for (std::size_t k = 0; k < list.size(); ++k) {
        const std::string what = "world.kidnap[" + std::to_string(k) + "]";
        r.expect_map(list[k], what, {"at", "to"});
        sim::Kidnap kn;
        const YAML::Node at = r.require(list[k], "at", what);
        kn.at_s = r.number(at, what + ".at");
        if (!(kn.at_s >= 0.0))
          r.fail(at, what + ".at must be a robot time >= 0 s, got " + at.Scalar());
        if (!sc.world.kidnaps.empty() && kn.at_s < sc.world.kidnaps.back().at_s)
          r.fail(at, what + ".at must not be earlier than the kidnap before it");
        const YAML::Node to = r.require(list[k], "to", what);
        const auto p = r.numbers(to, what + ".to [x, y, heading]", 3, 3);
        kn.to = {p[0] * scale, p[1] * scale, wrap_angle(p[2] * kDeg)};
        if (!sc.map.in_free_space(kn.to.position()))
          r.fail(to, what + ".to lies outside free space");
        sc.world.kidnaps.push_back(kn);
      }
    }
  }

  const YAML::Node robot = r.require(root, "robot", "the scenario");
  r.expect_map(robot, "robot", {"model", "subtype", "start", "goal"});
  if (robot["subtype"]) {
    sc.robot.subtype = r.text(robot["subtype"], "robot.subtype");
    if (sc.robot.subtype != "amigo" && sc.robot.subtype != "amigo-sh")
      r.fail(robot["subtype"],
             "unknown robot subtype '" + sc.robot.subtype + "' (expected amigo or amigo-sh)");
  }
  if (robot["model"]) {
    sc.robot.model = r.text(robot["model"], "robot.model");
    if (sc.robot.model != "amigobot")
      r.fail(robot["model"], "unknown robot model '" + sc.robot.model + "' (expected amigobot)");
  }
  const YAML::Node start = r.require(robot, "start", "robot");
  const auto s = r.numbers(start, "robot.start [x, y, heading]", 3, 3);
  sc.robot.start = {s[0] * scale, s[1] * scale, wrap_angle(s[2] * kDeg)};
  if (!sc.map.in_free_space(sc.robot.start.position()))
    r.fail(start, "robot.start lies outside free space");
  const YAML::Node goal = r.require(robot, "goal", "robot");
  const auto g = r.numbers(goal, "robot.goal [x, y (, heading)]", 2, 3);
  sc.robot.goal = {g[0] * scale, g[1] * scale};
  if (g.size() == 3) sc.robot.goal_heading_rad = wrap_angle(g[2] * kDeg);
  if (!sc.map.in_free_space(sc.robot.goal)) r.fail(goal, "robot.goal lies outside free space");

  sc.sonar = read_sonar(r, r.require(root, "sonar", "the scenario"), scale);
  if (const YAML::Node slip = root["slip"]; slip && !slip.IsNull())
    sc.slip = read_slip(r, slip, scale);
  if (const YAML::Node sim = root["sim"]; sim && !sim.IsNull()) sc.sim = read_sim(r, sim);
  if (const YAML::Node loc = root["localizer"]; loc && !loc.IsNull())
    read_localizer(r, loc, scale, sc.motion, sc.localizer);
  if (const YAML::Node pl = root["planner"]; pl && !pl.IsNull())
    sc.planner = read_planner(r, pl, scale);
  if (const YAML::Node nv = root["navigator"]; nv && !nv.IsNull())
    sc.navigator = read_navigator(r, nv, scale);
  if (const YAML::Node v = root["video"]; v && !v.IsNull()) sc.video = read_video(r, v);
  return sc;
}

Scenario load_scenario(const std::string& path, const std::vector<ScenarioOverride>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ScenarioError(path, 0, 0, "is a directory, not a scenario file");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ScenarioError(
        path, 0, 0,
        std::string("cannot open the scenario file: ") + (err ? std::strerror(err) : "unreadable"));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path, overrides);
}

sim::SimRobotDef sim_robot_def(const Scenario& sc) {
  sim::SimRobotDef d;
  d.map = sc.map;
  d.start = sc.robot.start;
  d.sonar = sc.sonar;
  d.slip = sc.slip;
  d.world = sc.world;
  d.sim = sc.sim;
  return d;
}

nav::NavigatorSetup navigator_setup(const Scenario& sc) {
  nav::NavigatorSetup s;
  s.task = {sc.robot.start, sc.robot.goal, sc.robot.goal_heading_rad, sc.units};
  s.navigator = sc.navigator;
  s.motion = sc.motion;
  s.localizer = sc.localizer;
  return s;
}

}  // namespace sectornav
