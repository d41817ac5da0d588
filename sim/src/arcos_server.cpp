#include "sectornav/sim/arcos_server.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace sectornav::sim {

using namespace robot::arcos;
using robot::TransportError;

namespace {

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

std::uint16_t u16(double v) {
  return static_cast<std::uint16_t>(std::clamp(std::lround(v), 0L, 65535L));
}

std::int32_t s32_at(const Bytes& b, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(b[at + k]) << (8 * k);
  return static_cast<std::int32_t>(v);
}

// The speed of a position controller `remaining` from its goal that can still
// stop there at `decel`, at most `cruise` and at least `creep`.
double profile(double remaining, double cruise, double decel, double creep) {
  const double s = std::min(cruise, std::sqrt(2.0 * decel * std::abs(remaining)));
  return std::copysign(std::max(s, creep), remaining);
}

}  // namespace

ArcosServer::ArcosServer(SimRobot& robot, ArcosServerDef def)
    : robot_(robot),
      def_(std::move(def)),
      home_(robot.true_pose()),
      faults_(def_.faults.seed),
      max_trans_mms_(robot.description().max_speed_mps * 1000.0),
      max_rot_dps_(robot.description().max_rot_speed_radps / kDeg),
      trans_accel_(robot.description().max_accel_mps2 * 1000.0),
      trans_decel_(trans_accel_),
      rot_accel_(robot.description().max_rot_accel_radps2 / kDeg),
      rot_decel_(rot_accel_) {
  origin_ = robot_.odometry().pose;
}

ConfigPacket ArcosServer::config() const {
  const robot::RobotDescription& d = robot_.description();
  ConfigPacket c;
  c.robot_type = "Pioneer";
  c.subtype = params(def_.subtype).name;
  c.serial = def_.serial;
  c.rot_vel_top = u16(d.max_rot_speed_radps / kDeg);
  c.trans_vel_top = u16(d.max_speed_mps * 1000.0);
  c.rot_acc_top = u16(std::max(rot_accel_, rot_decel_));
  c.trans_acc_top = u16(std::max(trans_accel_, trans_decel_));
  c.pwm_max = 1000;
  c.name = def_.name;
  c.sip_cycle =
      static_cast<std::uint8_t>(std::clamp(std::lround(def_.sip_period_s * 1000), 1L, 255L));
  c.front_sonar = 1;
  c.rear_sonar = 1;
  c.watchdog_ms = u16(def_.watchdog_s * 1000.0);
  c.normal_mpacs = 0;
  c.rot_vel_max = u16(max_rot_dps_);
  c.trans_vel_max = u16(max_trans_mms_);
  c.rot_accel = u16(rot_accel_);
  c.rot_decel = u16(rot_decel_);
  c.trans_accel = u16(trans_accel_);
  c.trans_decel = u16(trans_decel_);
  const double cycle = d.sonar_cycle_s / std::max<std::size_t>(1, d.sonars.size());
  c.sonar_cycle = static_cast<std::uint8_t>(std::clamp(std::lround(cycle * 1000), 0L, 255L));
  c.firmware = "sectornav-sim";
  return c;
}

void ArcosServer::halt() {
  mode_ = Mode::Velocity;
  trans_mms_ = rot_dps_ = 0;
}

