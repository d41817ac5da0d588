#include "sectornav/sim/arcos_server.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

namespace sectornav::sim {

using namespace robot::arcos;
using robot::TransportError;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double steady_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::uint16_t wrap15(double counts) {
  const long v = std::lround(counts);
  return static_cast<std::uint16_t>(((v % 0x8000) + 0x8000) % 0x8000);
}

std::int16_t clamp16(double counts) {
  return static_cast<std::int16_t>(std::clamp(std::lround(counts), -32768L, 32767L));
}

}  // namespace

ArcosServer::ArcosServer(SimRobot& robot, ArcosServerDef def)
    : robot_(robot),
      def_(std::move(def)),
      max_trans_mms_(robot.description().max_speed_mps * 1000.0),
      max_rot_dps_(robot.description().max_rot_speed_radps / kDeg) {
  origin_ = robot_.odometry().pose;
}

void ArcosServer::apply_motion() {
  if (!motors_) {
    robot_.stop();
    return;
  }
  switch (mode_) {
    case Mode::Velocity:
    case Mode::Heading:
    case Mode::Move:
      robot_.command_velocity(trans_mms_ / 1000.0, rot_dps_ * kDeg);
      break;
    case Mode::Wheels:
      robot_.command_wheels(left_mms_ / 1000.0, right_mms_ / 1000.0);
      break;
  }
}

void ArcosServer::control() {
  const Pose2 p = robot_.odometry().pose;
  if (mode_ == Mode::Heading) {
    const double e = wrap_angle(target_heading_rad_ - p.heading_rad);
    rot_dps_ = std::clamp(3.0 * e / kDeg, -max_rot_dps_, max_rot_dps_);
    if (std::abs(e) < 0.2 * kDeg) rot_dps_ = 0;
  } else if (mode_ == Mode::Move) {
    const Vec2 d = p.position() - move_start_.position();
    const Vec2 dir{std::cos(move_start_.heading_rad), std::sin(move_start_.heading_rad)};
    const double e = move_left_m_ - dot(d, dir);
    trans_mms_ = std::clamp(2000.0 * e, -max_trans_mms_, max_trans_mms_);
    if (std::abs(e) < 0.002) trans_mms_ = 0;
    rot_dps_ = 0;
  }
}

