#pragma once
/// \file
/// The AmigoBot over ARCOS as a Robot backend: a real robot on a serial line,
/// or an ARCOS simulator (`sectornav serve-arcos`, MobileSim) over TCP. All
/// I/O happens inside the calls (no thread): `wait_until` reads SIPs while it
/// waits and keeps the link alive. Every blocking read and write has a
/// timeout; a link that stops delivering SIPs stops the robot, and the
/// backend then reconnects with back-off or throws RobotError — it never
/// hangs.

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sectornav/arcos/codec.hpp"
#include "sectornav/arcos/transport.hpp"
#include "sectornav/robot/robot.hpp"

namespace sectornav::robot {

/// Settings of the ARCOS backend.
struct ArcosDef {
  std::optional<AmigoSubtype> subtype;  ///< Default: the subclass the robot reports in SYNC2.
  double link_timeout_s = 2.0;          ///< No SIP for this long means a lost link.
  double keepalive_s = 0.5;     ///< Resend the motion command (or PULSE) after this much silence.
  double io_timeout_s = 1.0;    ///< Every write gives up after this.
  double sync_timeout_s = 1.0;  ///< Wait for each handshake reply.
  int sync_tries = 10;          ///< Handshake attempts before giving up.
  int reconnect_attempts = 0;   ///< After a lost link; 0 fails at once.
  double reconnect_backoff_s = 0.5;  ///< First back-off; doubles with each attempt.
  int baud = 9600;  ///< Serial: switch to this rate with HOSTBAUD after CONFIG (serial:DEVICE:BAUD
                    ///< sets it).
  /// Time for every transducer to fire once (a scan's dwell at each stop);
  /// 0: from the config packet's SonarCycle (ms per transducer), else 0.35 s.
  /// Never less than one SIP cycle, which carries the readings.
  double sonar_cycle_s = 0.0;
  Pose2 initial_pose;  ///< Odometry pose reported for the first SIP.
  /// How long a command may take to show in the SIPs beyond one SIP cycle
  /// (serial transmission, the firmware's cycle, a simulator's step).
  double latency_allowance_s = 0.3;
  /// Turn and drive with the firmware's position control (DHEAD, MOVE), which
  /// runs on the robot at its own cycle; false: our controller over the SIPs
  /// (kept to measure the difference).
  bool position_control = true;
  /// Ask an ARCOS simulator (MobileSim, AMRISim, serve-arcos) for its true
  /// pose (SIM_STAT 2: a SIMSTAT before each SIP); ignored by real robots.
  bool ground_truth = true;
  /// Move a simulated robot to this true pose (SIM_SET_POSE) after connecting.
  std::optional<Pose2> place_at;
  /// Receives one line per link event worth knowing (the first corrupted
  /// packet, a SIP that did not decode, the simulator detected, ...).
  std::function<void(const std::string&)> log;
  /// Checked in every call; when set (from a SIGINT/SIGTERM handler), the
  /// backend stops and closes the robot and throws RobotError.
  const std::atomic<bool>* interrupt = nullptr;
};

/// Link counters.
struct ArcosStats {
  arcos::ReaderStats reader;  ///< Good packets, bad checksums and lengths, skipped bytes.
  long sips = 0;              ///< Standard SIPs decoded.
  long bad_sips = 0;          ///< SIP-id packets whose fields did not decode.
  long late_sips = 0;         ///< SIPs that came more than 1.5 SIP cycles after the previous.
  long simstats = 0;          ///< SIMSTAT packets (true pose) decoded.
  long bad_simstats = 0;      ///< SIMSTAT packets that did not decode.
  long other_packets = 0;     ///< Valid packets of other ids, ignored.
  long sent = 0;              ///< Packets sent.
  int reconnects = 0;
  int sync_attempts = 0;  ///< Handshake attempts of the last connection.
};

class ArcosRobot final : public Robot {
 public:
  /// Opens the endpoint and connects (handshake, OPEN, CONFIG, ENABLE,
  /// SONAR). Throws RobotError naming the endpoint and what failed.
  ArcosRobot(const Endpoint& endpoint, ArcosDef def = {});
  /// Connects over an open transport (no reconnection possible).
  ArcosRobot(std::unique_ptr<Transport> link, ArcosDef def = {});
  /// Closes the robot (stop, ENABLE 0, CLOSE).
  ~ArcosRobot() override;