void ArcosServer::apply_motion() {
  if (!motors_) {
    robot_.stop();
    return;
  }
  switch (mode_) {
    case Mode::Velocity:
    case Mode::Heading:
    case Mode::Turn:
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
  if (mode_ == Mode::Heading || mode_ == Mode::Turn) {
    // The firmware's heading control: the fastest profile that stops at the
    // target with the rotational deceleration, within SETRV. HEAD takes the
    // shorter way to its heading; DHEAD turns by its signed angle, however
    // large.
    if (mode_ == Mode::Turn) {
      turn_left_rad_ -= wrap_angle(p.heading_rad - turn_last_rad_);
      turn_last_rad_ = p.heading_rad;
    }
    const double e =
        mode_ == Mode::Turn ? turn_left_rad_ : wrap_angle(target_heading_rad_ - p.heading_rad);
    if (std::abs(e) < def_.heading_tolerance_rad) {
      halt();
    } else {
      rot_dps_ = profile(e / kDeg, max_rot_dps_, 0.8 * rot_decel_, 2.0);
    }
  } else if (mode_ == Mode::Move) {
    const Vec2 d = p.position() - move_start_.position();
    const Vec2 dir{std::cos(move_start_.heading_rad), std::sin(move_start_.heading_rad)};
    const double e = move_left_m_ - dot(d, dir);
    if (std::abs(e) < def_.move_tolerance_m) {
      halt();
    } else {
      trans_mms_ = profile(e * 1000.0, max_trans_mms_, 0.8 * trans_decel_, 10.0);
      rot_dps_ = 0;
    }
  }
}

void ArcosServer::emit(robot::Transport& link, Bytes packet, long& sent) {
  const LinkFaults& f = def_.faults;
  if (f.drop > 0 && faults_.bernoulli(f.drop)) {
    ++stats_.dropped_out;
    return;
  }
  if (f.corrupt > 0 && faults_.bernoulli(f.corrupt)) {
    ++stats_.corrupted_out;
    const std::size_t at = static_cast<std::size_t>(faults_.uniform() * packet.size());
    packet[at] ^= static_cast<std::uint8_t>(1u << (faults_.next() % 8));
  }
  link.write(packet, 1.0);
  ++sent;
}

void ArcosServer::handshake(robot::Transport& link, const Packet& p) {
  const std::uint8_t id = p.id();
  if (id == 0 && state_ != State::Sync1) {
    state_ = State::Sync1;
    link.write(sync(0), 1.0);
  } else if (state_ == State::Sync1 && id == 1) {
    state_ = State::Sync2;
    link.write(sync(1), 1.0);
  } else if (state_ == State::Sync2 && id == 2) {
    state_ = State::Ready;
    link.write(encode_sync2_reply({def_.name, "Pioneer", params(def_.subtype).name}), 1.0);
  } else if (id == 0) {
    link.write(sync(0), 1.0);  // SYNC0 again: stay at the second step
  } else if (state_ != State::Sync0) {
    state_ = State::Sync0;  // out of order: start over
  }
}

void ArcosServer::set_pose(const Packet& p, const Log& log) {
  // An argument-type byte, then three 4-byte integers.
  if (p.body.size() < 14) {
    ++stats_.bad_commands;
    if (log)
      log("bad command: SIM_SET_POSE of " + std::to_string(p.body.size()) +
          " bytes, expected an argument-type byte and three 4-byte integers (14 bytes)");
    return;
  }
  ++stats_.commands;
  const Pose2 to{s32_at(p.body, 2) / 1000.0, s32_at(p.body, 6) / 1000.0,
                 wrap_angle(s32_at(p.body, 10) * kDeg)};
  if (robot_.world().collides(to)) {
    if (log) log("SIM_SET_POSE to a pose that overlaps a wall or an obstacle: placed anyway");
  }
  halt();
  robot_.teleport(to);
  if (log)
    log("SIM_SET_POSE: robot moved to " + std::to_string(to.x_m) + ", " + std::to_string(to.y_m) +
        " m, " + std::to_string(to.heading_rad / kDeg) + " deg; odometry unchanged");
  apply_motion();
}

void ArcosServer::close_session(const Log& log) {
  // Back to waiting for a handshake on the same link.
  ++stats_.commands;
  robot_.stop();
  motors_ = false;
  state_ = State::Sync0;
  closed_ = true;
  simstat_mode_ = 0;
  queue_.clear();
  if (log) log("client closed the robot");
}

bool ArcosServer::motion_command(Command c, int v) {
  switch (c) {
    case Command::Enable:
      motors_ = v != 0;
      if (!motors_) halt();
      return true;
    case Command::SetA:
      // A positive argument sets the acceleration, a negative one the
      // deceleration (ARIA sends both).
      if (v > 0) trans_accel_ = v;
      if (v < 0) trans_decel_ = -v;
      robot_.set_accelerations(trans_accel_ / 1000.0, rot_accel_ * kDeg);
      robot_.set_decelerations(trans_decel_ / 1000.0, rot_decel_ * kDeg);
      return true;
    case Command::SetRA:
      if (v > 0) rot_accel_ = v;
      if (v < 0) rot_decel_ = -v;
      robot_.set_accelerations(trans_accel_ / 1000.0, rot_accel_ * kDeg);
      robot_.set_decelerations(trans_decel_ / 1000.0, rot_decel_ * kDeg);
      return true;
    case Command::SetV:
      max_trans_mms_ = std::clamp(std::abs(v), 1, 1000);
      return true;
    case Command::SetRV:
      max_rot_dps_ = std::clamp(std::abs(v), 1, 300);
      return true;
    case Command::SetO:
      origin_ = robot_.odometry().pose;
      return true;
    case Command::Move:
      mode_ = Mode::Move;
      move_start_ = robot_.odometry().pose;
      move_left_m_ = v / 1000.0;
      return true;
    case Command::Rotate:
    case Command::RVel:
      if (mode_ != Mode::Velocity) trans_mms_ = 0;
      mode_ = Mode::Velocity;
      rot_dps_ = std::clamp<double>(v, -max_rot_dps_, max_rot_dps_);
      return true;
    case Command::Vel:
      if (mode_ != Mode::Velocity) rot_dps_ = 0;
      mode_ = Mode::Velocity;
      trans_mms_ = std::clamp<double>(v, -max_trans_mms_, max_trans_mms_);
      return true;
    case Command::Head:
      mode_ = Mode::Heading;
      trans_mms_ = 0;
      target_heading_rad_ = wrap_angle(origin_.heading_rad + v * kDeg);
      return true;
    case Command::DHead:
      mode_ = Mode::Turn;
      trans_mms_ = 0;
      turn_left_rad_ = v * kDeg;
      turn_last_rad_ = robot_.odometry().pose.heading_rad;
      return true;
    case Command::Stop:
      halt();
      return true;
    case Command::EStop:
      halt();
      robot_.emergency_stop();
      return true;
    case Command::Vel2: {
      mode_ = Mode::Wheels;
      const auto [l, r] = vel2_speeds(v, params(def_.subtype).vel2_div);
      left_mms_ = std::clamp(l, -max_trans_mms_, max_trans_mms_);
      right_mms_ = std::clamp(r, -max_trans_mms_, max_trans_mms_);
      return true;
    }
    default:
      return false;
  }
}

bool ArcosServer::session_command(robot::Transport& link, Command c, int v, bool has_arg,
                                  const Log& log) {
  switch (c) {
    case Command::Pulse:
    case Command::Open:
      return true;
    case Command::Config: {
      long sent = 0;
      emit(link, encode_config(config()), sent);
      return true;
    }
    case Command::Sonar:
      robot_.set_sonar_enabled(v != 0);
      return true;
    case Command::BumpStall:
      return true;  // no bumpers on the AmigoBot: nothing to configure
    case Command::HostBaud: {
      static const int rates[] = {9600, 19200, 38400, 57600, 115200};
      if (v >= 0 && v <= 4) link.set_baud(rates[v]);
      return true;
    }
    case Command::SimStat:
      // None or 1: one SIMSTAT now; 2: one before each SIP; 0: no more.
      if (!has_arg || v == 1) {
        send_simstat(link);
      } else if (v == 2 || v == 0) {
        simstat_mode_ = v;
      } else if (log) {
        log("SIM_STAT " + std::to_string(v) + " ignored (expected 0, 1 or 2)");
      }
      return true;
    case Command::SimReset:
      // Back to the start, odometry reset to 0, 0, 0.
      halt();
      robot_.place(home_);
      origin_ = robot_.odometry().pose;
      if (log) log("SIM_RESET: robot back at its start, odometry 0, 0, 0");
      return true;
    default:
      return false;
  }
}

void ArcosServer::obey(robot::Transport& link, const Packet& p, double wall_s, const Log& log) {
  const std::uint8_t id = p.id();
  last_command_s_ = wall_s;
  watchdog_tripped_ = false;
  if (id == static_cast<std::uint8_t>(Command::SimSetPose)) {
    set_pose(p, log);
    return;
  }
  std::string err;
  const auto c = decode_command(p, &err);
  if (!c) {
    ++stats_.bad_commands;
    if (log) log("bad command: " + err);
    return;
  }
  const Command command = static_cast<Command>(id);
  if (command == Command::Close) {
    close_session(log);
    return;
  }
  const int v = c->arg.value;
  if (!motion_command(command, v) &&
      !session_command(link, command, v, c->arg.kind == Argument::Kind::Int, log)) {
    ++stats_.unsupported;
    if (log) log("ignored unsupported command " + command_name(id));
    return;
  }
  ++stats_.commands;
  apply_motion();
}

void ArcosServer::send_simstat(robot::Transport& link) {
  const Pose2 t = robot_.true_pose();
  SimStat s;
  s.flags = 0x1;  // a map is loaded (the scenario's)
  const auto ms = static_cast<std::uint16_t>(std::lround(robot_.world().time_step_s() * 1000));
  s.sim_interval_ms = s.real_interval_ms = s.last_interval_ms = ms;
  s.x_mm = static_cast<std::int32_t>(std::lround(t.x_m * 1000.0));
  s.y_mm = static_cast<std::int32_t>(std::lround(t.y_m * 1000.0));
  s.heading_deg = static_cast<std::int32_t>(std::lround(t.heading_rad / kDeg));
  emit(link, encode_simstat(s), stats_.simstats);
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
  if (simstat_mode_ == 2) send_simstat(link);
  emit(link, encode_sip(s), stats_.sips);
}

std::string ArcosServer::serve(robot::Transport& link, const std::atomic<bool>* stop,
                               const Log& log) {
  PacketReader reader;
  state_ = State::Sync0;
  closed_ = false;
  motors_ = false;
  simstat_mode_ = 0;
  queue_.clear();
  halt();
  robot_.stop();
  const LinkFaults& f = def_.faults;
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
      // Real time: simulate up to the wall clock, obeying each command when
      // its latency has passed.
      const double target = sim0 + (wall - wall0);
      while (robot_.time_s() + 1e-9 < target) {
        const double step_wall = wall0 + (robot_.time_s() - sim0);
        while (!queue_.empty() && queue_.front().first <= step_wall) {
          const Packet p = std::move(queue_.front().second);
          queue_.pop_front();
          if (state_ == State::Open) obey(link, p, step_wall, log);
        }
        if (mode_ == Mode::Heading || mode_ == Mode::Turn || mode_ == Mode::Move) {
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
        halt();
        robot_.stop();
        if (log) {
          char s[32];
          std::snprintf(s, sizeof s, "%.1f", def_.watchdog_s);
          log(std::string("watchdog: no command for ") + s + " s, stopped");
        }
      }
      const double dt = robot_.world().time_step_s();
      const std::size_t n = link.read(buf, std::max(0.0, dt - (steady_s() - wall)));
      reader.feed(std::span<const std::uint8_t>(buf, n));
      while (auto p = reader.next()) {
        const double now = steady_s();
        if (state_ != State::Open) {
          // The handshake and OPEN are answered at once (no motion to delay).
          if (state_ == State::Ready && p->id() != 0) {
            if (p->id() == static_cast<std::uint8_t>(Command::Open)) {
              state_ = State::Open;
              last_command_s_ = now;
              if (log) log("client opened the robot");
            } else if (p->id() == static_cast<std::uint8_t>(Command::Close)) {
              state_ = State::Sync0;
            }
          } else {
            handshake(link, *p);
          }
          continue;
        }
        if (f.drop > 0 && faults_.bernoulli(f.drop)) {
          ++stats_.dropped_in;
          continue;
        }
        if (f.corrupt > 0 && faults_.bernoulli(f.corrupt)) {
          ++stats_.corrupted_in;  // a flipped bit fails the checksum: the packet is lost
          continue;
        }
        // Commands reach the firmware in order, each after the latency.
        double due =
            now + f.latency_s + (f.jitter_s > 0 ? (2 * faults_.uniform() - 1) * f.jitter_s : 0);
        if (!queue_.empty()) due = std::max(due, queue_.back().first);
        if (f.latency_s <= 0 && f.jitter_s <= 0) {
          obey(link, *p, now, log);
        } else {
          queue_.emplace_back(due, std::move(*p));
        }
      }
    }
  } catch (const TransportError& e) {
    reason = closed_ ? "client closed the robot" : e.what();
  }
  // Whatever ended the session, the robot comes to rest (in simulated time).
  halt();
  queue_.clear();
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
