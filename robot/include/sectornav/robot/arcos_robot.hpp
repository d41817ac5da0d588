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
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sectornav/robot/arcos.hpp"
#include "sectornav/robot/robot.hpp"
#include "sectornav/robot/transport.hpp"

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
  int baud = 9600;                   ///< Serial: switch to this rate with HOSTBAUD after CONFIG.
  double sonar_cycle_s = 0.35;       ///< Time for every transducer to fire once (scan dwell).
  Pose2 initial_pose;                ///< Odometry pose reported for the first SIP.
  /// Checked in every call; when set (from a SIGINT/SIGTERM handler), the
  /// backend stops and closes the robot and throws RobotError.
  const std::atomic<bool>* interrupt = nullptr;
};

/// Link counters.
struct ArcosStats {
  arcos::ReaderStats reader;  ///< Good packets, bad checksums and lengths, skipped bytes.
  long sips = 0;              ///< Standard SIPs decoded.
  long bad_sips = 0;          ///< SIP-id packets whose fields did not decode.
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
  void service(double until_s);
  void on_packet(const arcos::Packet& p);
  void send(const arcos::Bytes& packet);
  void send_motion();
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
  enum class Motion { None, Velocity, Wheels } motion_ = Motion::None;
  double cmd_a_ = 0.0, cmd_b_ = 0.0;
  // Odometry.
  arcos::Unwrapper ux_, uy_;
  bool have_base_ = false;
  Pose2 base_, origin_, odom_;
  Odometry latest_;
  std::vector<SonarReading> pending_;
};

}  // namespace sectornav::robot
