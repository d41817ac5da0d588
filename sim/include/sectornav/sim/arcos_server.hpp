#pragma once
/// \file
/// The simulator as an ARCOS robot: the robot side of the protocol over any
/// Transport, driving a SimRobot in real time, as an AmigoBot's firmware
/// would. It answers the SYNC handshake, streams a standard SIP every SIP
/// cycle after OPEN (simulated odometry with its slip, wheel speeds, stall
/// flags, the sonar readings since the previous SIP), sends the whole config
/// packet on CONFIG, runs the firmware's position control (HEAD, DHEAD, MOVE
/// within SETV/SETRV/SETA/SETRA), stops the robot when its watchdog expires,
/// and answers MobileSim's simulator commands (SIM_STAT with the true pose,
/// SIM_SET_POSE, SIM_RESET). Optional faults make it behave like a robot at
/// the end of a real serial line: command latency and jitter, lost and
/// corrupted packets. Any ARCOS client can drive it.

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>

#include "sectornav/arcos/codec.hpp"
#include "sectornav/arcos/transport.hpp"
#include "sectornav/core/rng.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::sim {

/// What a link does to packets on their way (both directions).
struct LinkFaults {
  double latency_s = 0.0;  ///< A command takes effect this long after it arrives.
  double jitter_s = 0.0;   ///< ... plus a uniform delay in [-jitter, +jitter] (order kept).
  double drop = 0.0;       ///< Probability that a packet is lost.
  double corrupt = 0.0;    ///< Probability that a packet has one bit flipped.
  std::uint64_t seed = 1;  ///< Of the fault draws.
};

/// Settings of the ARCOS server.
struct ArcosServerDef {
  robot::AmigoSubtype subtype = robot::AmigoSubtype::Amigo;
  double sip_period_s = 0.1;       ///< Time between SIPs (the SIP cycle).
  double watchdog_s = 2.0;         ///< Stop the robot after this long without a command.
  std::string name = "sectornav";  ///< Robot name in the SYNC2 reply and the config packet.
  std::string serial = "SIM";      ///< Serial number in the config packet ("SIM": a simulator).
  /// Tolerances of the firmware's position control: a HEAD/DHEAD is done
  /// within this of its heading, a MOVE within this of its distance.
  double heading_tolerance_rad = 0.25 * 3.14159265358979323846 / 180.0;
  double move_tolerance_m = 0.002;
  LinkFaults faults;
};

/// What a session did.
struct ArcosSessionStats {
  long commands = 0;        ///< Commands obeyed.
  long unsupported = 0;     ///< Commands logged and ignored (ARIA's ENCODER, IOREQUEST, ...).
  long bad_commands = 0;    ///< Command packets whose arguments did not decode.
  long sips = 0;            ///< SIPs sent.
  long simstats = 0;        ///< SIMSTAT packets sent.
  long watchdog_stops = 0;  ///< Times the watchdog stopped the robot.
  long dropped_in = 0, dropped_out = 0;      ///< Packets lost by the fault model.
  long corrupted_in = 0, corrupted_out = 0;  ///< Packets corrupted by the fault model.
  robot::arcos::ReaderStats reader;
};

class ArcosServer {
 public:
  /// SIM_RESET puts the robot back where it stands now (the scenario's start).
  ArcosServer(SimRobot& robot, ArcosServerDef def = {});

  /// Serves one client in real time until the link breaks or `*stop`
  /// becomes true; after a CLOSE it waits for a new handshake on the same
  /// link. The robot is brought to rest in every case. Returns why the
  /// session ended. `log` (optional) receives one line per event.
  std::string serve(robot::Transport& link, const std::atomic<bool>* stop = nullptr,
                    const std::function<void(const std::string&)>& log = {});

  const ArcosSessionStats& stats() const { return stats_; }
  /// The config packet that CONFIG returns now.
  robot::arcos::ConfigPacket config() const;

 private:
  using Log = std::function<void(const std::string&)>;
  void handshake(robot::Transport& link, const robot::arcos::Packet& p);
  void obey(robot::Transport& link, const robot::arcos::Packet& p, double wall_s, const Log& log);
  void set_pose(const robot::arcos::Packet& p, const Log& log);  // SIM_SET_POSE
  void close_session(const Log& log);
  /// The commands that set how the robot moves; false for any other.
  bool motion_command(robot::arcos::Command c, int v);
  /// The commands of the session and the simulator (CONFIG, SONAR, SIM_STAT,
  /// ...); false for any other.
  bool session_command(robot::Transport& link, robot::arcos::Command c, int v, bool has_arg,
                       const Log& log);
  void emit(robot::Transport& link, robot::arcos::Bytes packet, long& sent);
  void send_sip(robot::Transport& link);
  void send_simstat(robot::Transport& link);
  void control();  // the position modes (HEAD, DHEAD, MOVE)
  void apply_motion();
  void halt();  // velocity mode, zero speeds

  SimRobot& robot_;
  ArcosServerDef def_;
  Pose2 home_;
  ArcosSessionStats stats_;
  Rng faults_;
  enum class State { Sync0, Sync1, Sync2, Ready, Open } state_ = State::Sync0;
  bool motors_ = false;
  bool closed_ = false;
  double last_command_s_ = 0.0;
  bool watchdog_tripped_ = false;
  int simstat_mode_ = 0;  // SIM_STAT 2: one before each SIP
  // Commands waiting for their latency to pass: (wall time due, packet).
  std::deque<std::pair<double, robot::arcos::Packet>> queue_;
  // Motion modes of the firmware.
  enum class Mode { Velocity, Wheels, Heading, Turn, Move } mode_ = Mode::Velocity;
  double trans_mms_ = 0, rot_dps_ = 0, left_mms_ = 0, right_mms_ = 0;
  double target_heading_rad_ = 0, move_left_m_ = 0;
  double turn_left_rad_ = 0, turn_last_rad_ = 0;  // DHEAD: angle still to turn
  Pose2 move_start_;
  double max_trans_mms_, max_rot_dps_;  // SETV, SETRV
  double trans_accel_, trans_decel_;    // SETA (mm/s^2; negative sets the deceleration)
  double rot_accel_, rot_decel_;        // SETRA (deg/s^2)
  Pose2 origin_;                        // odometry pose at which ARCOS counts from zero
  std::vector<std::pair<std::uint8_t, std::uint16_t>> sonar_;
};

}  // namespace sectornav::sim
