#include "sectornav/robot/arcos_robot.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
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

}  // namespace

ArcosRobot::ArcosRobot(const Endpoint& endpoint, ArcosDef def)
    : endpoint_(endpoint), def_(std::move(def)), t0_(steady_s()) {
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
    send(command(Command::Config, 1));
    if (auto c = await(2.0, kConfigPacket)) {
      std::string err;
      if (auto k = decode_config(*c, &err)) config_ = *k;
    }
    if (endpoint_ && endpoint_->kind == Endpoint::Kind::Serial && def_.baud != 9600) {
      send(command(Command::HostBaud, host_baud_code(def_.baud)));
      sleep_s(0.05);
      link_->set_baud(def_.baud);
    }
    send(command(Command::Enable, 1));
    send(command(Command::Sonar, 1));
    open_ = true;
    desc_ = amigobot(subtype_);
    desc_.sonar_cycle_s = def_.sonar_cycle_s;
    if (config_.trans_vel_top > 0)
      desc_.max_speed_mps = std::min(desc_.max_speed_mps, config_.trans_vel_top / 1000.0);
    if (config_.rot_vel_top > 0)
      desc_.max_rot_speed_radps =
          std::min(desc_.max_rot_speed_radps, config_.rot_vel_top / kRadToDeg);
    have_base_ = false;
    last_sip_s_ = now();
    // The first SIP sets the odometry base.
    const double deadline = now() + def_.link_timeout_s;
    while (!have_base_ && now() < deadline) service(std::min(deadline, now() + 0.1));
    if (!have_base_)
      throw RobotError(where + ": no SIP within " + std::to_string(def_.link_timeout_s) +
                       " s after OPEN");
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

void ArcosRobot::on_packet(const Packet& p) {
  if (p.id() != kSipStopped && p.id() != kSipMoving) return;
  std::string err;
  const auto sip = decode_sip(p, &err);
  if (!sip) {
    ++stats_.bad_sips;
    return;
  }
  ++stats_.sips;
  const SubtypeParams& k = params(subtype_);
  const double t = now();
  last_sip_s_ = t;
  const double x = static_cast<double>(ux_.update(sip->x)) * k.dist_conv / 1000.0;
  const double y = static_cast<double>(uy_.update(sip->y)) * k.dist_conv / 1000.0;
  const Pose2 raw{x, y, wrap_angle(sip->heading * k.angle_conv)};
  if (!have_base_) {
    base_ = raw;
    have_base_ = true;
  }
  odom_ = compose(origin_, between(base_, raw));
  latest_.t_s = t;
  latest_.pose = odom_;
  latest_.left_mps = sip->left_vel * k.vel_conv / 1000.0;
  latest_.right_mps = sip->right_vel * k.vel_conv / 1000.0;
  latest_.left_stall = sip->left_stall();
  latest_.right_stall = sip->right_stall();
  for (const auto& [index, counts] : sip->sonars) {
    if (index >= desc_.sonars.size() && !desc_.sonars.empty()) continue;
    SonarReading r;
    r.sonar = index;
    const double mm = counts * k.range_conv;
    if (counts < kNoEchoMm) r.range_m = mm / 1000.0;
    r.t_s = t;
    r.odometry = odom_;
    pending_.push_back(r);
  }
}

void ArcosRobot::service(double until_s) {
  std::uint8_t buf[512];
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
    if (open_ && now() - last_sip_s_ > def_.link_timeout_s)
      recover(link_->describe() + ": no SIP for " + std::to_string(def_.link_timeout_s) +
              " s (lost link)");
    if (open_ && now() - last_sent_s_ >= def_.keepalive_s) send_motion();
  } while (now() < until_s);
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
  }
}

void ArcosRobot::command_velocity(double v, double w) {
  check();
  v = std::clamp(v, -desc_.max_speed_mps, desc_.max_speed_mps);
  w = std::clamp(w, -desc_.max_rot_speed_radps, desc_.max_rot_speed_radps);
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

}  // namespace sectornav::robot