void ArcosServer::handle(robot::Transport& link, const Packet& p, double wall_s,
                         const std::function<void(const std::string&)>& log) {
  const std::uint8_t id = p.id();
  // The handshake. SYNC0 and PULSE are both command 0: while the robot is
  // open it is a PULSE, and a client that finds the robot left open must
  // CLOSE it first, as with a real ARCOS robot.
  if (id == 0 && state_ != State::Sync1 && state_ != State::Open && p.body.size() == 1) {
    state_ = State::Sync1;
    link.write(sync(0), 1.0);
    return;
  }
  if (state_ == State::Sync1 || state_ == State::Sync2) {
    if (state_ == State::Sync1 && id == 1) {
      state_ = State::Sync2;
      link.write(sync(1), 1.0);
    } else if (state_ == State::Sync2 && id == 2) {
      state_ = State::Ready;
      link.write(encode_sync2_reply({def_.name, "Pioneer", params(def_.subtype).name}), 1.0);
    } else if (id == 0) {
      link.write(sync(0), 1.0);  // SYNC0 again: stay at the second step
    } else {
      state_ = State::Sync0;  // out of order: start over
    }
    return;
  }
  if (state_ == State::Sync0) return;  // not synchronised: ignore
  std::string err;
  const auto c = decode_command(p, &err);
  if (!c) {
    ++stats_.bad_commands;
    if (log) log("bad command: " + err);
    return;
  }
  last_command_s_ = wall_s;
  watchdog_tripped_ = false;
  if (state_ == State::Ready) {
    if (id == static_cast<std::uint8_t>(Command::Open)) {
      state_ = State::Open;
      if (log) log("client opened the robot");
    } else if (id == static_cast<std::uint8_t>(Command::Close)) {
      state_ = State::Sync0;
    }
    return;
  }
  ++stats_.commands;
  const int v = c->arg.value;
  const SubtypeParams& k = params(def_.subtype);
  switch (static_cast<Command>(id)) {
    case Command::Pulse:
      break;
    case Command::Open:
      break;
    case Command::Close:
      // Back to waiting for a handshake on the same link.
      robot_.stop();
      motors_ = false;
      state_ = State::Sync0;
      closed_ = true;
      if (log) log("client closed the robot");
      return;
    case Command::Enable:
      motors_ = v != 0;
      break;
    case Command::SetA:
      robot_.set_accelerations(std::max(1, std::abs(v)) / 1000.0,
                               robot_.description().max_rot_accel_radps2);
      break;
    case Command::SetRA:
      robot_.set_accelerations(robot_.description().max_accel_mps2,
                               std::max(1, std::abs(v)) * kDeg);
      break;
    case Command::SetV:
      max_trans_mms_ = std::clamp(std::abs(v), 1, 1000);
      break;
    case Command::SetRV:
      max_rot_dps_ = std::clamp(std::abs(v), 1, 300);
      break;
    case Command::SetO:
      origin_ = robot_.odometry().pose;
      break;
    case Command::Move:
      mode_ = Mode::Move;
      move_start_ = robot_.odometry().pose;
      move_left_m_ = v / 1000.0;
      break;
    case Command::Rotate:
    case Command::RVel:
      if (mode_ != Mode::Velocity) trans_mms_ = 0;
      mode_ = Mode::Velocity;
      rot_dps_ = std::clamp<double>(v, -max_rot_dps_, max_rot_dps_);
      break;
    case Command::Vel:
      if (mode_ != Mode::Velocity) rot_dps_ = 0;
      mode_ = Mode::Velocity;
      trans_mms_ = std::clamp<double>(v, -max_trans_mms_, max_trans_mms_);
      break;
    case Command::Head:
      mode_ = Mode::Heading;
      target_heading_rad_ = wrap_angle(origin_.heading_rad + v * kDeg);
      break;
    case Command::DHead:
      mode_ = Mode::Heading;
      target_heading_rad_ = wrap_angle(robot_.odometry().pose.heading_rad + v * kDeg);
      break;
    case Command::Config: {
      ConfigPacket cfg;
      cfg.subtype = k.name;
      cfg.name = def_.name;
      cfg.rot_vel_top = static_cast<std::uint16_t>(std::lround(max_rot_dps_));
      cfg.trans_vel_top = static_cast<std::uint16_t>(std::lround(max_trans_mms_));
      cfg.sip_cycle = static_cast<std::uint8_t>(std::lround(def_.sip_period_s * 1000.0));
      cfg.watchdog_ms = static_cast<std::uint16_t>(std::lround(def_.watchdog_s * 1000.0));
      link.write(encode_config(cfg), 1.0);
      break;
    }
    case Command::Sonar:
      robot_.set_sonar_enabled(v != 0);
      break;
    case Command::Stop:
      mode_ = Mode::Velocity;
      trans_mms_ = rot_dps_ = 0;
      break;
    case Command::EStop:
      mode_ = Mode::Velocity;
      trans_mms_ = rot_dps_ = 0;
      robot_.emergency_stop();
      break;
    case Command::Vel2: {
      mode_ = Mode::Wheels;
      const auto raw = static_cast<std::uint16_t>(std::abs(v));
      left_mms_ = static_cast<std::int8_t>(raw >> 8) * k.vel2_div;
      right_mms_ = static_cast<std::int8_t>(raw & 0xFF) * k.vel2_div;
      break;
    }
    case Command::BumpStall:
      break;  // no bumpers on the AmigoBot: nothing to configure
    case Command::HostBaud: {
      static const int rates[] = {9600, 19200, 38400, 57600, 115200};
      if (v >= 0 && v <= 4) link.set_baud(rates[v]);
      break;
    }
    case Command::SimSetPose:
    case Command::SimReset:
      ++stats_.unsupported;
      if (log) log("ignored " + command_name(id) + " (not simulated)");
      break;
    default:
      ++stats_.unsupported;
      if (log) log("ignored unknown command " + command_name(id));
      break;
  }
  apply_motion();
}