  const RobotDescription& description() const override { return desc_; }
  void command_velocity(double v_mps, double w_radps) override;
  void command_wheels(double left_mps, double right_mps) override;
  void stop() override;
  Odometry odometry() override;
  std::vector<SonarReading> take_sonar() override;
  double now() override;
  void wait_until(double t_s) override;
  bool has_position_control() const override { return def_.position_control; }
  void command_turn(double delta_rad, double max_rot_speed_radps) override;
  void command_move(double distance_m, double max_speed_mps) override;
  double feedback_delay_s() const override;
  double update_period_s() const override { return sip_cycle_s(); }
  void wait_for_update(double t_s) override;
  /// The newest SIMSTAT true pose, when the robot is a simulator that sends them.
  std::optional<Pose2> ground_truth() override;
  /// Whether the robot said it is a simulator (SYNC2 name MobileSim or AMRISim, or serial SIM).
  bool is_simulator() const { return simulator_; }

  /// Stops and closes the robot. Idempotent; never throws.
  void close();
  const arcos::Identity& identity() const { return identity_; }
  const arcos::ConfigPacket& config() const { return config_; }
  AmigoSubtype subtype() const { return subtype_; }
  ArcosStats stats() const;

 private:
  void connect();
  void handshake();
  std::optional<arcos::Packet> await(double timeout_s, std::uint8_t id);
  /// Reads and handles packets until `until_s`, or until the first SIP when `until_sip`.
  void service(double until_s, bool until_sip = false);
  void on_packet(const arcos::Packet& p);
  void send(const arcos::Bytes& packet);
  void send_motion();
  void set_limit(arcos::Command which, int value, int& sent);
  void note(const std::string& line);
  double sip_cycle_s() const;  // from the config packet
  void place();
  void repair();
  void check();
  [[noreturn]] void fail(const std::string& why);
  void recover(const std::string& why);

  std::optional<Endpoint> endpoint_;
  ArcosDef def_;
  std::unique_ptr<Transport> link_;
  arcos::PacketReader reader_;
  ArcosStats stats_;
  arcos::Identity identity_;
  arcos::ConfigPacket config_;
  AmigoSubtype subtype_ = AmigoSubtype::Amigo;
  RobotDescription desc_;
  bool open_ = false;
  double t0_ = 0.0;
  double last_sent_s_ = -1e300, last_sip_s_ = 0.0;
  // Motion command to keep alive.
  enum class Motion { None, Velocity, Wheels, Position } motion_ = Motion::None;
  int setrv_sent_ = -1, setv_sent_ = -1;        // SETRV (deg/s), SETV (mm/s) in force
  int setrv_default_ = -1, setv_default_ = -1;  // as the robot had them at connection
  double cmd_a_ = 0.0, cmd_b_ = 0.0;
  // Odometry.
  arcos::Unwrapper ux_, uy_;
  bool have_base_ = false;
  Pose2 base_, origin_, odom_;
  Odometry latest_;
  bool have_previous_sip_ = false;
  Odometry previous_;  // the SIP before latest_
  std::vector<SonarReading> pending_;
  // Ground truth from an ARCOS simulator.
  bool simulator_ = false;
  bool placed_ = false;
  std::optional<Pose2> truth_;
  double last_simstat_s_ = -1e300, simstat_asked_s_ = -1e300, enabled_sent_s_ = 0.0;
  std::uint16_t flags_ = 0;   // of the newest SIP
  std::string last_problem_;  // the newest packet that did not decode, with its byte
};

}  // namespace sectornav::robot
