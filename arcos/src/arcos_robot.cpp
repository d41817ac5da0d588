#include "sectornav/arcos/arcos_robot.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <thread>

namespace sectornav::robot {

using namespace arcos;

namespace {

double steady_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void sleep_s(double s) {
  if (s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(s));
}

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string fixed1(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

}  // namespace

ArcosRobot::ArcosRobot(const Endpoint& endpoint, ArcosDef def)
    : endpoint_(endpoint), def_(std::move(def)), t0_(steady_s()) {
  // A rate in the endpoint (serial:DEVICE:BAUD) is the one to switch to.
  if (endpoint.kind == Endpoint::Kind::Serial && endpoint.baud != 9600) def_.baud = endpoint.baud;
  try {
    link_ = open_endpoint(endpoint, def_.io_timeout_s);
  } catch (const TransportError& e) {
    throw RobotError(e.what());
  }
  origin_ = def_.initial_pose;
  connect();
}

ArcosRobot::ArcosRobot(std::unique_ptr<Transport> link, ArcosDef def)
    : def_(std::move(def)), link_(std::move(link)), t0_(steady_s()) {
  origin_ = def_.initial_pose;
  connect();
}

ArcosRobot::~ArcosRobot() {
  close();
}

double ArcosRobot::now() {
  return steady_s() - t0_;
}

ArcosStats ArcosRobot::stats() const {
  ArcosStats s = stats_;
  s.reader = reader_.stats();
  return s;
}

void ArcosRobot::send(const Bytes& packet) {
  try {
    link_->write(packet, def_.io_timeout_s);
  } catch (const TransportError& e) {
    recover(e.what());
    link_->write(packet, def_.io_timeout_s);
  }
  ++stats_.sent;
  last_sent_s_ = now();
}

std::optional<Packet> ArcosRobot::await(double timeout_s, std::uint8_t id) {
  const double deadline = now() + timeout_s;
  std::uint8_t buf[256];
  while (true) {
    while (auto p = reader_.next())
      if (p->id() == id) return p;
    const double left = deadline - now();
    if (left <= 0) return std::nullopt;
    if (def_.interrupt && def_.interrupt->load()) return std::nullopt;
    const std::size_t n = link_->read(buf, std::min(left, 0.1));
    reader_.feed(std::span<const std::uint8_t>(buf, n));
  }
}

void ArcosRobot::handshake() {
  const std::string where = link_->describe();
  for (int attempt = 1; attempt <= def_.sync_tries; ++attempt) {
    stats_.sync_attempts = attempt;
    if (def_.interrupt && def_.interrupt->load()) throw RobotError(where + ": interrupted");
    if (attempt > 3) {
      // A robot left open keeps streaming and ignores SYNC: dislodge it.
      send(command(Command::Close));
      sleep_s(0.2);
    }
    bool ok = true;
    for (int k = 0; k < 3 && ok; ++k) {
      send(sync(k));
      auto reply = await(def_.sync_timeout_s, static_cast<std::uint8_t>(k));
      if (!reply) {
        ok = false;
      } else if (k == 2) {
        identity_ = decode_sync2_reply(*reply).value_or(Identity{});
      }
    }
    if (ok) return;
  }
  throw RobotError(where + ": no ARCOS handshake after " + std::to_string(def_.sync_tries) +
                   " tries (is a robot or simulator there, and is it an ARCOS robot?)");
}

void ArcosRobot::connect() {
  const std::string where = link_->describe();
  try {
    handshake();
    if (def_.subtype) {
      subtype_ = *def_.subtype;
    } else if (auto s = parse_subtype(identity_.subclass)) {
      subtype_ = *s;
    } else {
      throw RobotError(where + ": the robot reports class '" + identity_.robot_class +
                       "', subclass '" + identity_.subclass +
                       "', not an AmigoBot subtype (amigo, amigo-sh); name the subtype to use it");
    }
    send(command(Command::Open));
    // CONFIG, asked again if the reply is lost on the way.
    for (int attempt = 0; attempt < 3; ++attempt) {
      send(command(Command::Config, 1));
      if (auto c = await(1.0, kConfigPacket)) {
        std::string err;
        if (auto k = decode_config(*c, &err)) {
          config_ = *k;
          break;
        }
        note(where + ": config packet dropped: " + err);
      }
    }
    if (endpoint_ && endpoint_->kind == Endpoint::Kind::Serial && def_.baud != 9600) {
      send(command(Command::HostBaud, host_baud_code(def_.baud)));
      sleep_s(0.05);
      link_->set_baud(def_.baud);
    }
    send(command(Command::Enable, 1));
    send(command(Command::Sonar, 1));
    enabled_sent_s_ = now();
    // MobileSim and AMRISim name themselves in SYNC2; serve-arcos and
    // AMRISim give "SIM" as the serial number.
    std::string lower = identity_.name;
    for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    simulator_ = lower == "mobilesim" || lower == "amrisim" || config_.serial == "SIM";
    if (simulator_) {
      note(where + ": '" + identity_.name + "' is a simulator");
      if (def_.ground_truth) {
        send(command(Command::SimStat, 2));
        simstat_asked_s_ = now();
      }
    } else if (def_.place_at) {
      note(where + ": not a simulator; place the robot at the start by hand");
    }
    open_ = true;
    desc_ = amigobot(subtype_);
    const double sip_cycle = sip_cycle_s();
    const double sonar_cycle =
        def_.sonar_cycle_s > 0 ? def_.sonar_cycle_s
        : config_.sonar_cycle > 0
            ? config_.sonar_cycle / 1000.0 * static_cast<double>(desc_.sonars.size())
            : 0.35;
    desc_.sonar_cycle_s = std::max(sonar_cycle, sip_cycle);
    if (config_.trans_vel_top > 0)
      desc_.max_speed_mps = std::min(desc_.max_speed_mps, config_.trans_vel_top / 1000.0);
    if (config_.rot_vel_top > 0)
      desc_.max_rot_speed_radps =
          std::min(desc_.max_rot_speed_radps, config_.rot_vel_top / kRadToDeg);
    // The firmware's current maxima (SETV, SETRV) cap VEL and RVEL too; as
    // ARIA does, take them as the limits. Position control lowers them for a
    // motion; velocity commands put them back.
    if (config_.trans_vel_max > 0)
      desc_.max_speed_mps = std::min(desc_.max_speed_mps, config_.trans_vel_max / 1000.0);
    if (config_.rot_vel_max > 0)
      desc_.max_rot_speed_radps =
          std::min(desc_.max_rot_speed_radps, config_.rot_vel_max / kRadToDeg);
    setv_default_ = setv_sent_ = static_cast<int>(std::lround(desc_.max_speed_mps * 1000.0));
    setrv_default_ = setrv_sent_ =
        static_cast<int>(std::lround(desc_.max_rot_speed_radps * kRadToDeg));
    have_base_ = false;
    have_previous_sip_ = false;
    last_sip_s_ = now();
    // The first SIP sets the odometry base.
    const double deadline = now() + def_.link_timeout_s;
    while (!have_base_ && now() < deadline) service(std::min(deadline, now() + 0.1));
    if (!have_base_)
      throw RobotError(where + ": no SIP within " + fixed1(def_.link_timeout_s) + " s after OPEN");
    if (simulator_ && def_.place_at && !placed_) {
      placed_ = true;  // once: a reconnection does not move the robot again
      place();
    }
  } catch (const TransportError& e) {
    throw RobotError(e.what());
  }
}

void ArcosRobot::close() {
  if (!open_) return;
  open_ = false;
  try {
    link_->write(command(Command::Stop), 0.2);
    link_->write(command(Command::Enable, 0), 0.2);
    link_->write(command(Command::Close), 0.2);
  } catch (const std::exception&) {
    // The link is gone; the robot's own watchdog stops it.
  }
}

void ArcosRobot::fail(const std::string& why) {
  close();
  throw RobotError(why);
}

void ArcosRobot::recover(const std::string& why) {
  // Stop first, whatever happens next.
  try {
    link_->write(command(Command::Stop), 0.2);
  } catch (const std::exception&) {
  }
  if (!endpoint_ || stats_.reconnects >= def_.reconnect_attempts) {
    open_ = false;
    throw RobotError(why + "; the robot was told to stop");
  }
  double backoff = def_.reconnect_backoff_s;
  std::string last = why;
  while (stats_.reconnects < def_.reconnect_attempts) {
    ++stats_.reconnects;
    sleep_s(backoff);
    backoff *= 2;
    try {
      link_.reset();
      link_ = open_endpoint(*endpoint_, def_.io_timeout_s);
      reader_ = PacketReader();
      origin_ = odom_;  // odometry continues where it was
      ux_.reset();
      uy_.reset();
      connect();
      motion_ = Motion::None;
      return;
    } catch (const std::exception& e) {
      last = e.what();
    }
  }
  open_ = false;
  throw RobotError(why + "; reconnecting failed " + std::to_string(def_.reconnect_attempts) +
                   " times: " + last);
}

void ArcosRobot::place() {
  // SIM_SET_POSE until SIMSTAT shows the robot there (the command or the
  // reply may be lost).
  const Pose2& p = *def_.place_at;
  for (int attempt = 0; attempt < 5; ++attempt) {
    send(sim_set_pose(static_cast<std::int32_t>(std::lround(p.x_m * 1000.0)),
                      static_cast<std::int32_t>(std::lround(p.y_m * 1000.0)),
                      static_cast<std::int32_t>(std::lround(p.heading_rad * kRadToDeg))));
    const long before = stats_.simstats;
    const double until = now() + 1.0;
    while (now() < until) {
      service(std::min(until, now() + 0.1));
      if (stats_.simstats > before + 1 && truth_ &&
          norm(truth_->position() - p.position()) < 0.01 &&
          std::abs(wrap_angle(truth_->heading_rad - p.heading_rad)) < 1.0 / kRadToDeg)
        return;
    }
  }
  note(link_->describe() + ": the simulator did not confirm SIM_SET_POSE (no SIMSTAT at the pose)");
}

void ArcosRobot::note(const std::string& line) {
  if (def_.log) def_.log(line);
}

void ArcosRobot::on_packet(const Packet& p) {
  if (p.id() == kSimStatPacket) {
    std::string err;
    if (const auto st = decode_simstat(p, &err)) {
      ++stats_.simstats;
      last_simstat_s_ = now();
      truth_ = Pose2{st->x_mm / 1000.0, st->y_mm / 1000.0, wrap_angle(st->heading_deg / kRadToDeg)};
    } else if (++stats_.bad_simstats == 1) {
      note(link_->describe() + ": SIMSTAT packet dropped: " + err);
    }
    return;
  }
  if (p.id() != kSipStopped && p.id() != kSipMoving) {
    ++stats_.other_packets;
    return;
  }
  std::string err;
  const auto sip = decode_sip(p, &err);
  if (!sip) {
    last_problem_ =
        "SIP (id 0x" + std::string(p.id() == kSipMoving ? "33" : "32") + ") dropped: " + err;
    if (++stats_.bad_sips == 1) note(link_->describe() + ": " + last_problem_);
    return;
  }
  ++stats_.sips;
  const SubtypeParams& k = params(subtype_);
  const double t = now();
  if (have_base_ && t - last_sip_s_ > 1.5 * sip_cycle_s()) ++stats_.late_sips;
  last_sip_s_ = t;
  const double x = static_cast<double>(ux_.update(sip->x)) * k.dist_conv / 1000.0;
  const double y = static_cast<double>(uy_.update(sip->y)) * k.dist_conv / 1000.0;
  const Pose2 raw{x, y, wrap_angle(sip->heading * k.angle_conv)};
  if (!have_base_) {
    base_ = raw;
    have_base_ = true;
  }
  previous_ = latest_;
  odom_ = compose(origin_, between(base_, raw));
  latest_.t_s = t;
  latest_.pose = odom_;
  latest_.left_mps = sip->left_vel * k.vel_conv / 1000.0;
  latest_.right_mps = sip->right_vel * k.vel_conv / 1000.0;
  latest_.left_stall = sip->left_stall();
  latest_.right_stall = sip->right_stall();
  flags_ = sip->flags;
  // A SIP carries the readings fired since the previous one: each gets the
  // pose halfway between the two SIPs, and the turn between them as the
  // uncertainty of its bearing.
  Pose2 at = odom_;
  double t_fired = t, span = 0.0;
  if (have_previous_sip_) {
    const Pose2& a = previous_.pose;
    const double dth = wrap_angle(odom_.heading_rad - a.heading_rad);
    at = {0.5 * (a.x_m + odom_.x_m), 0.5 * (a.y_m + odom_.y_m),
          wrap_angle(a.heading_rad + 0.5 * dth)};
    t_fired = 0.5 * (previous_.t_s + t);
    // The same pose at both ends while the wheels turn: a simulator sent two
    // SIPs from one simulation step (AMRISim does), or the turn was less
    // than the SIP's heading resolution. The wheel speeds at either end,
    // averaged over the interval, say how far it may have turned (a start or
    // a stop at the AmigoBot's acceleration changes the speed about evenly
    // within a SIP cycle); a pose that moved says it exactly.
    const double dt = t - previous_.t_s;
    auto turn_rate = [&](const Odometry& o) {
      return std::abs(o.right_mps - o.left_mps) / desc_.wheel_base_m;
    };
    const bool repeated = dth == 0.0 && odom_.x_m == a.x_m && odom_.y_m == a.y_m;
    span = repeated ? 0.5 * (turn_rate(previous_) + turn_rate(latest_)) * dt : std::abs(dth);
  }
  have_previous_sip_ = true;
  for (const auto& [index, counts] : sip->sonars) {
    if (index >= desc_.sonars.size() && !desc_.sonars.empty()) continue;
    SonarReading r;
    r.sonar = index;
    const double mm = counts * k.range_conv;
    if (counts < kNoEchoMm) r.range_m = mm / 1000.0;
    r.t_s = t_fired;
    r.odometry = at;
    r.heading_uncertainty_rad = span;
    pending_.push_back(r);
  }
}

void ArcosRobot::service(double until_s, bool until_sip) {
  std::uint8_t buf[512];
  const long sips = stats_.sips;
  do {
    std::size_t n = 0;
    try {
      n = link_->read(buf, std::clamp(until_s - now(), 0.0, 0.05));
    } catch (const TransportError& e) {
      recover(e.what());
      continue;
    }
    reader_.feed(std::span<const std::uint8_t>(buf, n));
    while (auto p = reader_.next()) on_packet(*p);
    if (open_ && now() - last_sip_s_ > def_.link_timeout_s) {
      const ArcosStats st = stats();
      std::string why = link_->describe() + ": no SIP for " + fixed1(def_.link_timeout_s) +
                        " s (lost link; " + std::to_string(st.sips) + " SIPs, " +
                        std::to_string(st.reader.bad_checksum) + " bad checksums, " +
                        std::to_string(st.reader.bad_length) + " bad lengths, " +
                        std::to_string(st.reader.skipped_bytes) + " stray bytes before it";
      if (!last_problem_.empty()) why += "; last bad packet: " + last_problem_;
      recover(why + ")");
    }
    if (open_ && now() - last_sent_s_ >= def_.keepalive_s) send_motion();
    if (open_) repair();
  } while (now() < until_s && !(until_sip && stats_.sips != sips));
}

void ArcosRobot::repair() {
  // Commands whose effect the SIPs show, sent again if they were lost: the
  // motors and sonar on, the SIMSTAT stream.
  const double t = now();
  if (have_base_ && t - enabled_sent_s_ > feedback_delay_s() + 0.2 &&
      ((flags_ & 0x1) == 0 || (flags_ & 0x1E) == 0)) {
    if ((flags_ & 0x1) == 0) send(command(Command::Enable, 1));
    if ((flags_ & 0x1E) == 0) send(command(Command::Sonar, 1));
    enabled_sent_s_ = t;
  }
  if (simulator_ && def_.ground_truth && t - simstat_asked_s_ > 1.0 && t - last_simstat_s_ > 1.0) {
    send(command(Command::SimStat, 2));
    simstat_asked_s_ = t;
  }
}

void ArcosRobot::check() {
  if (def_.interrupt && def_.interrupt->load())
    fail(link_->describe() + ": interrupted; the robot was stopped and closed");
  if (!open_) throw RobotError(link_->describe() + ": the robot connection is closed");
}

void ArcosRobot::send_motion() {
  switch (motion_) {
    case Motion::None:
      send(command(Command::Pulse));
      break;
    case Motion::Velocity:
      send(command(Command::Vel, static_cast<int>(std::lround(cmd_a_ * 1000.0))));
      send(command(Command::RVel, static_cast<int>(std::lround(cmd_b_ * kRadToDeg))));
      break;
    case Motion::Wheels:
      send(vel2(cmd_a_ * 1000.0, cmd_b_ * 1000.0, params(subtype_).vel2_div));
      break;
    case Motion::Position:
      // DHEAD and MOVE are relative: sending one again would add to it.
      send(command(Command::Pulse));
      break;
  }
}

void ArcosRobot::set_limit(Command which, int value, int& sent) {
  if (value == sent) return;
  send(command(which, value));
  sent = value;
}

void ArcosRobot::command_turn(double delta_rad, double max_rot_speed_radps) {
  check();
  const double w = std::clamp(max_rot_speed_radps, 0.0, desc_.max_rot_speed_radps);
  set_limit(Command::SetRV, std::max(1, static_cast<int>(std::lround(w * kRadToDeg))), setrv_sent_);
  motion_ = Motion::Position;
  send(command(Command::DHead,
               static_cast<int>(std::clamp(std::lround(delta_rad * kRadToDeg), -32767L, 32767L))));
}

void ArcosRobot::command_move(double distance_m, double max_speed_mps) {
  check();
  const double v = std::clamp(max_speed_mps, 0.0, desc_.max_speed_mps);
  set_limit(Command::SetV, std::max(1, static_cast<int>(std::lround(v * 1000.0))), setv_sent_);
  motion_ = Motion::Position;
  send(command(Command::Move,
               static_cast<int>(std::clamp(std::lround(distance_m * 1000.0), -32767L, 32767L))));
}

double ArcosRobot::sip_cycle_s() const {
  return config_.sip_cycle > 0 ? config_.sip_cycle / 1000.0 : 0.1;  // ARCOS's default
}

double ArcosRobot::feedback_delay_s() const {
  return sip_cycle_s() + def_.latency_allowance_s;
}

std::optional<Pose2> ArcosRobot::ground_truth() {
  if (!simulator_) return std::nullopt;
  service(now());
  return truth_;
}

void ArcosRobot::command_velocity(double v, double w) {
  check();
  v = std::clamp(v, -desc_.max_speed_mps, desc_.max_speed_mps);
  w = std::clamp(w, -desc_.max_rot_speed_radps, desc_.max_rot_speed_radps);
  // Position control may have lowered the firmware's limits, which also
  // cap VEL and RVEL: restore them.
  set_limit(Command::SetRV, setrv_default_, setrv_sent_);
  set_limit(Command::SetV, setv_default_, setv_sent_);
  // Sent once when it changes; send_motion() repeats it as the keep-alive.
  const bool changed = motion_ != Motion::Velocity || v != cmd_a_ || w != cmd_b_;
  motion_ = Motion::Velocity;
  cmd_a_ = v;
  cmd_b_ = w;
  if (changed) send_motion();
}

void ArcosRobot::command_wheels(double l, double r) {
  check();
  l = std::clamp(l, -desc_.max_speed_mps, desc_.max_speed_mps);
  r = std::clamp(r, -desc_.max_speed_mps, desc_.max_speed_mps);
  set_limit(Command::SetV, setv_default_, setv_sent_);
  const bool changed = motion_ != Motion::Wheels || l != cmd_a_ || r != cmd_b_;
  motion_ = Motion::Wheels;
  cmd_a_ = l;
  cmd_b_ = r;
  if (changed) send_motion();
}

void ArcosRobot::stop() {
  command_velocity(0.0, 0.0);
}

Odometry ArcosRobot::odometry() {
  check();
  service(now());
  return latest_;
}

std::vector<SonarReading> ArcosRobot::take_sonar() {
  check();
  service(now());
  std::vector<SonarReading> out;
  out.swap(pending_);
  return out;
}

void ArcosRobot::wait_until(double t_s) {
  check();
  service(t_s);
  check();
}

void ArcosRobot::wait_for_update(double t_s) {
  check();
  service(t_s, true);
  check();
}

}  // namespace sectornav::robot
