#pragma once
/// \file
/// The ARCOS protocol of the AmigoBot (and the Pioneer family): framing,
/// checksums, commands, and the server information packets (SIP), both
/// directions, as plain byte manipulation with no I/O. The facts come from
/// the project's ARCOS fact sheet (docs/arcos.md).
///
/// A packet is `FA FB N body... cksum_hi cksum_lo`: N counts the body (the
/// packet id and its arguments) plus the 2 checksum bytes. Integers inside are
/// little-endian; the checksum alone is sent high byte first.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sectornav/robot/description.hpp"

namespace sectornav::robot::arcos {

using Bytes = std::vector<std::uint8_t>;

/// Command numbers (the fact sheet's table).
enum class Command : std::uint8_t {
  Pulse = 0,
  Open = 1,
  Close = 2,
  Enable = 4,
  SetA = 5,
  SetV = 6,
  SetO = 7,
  Move = 8,
  Rotate = 9,
  SetRV = 10,
  Vel = 11,
  Head = 12,
  DHead = 13,
  Config = 18,
  Encoder = 19,
  SetRVDir = 20,
  RVel = 21,
  SetRA = 23,
  Sonar = 28,
  Stop = 29,
  Vel2 = 32,
  IoRequest = 40,
  BumpStall = 44,
  HostBaud = 50,
  EStop = 55,
  SoundTog = 92,
  SimSetPose = 224,
  SimReset = 225,
  SimCtrl = 236,
  SimStat = 237,
  SimMessage = 238,
};
/// The name of a command ("VEL"), or "#n" for a number not in the table.
std::string command_name(std::uint8_t id);

constexpr std::uint8_t kHeader0 = 0xFA, kHeader1 = 0xFB;
constexpr std::uint8_t kArgPositive = 0x3B, kArgNegative = 0x1B, kArgString = 0x2B;
constexpr std::uint8_t kSipStopped = 0x32, kSipMoving = 0x33, kConfigPacket = 0x20;
constexpr std::uint8_t kSimStatPacket = 0x62;
/// Whole packets stay below this many bytes (the protocol's one limit): a
/// length byte of at most kMaxPacket - 4, and a string argument of at most
/// kMaxString characters (id, type, length and checksum take the rest).
constexpr std::size_t kMaxPacket = 200;
constexpr std::size_t kMaxLengthByte = kMaxPacket - 4;
constexpr std::size_t kMaxString = kMaxLengthByte - 5;
/// A range this large (mm) means that the transducer heard nothing.
constexpr std::uint16_t kNoEchoMm = 5000;

/// The checksum of a packet body (id through last argument byte).
std::uint16_t checksum(std::span<const std::uint8_t> body);
/// The whole packet for a body: header, length, body, checksum.
Bytes frame(std::span<const std::uint8_t> body);

/// SYNC0, SYNC1 or SYNC2 (k = 0, 1, 2), which carry no argument.
Bytes sync(int k);
/// A command without argument.
Bytes command(Command c);
/// A command with an integer argument, |value| <= 65535.
Bytes command(Command c, int value);
/// A command with a string argument; longer than kMaxString (191)
/// characters it is cut there, as the packet could not hold it.
Bytes command(Command c, std::string_view text);
/// VEL2 from wheel speeds in mm/s with the subtype's divisor (each side a
/// signed byte, clipped).
Bytes vel2(double left_mms, double right_mms, double divisor);
/// The wheel speeds (mm/s) of a VEL2 argument as it was decoded: clients send
/// the two signed bytes as one integer, positive (0x3B) or, as ARIA does when
/// the left byte is negative, negative (0x1B); both are the same 16 bits.
std::pair<double, double> vel2_speeds(int value, double divisor);
/// SIM_SET_POSE (224): an argument-type byte, then x, y (mm) and heading (deg)
/// as 4-byte signed little-endian integers (MobileSim, AMRISim).
Bytes sim_set_pose(std::int32_t x_mm, std::int32_t y_mm, std::int32_t heading_deg);

/// One packet as read from the wire: its body without header, length or
/// checksum. body[0] is the packet id.
struct Packet {
  Bytes body;
  std::uint8_t id() const { return body.empty() ? 0 : body[0]; }
};

/// Counters of a PacketReader.
struct ReaderStats {
  long packets = 0;        ///< Good packets returned.
  long bad_checksum = 0;   ///< Complete packets whose checksum did not match.
  long bad_length = 0;     ///< Headers followed by an impossible length byte.
  long skipped_bytes = 0;  ///< Bytes dropped while looking for a header.
};

/// Reassembles packets from an arbitrary byte stream. A bad checksum or
/// length drops only the header byte and resynchronises on the next `FA FB`,
/// so one corrupted byte costs at most the packets it touches. Never blocks;
/// memory is bounded.
class PacketReader {
 public:
  void feed(std::span<const std::uint8_t> bytes);
  /// The next complete, valid packet, if any.
  std::optional<Packet> next();
  const ReaderStats& stats() const { return stats_; }
  std::size_t buffered() const { return buffer_.size() - start_; }

