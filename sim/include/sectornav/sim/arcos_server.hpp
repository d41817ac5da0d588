#pragma once
/// \file
/// The simulator as an ARCOS robot: the robot side of the protocol over any
/// Transport, driving a SimRobot in real time. It answers the SYNC handshake
/// as an AmigoBot, streams a standard SIP every 100 ms after OPEN (simulated
/// odometry with its slip, wheel speeds, stall flags, the sonar readings since
/// the previous SIP), sends the config packet on CONFIG, and obeys the motion
/// commands of the fact sheet. Its watchdog stops the robot when no command
/// arrives for the configured time. Any ARCOS client can drive it.

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "sectornav/robot/arcos.hpp"
#include "sectornav/robot/transport.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::sim {

/// Settings of the ARCOS server.
struct ArcosServerDef {
  robot::AmigoSubtype subtype = robot::AmigoSubtype::Amigo;
  double sip_period_s = 0.1;       ///< Time between SIPs.
  double watchdog_s = 2.0;         ///< Stop the robot after this long without a command.
  std::string name = "sectornav";  ///< Robot name in the SYNC2 reply and the config packet.
};

/// What a session did.
struct ArcosSessionStats {
  long commands = 0;        ///< Commands obeyed.
  long unsupported = 0;     ///< Commands acknowledged but not simulated (SIM_SET_POSE, ...).
  long bad_commands = 0;    ///< Command packets whose arguments did not decode.
  long sips = 0;            ///< SIPs sent.
  long watchdog_stops = 0;  ///< Times the watchdog stopped the robot.
  robot::arcos::ReaderStats reader;
};

class ArcosServer {
 public:
  ArcosServer(SimRobot& robot, ArcosServerDef def = {});

  /// Serves one client in real time until the link breaks or `*stop`
  /// becomes true; after a CLOSE it waits for a new handshake on the same
  /// link. The robot is brought to rest in every case. Returns why the
  /// session ended. `log` (optional) receives one line per event.
  std::string serve(robot::Transport& link, const std::atomic<bool>* stop = nullptr,
                    const std::function<void(const std::string&)>& log = {});

  const ArcosSessionStats& stats() const { return stats_; }

 private:
  void handle(robot::Transport& link, const robot::arcos::Packet& p, double wall_s,
              const std::function<void(const std::string&)>& log);
  void send_sip(robot::Transport& link);
  void control();  // the position modes (HEAD, DHEAD, MOVE)
  void apply_motion();

  SimRobot& robot_;
  ArcosServerDef def_;
  ArcosSessionStats stats_;
  enum class State { Sync0, Sync1, Sync2, Ready, Open } state_ = State::Sync0;
  bool motors_ = false;
  bool closed_ = false;
  double last_command_s_ = 0.0;
  bool watchdog_tripped_ = false;
  // Motion modes of the firmware.
  enum class Mode { Velocity, Wheels, Heading, Move } mode_ = Mode::Velocity;
  double trans_mms_ = 0, rot_dps_ = 0, left_mms_ = 0, right_mms_ = 0;
  double target_heading_rad_ = 0, move_left_m_ = 0;
  Pose2 move_start_;
  double max_trans_mms_, max_rot_dps_;
  Pose2 origin_;  // odometry pose at which ARCOS counts from zero
  std::vector<std::pair<std::uint8_t, std::uint16_t>> sonar_;
};

}  // namespace sectornav::sim