void ArcosServer::send_sip(robot::Transport& link) {
  const SubtypeParams& k = params(def_.subtype);
  const robot::Odometry o = robot_.odometry();
  const Pose2 rel = robot::between(origin_, o.pose);
  Sip s;
  s.x = wrap15(rel.x_m * 1000.0 / k.dist_conv);
  s.y = wrap15(rel.y_m * 1000.0 / k.dist_conv);
  const double h = rel.heading_rad < 0 ? rel.heading_rad + 2 * std::numbers::pi : rel.heading_rad;
  s.heading = static_cast<std::int16_t>(std::lround(h / k.angle_conv) % 4096);
  s.left_vel = clamp16(o.left_mps * 1000.0 / k.vel_conv);
  s.right_vel = clamp16(o.right_mps * 1000.0 / k.vel_conv);
  s.moving = std::abs(o.left_mps) + std::abs(o.right_mps) > 0.001;
  s.battery = 130;
  s.stall_bumpers =
      static_cast<std::uint16_t>((o.left_stall ? 0x0001 : 0) | (o.right_stall ? 0x0100 : 0));
  s.flags = static_cast<std::uint16_t>((motors_ ? 0x1 : 0) | 0x2);
  for (const robot::SonarReading& r : robot_.take_sonar()) {
    const double mm = r.range_m ? std::min(*r.range_m * 1000.0, kNoEchoMm - 1.0) : kNoEchoMm;
    sonar_.emplace_back(static_cast<std::uint8_t>(r.sonar),
                        static_cast<std::uint16_t>(std::lround(mm / k.range_conv)));
  }
  // Only the newest reading of each transducer goes out, as ARCOS reports.
  std::vector<std::pair<std::uint8_t, std::uint16_t>> latest;
  for (auto it = sonar_.rbegin(); it != sonar_.rend(); ++it)
    if (std::none_of(latest.begin(), latest.end(), [&](auto& e) { return e.first == it->first; }))
      latest.push_back(*it);
  std::reverse(latest.begin(), latest.end());
  s.sonars = std::move(latest);
  sonar_.clear();
  link.write(encode_sip(s), 1.0);
  ++stats_.sips;
}

std::string ArcosServer::serve(robot::Transport& link, const std::atomic<bool>* stop,
                               const std::function<void(const std::string&)>& log) {
  PacketReader reader;
  state_ = State::Sync0;
  closed_ = false;
  motors_ = false;
  mode_ = Mode::Velocity;
  trans_mms_ = rot_dps_ = 0;
  robot_.stop();
  const double wall0 = steady_s(), sim0 = robot_.time_s();
  double next_sip = sim0;
  last_command_s_ = wall0;
  std::uint8_t buf[512];
  std::string reason;
  try {
    while (true) {
      if (stop && stop->load()) {
        reason = "server stopped";
        break;
      }
      const double wall = steady_s();
      // Real time: simulate up to the wall clock.
      const double target = sim0 + (wall - wall0);
      while (robot_.time_s() + 1e-9 < target) {
        if (mode_ == Mode::Heading || mode_ == Mode::Move) {
          control();
          apply_motion();
        }
        robot_.step();
        if (state_ == State::Open && robot_.time_s() >= next_sip - 1e-9) {
          send_sip(link);
          next_sip += def_.sip_period_s;
        }
      }
      if (state_ != State::Open) next_sip = robot_.time_s();
      if (state_ == State::Open && !watchdog_tripped_ && wall - last_command_s_ > def_.watchdog_s) {
        watchdog_tripped_ = true;
        ++stats_.watchdog_stops;
        mode_ = Mode::Velocity;
        trans_mms_ = rot_dps_ = 0;
        robot_.stop();
        if (log) log("watchdog: no command for " + std::to_string(def_.watchdog_s) + " s, stopped");
      }
      const double dt = robot_.world().time_step_s();
      const std::size_t n = link.read(buf, std::max(0.0, dt - (steady_s() - wall)));
      reader.feed(std::span<const std::uint8_t>(buf, n));
      while (auto p = reader.next()) handle(link, *p, steady_s(), log);
    }
  } catch (const TransportError& e) {
    reason = closed_ ? "client closed the robot" : e.what();
  }
  // Whatever ended the session, the robot comes to rest (in simulated time).
  robot_.stop();
  for (int k = 0; k < 500; ++k) {
    const robot::Odometry o = robot_.odometry();
    if (std::abs(o.left_mps) + std::abs(o.right_mps) < 1e-4) break;
    robot_.step();
  }
  motors_ = false;
  state_ = State::Sync0;
  stats_.reader = reader.stats();
  if (log) log("session ended: " + reason);
  return reason;
}

}  // namespace sectornav::sim