 private:
  Bytes buffer_;
  std::size_t start_ = 0;
  ReaderStats stats_;
};

/// A command's argument.
struct Argument {
  enum class Kind { None, Int, String };
  Kind kind = Kind::None;
  int value = 0;
  std::string text;
};

/// A command as the robot side decodes it.
struct DecodedCommand {
  std::uint8_t id = 0;
  Argument arg;
};
/// Decodes a command packet; an error names the byte at fault.
std::optional<DecodedCommand> decode_command(const Packet& p, std::string* error = nullptr);

/// Conversion factors of a robot subtype (fact sheet, "The AmigoBot").
struct SubtypeParams {
  const char* name;
  double dist_conv;   ///< mm per position count.
  double vel_conv;    ///< mm/s per velocity count.
  double angle_conv;  ///< rad per heading count (4096 counts = 2 pi).
  double range_conv;  ///< mm per sonar count.
  double vel2_div;    ///< mm/s per VEL2 unit.
};
const SubtypeParams& params(AmigoSubtype subtype);
/// "amigo" or "amigo-sh" (case-insensitive); std::nullopt otherwise.
std::optional<AmigoSubtype> parse_subtype(std::string_view text);

/// A standard SIP's fields, in raw counts.
struct Sip {
  bool moving = false;
  std::uint16_t x = 0, y = 0;  ///< Low 15 bits count; they wrap.
  std::int16_t heading = 0;    ///< Counts of angle_conv.
  std::int16_t left_vel = 0, right_vel = 0;
  std::uint8_t battery = 0;         ///< 0.1 V.
  std::uint16_t stall_bumpers = 0;  ///< Bit 0 left stall, bit 8 right stall.
  std::int16_t control = 0;
  std::uint16_t flags = 0;  ///< Bit 0 motors on, bits 1-4 sonar arrays on, bit 5 e-stop.
  std::uint8_t compass = 0;
  std::vector<std::pair<std::uint8_t, std::uint16_t>> sonars;  ///< (index, range counts).
  bool left_stall() const { return stall_bumpers & 0x0001; }
  bool right_stall() const { return stall_bumpers & 0x0100; }
};
/// Decodes a standard SIP (id 0x32 or 0x33). Fields after the sonar readings
/// are optional. An error names the byte at fault.
std::optional<Sip> decode_sip(const Packet& p, std::string* error = nullptr);
/// Encodes a standard SIP with the five trailing I/O bytes.
Bytes encode_sip(const Sip& sip);

/// The configuration packet (id 0x20), every field in the order in which
/// ARCOS sends it and ARIA's config-packet reader takes it (fact sheet, "The
/// config packet"). ARIA adopts the current maxima (rot_vel_max,
/// trans_vel_max, the accelerations) as its own limits at connection, so a
/// server must fill them. A reader takes what is there: older firmware ends
/// the packet earlier.
struct ConfigPacket {
  std::string robot_type = "Pioneer", subtype = "amigo", serial = "SN0";
  std::uint8_t four_mot = 0;
  std::uint16_t rot_vel_top = 300;     ///< deg/s.
  std::uint16_t trans_vel_top = 1000;  ///< mm/s.
  std::uint16_t rot_acc_top = 300;     ///< deg/s^2.
  std::uint16_t trans_acc_top = 1000;  ///< mm/s^2.
  std::uint16_t pwm_max = 1000;
  std::string name = "sectornav";
  std::uint8_t sip_cycle = 100;  ///< ms.
  std::uint8_t host_baud = 0;    ///< HOSTBAUD code currently in use.
  std::uint8_t aux_baud = 0;
  std::uint16_t gripper = 0;
  std::uint16_t front_sonar = 1;
  std::uint8_t rear_sonar = 1;
  std::uint16_t low_battery = 110;  ///< 0.1 V.
  std::uint16_t rev_count = 0;
  std::uint16_t watchdog_ms = 2000;
  // Fields after the watchdog (absent from old firmware; 0 when absent).
  std::uint8_t normal_mpacs = 0;
  std::uint16_t stall_val = 0, stall_count = 0, joy_vel = 0, joy_rot_vel = 0;
  std::uint16_t rot_vel_max = 0;               ///< Current maximum, deg/s (SETRV).
  std::uint16_t trans_vel_max = 0;             ///< Current maximum, mm/s (SETV).
  std::uint16_t rot_accel = 0, rot_decel = 0;  ///< deg/s^2 (SETRA).
  std::uint16_t rot_kp = 0, rot_kv = 0, rot_ki = 0;
  std::uint16_t trans_accel = 0, trans_decel = 0;  ///< mm/s^2 (SETA).
  std::uint16_t trans_kp = 0, trans_kv = 0, trans_ki = 0;
  std::uint8_t front_bumps = 0, rear_bumps = 0, has_charger = 0;
  std::uint8_t sonar_cycle = 0;  ///< ms between two transducers' firings.
  std::uint8_t reset_baud = 0, gyro_type = 0;
  std::int16_t drift_factor = 0;
  std::uint8_t aux2_baud = 0, aux3_baud = 0;
  std::uint16_t ticks_mm = 0, shutdown_voltage = 0;
  std::string firmware = "";
  std::uint16_t gyro_cw = 0, gyro_ccw = 0;
  std::uint8_t kinematics_delay = 0;
  std::uint16_t lat_vel_top = 0, lat_acc_top = 0, lat_vel_max = 0, lat_accel = 0, lat_decel = 0;
  std::uint16_t charge_threshold = 0;
  /// How many fields the decoded packet carried (encode: all of them).
  int fields = 0;
};
Bytes encode_config(const ConfigPacket& c);
std::optional<ConfigPacket> decode_config(const Packet& p, std::string* error = nullptr);

/// The SIMSTAT packet (id 0x62) of MobileSim and AMRISim, the reply to
/// SIM_STAT: the simulator's true pose in the map's frame.
struct SimStat {
  std::uint32_t flags = 0;  ///< Bit 0 map loaded, bit 1 georeferenced, bit 2 odometry error.
  std::uint16_t sim_interval_ms = 0, real_interval_ms = 0, last_interval_ms = 0;
  std::int32_t x_mm = 0, y_mm = 0, z_mm = 0;
  std::int32_t heading_deg = 0;                               ///< Whole degrees, rounded.
  std::int32_t latitude = 0, longitude = 0, altitude_cm = 0;  ///< Degrees x 1e6; cm.
  std::int32_t gps_quality = -1;
  std::int32_t odom_error_x = 0, odom_error_y = 0, odom_error_heading = 0;  ///< x 1e6.
};
Bytes encode_simstat(const SimStat& s);
/// Needs the fields up to the true heading; what follows is optional.
std::optional<SimStat> decode_simstat(const Packet& p, std::string* error = nullptr);

/// The three NUL-terminated strings of the SYNC2 reply.
struct Identity {
  std::string name, robot_class, subclass;
};
Bytes encode_sync2_reply(const Identity& id);
std::optional<Identity> decode_sync2_reply(const Packet& p);

/// HOSTBAUD's code for a baud rate (9600 -> 0, ... 115200 -> 4), or -1.
int host_baud_code(int baud);

/// Turns the wrapping 15-bit position counts of successive SIPs into an
/// unwrapped count (a jump over 0x1000 counts is a wrap).
class Unwrapper {
 public:
  long update(std::uint16_t raw);
  void reset() { started_ = false; }

 private:
  bool started_ = false;
  int last_ = 0;
  long total_ = 0;
};

}  // namespace sectornav::robot::arcos
