#include "sectornav/arcos/codec.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace sectornav::robot::arcos {

namespace {

void put_u16(Bytes& b, std::uint16_t v) {
  b.push_back(static_cast<std::uint8_t>(v & 0xFF));
  b.push_back(static_cast<std::uint8_t>(v >> 8));
}

void put_u32(Bytes& b, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b.push_back(static_cast<std::uint8_t>((v >> (8 * k)) & 0xFF));
}

void put_string(Bytes& b, const std::string& s) {
  b.insert(b.end(), s.begin(), s.end());
  b.push_back(0);
}

// Reads little-endian fields from a packet body, remembering the first
// failure with its byte offset.
class Cursor {
 public:
  explicit Cursor(const Bytes& b, std::size_t at = 1) : b_(b), at_(at) {}
  bool has(std::size_t n) const { return at_ + n <= b_.size(); }
  std::size_t at() const { return at_; }
  std::uint8_t u8() { return b_[at_++]; }
  std::uint16_t u16() {
    const std::uint16_t v = static_cast<std::uint16_t>(b_[at_] | (b_[at_ + 1] << 8));
    at_ += 2;
    return v;
  }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(b_[at_ + k]) << (8 * k);
    at_ += 4;
    return v;
  }
  std::optional<std::string> cstring() {
    const auto end = std::find(b_.begin() + static_cast<long>(at_), b_.end(), 0);
    if (end == b_.end()) return std::nullopt;
    std::string s(b_.begin() + static_cast<long>(at_), end);
    at_ = static_cast<std::size_t>(end - b_.begin()) + 1;
    return s;
  }

 private:
  const Bytes& b_;
  std::size_t at_;
};

bool fail(std::string* error, const std::string& what) {
  if (error) *error = what;
  return false;
}

}  // namespace

std::string command_name(std::uint8_t id) {
  switch (static_cast<Command>(id)) {
    case Command::Pulse:
      return "PULSE";
    case Command::Open:
      return "OPEN";
    case Command::Close:
      return "CLOSE";
    case Command::Enable:
      return "ENABLE";
    case Command::SetA:
      return "SETA";
    case Command::SetV:
      return "SETV";
    case Command::SetO:
      return "SETO";
    case Command::Move:
      return "MOVE";
    case Command::Rotate:
      return "ROTATE";
    case Command::SetRV:
      return "SETRV";
    case Command::Vel:
      return "VEL";
    case Command::Head:
      return "HEAD";
    case Command::DHead:
      return "DHEAD";
    case Command::Config:
      return "CONFIG";
    case Command::RVel:
      return "RVEL";
    case Command::SetRA:
      return "SETRA";
    case Command::Sonar:
      return "SONAR";
    case Command::Stop:
      return "STOP";
    case Command::Vel2:
      return "VEL2";
    case Command::BumpStall:
      return "BUMPSTALL";
    case Command::HostBaud:
      return "HOSTBAUD";
    case Command::EStop:
      return "ESTOP";
    case Command::SimSetPose:
      return "SIM_SET_POSE";
    case Command::SimReset:
      return "SIM_RESET";
    case Command::Encoder:
      return "ENCODER";
    case Command::SetRVDir:
      return "SETRVDIR";
    case Command::IoRequest:
      return "IOREQUEST";
    case Command::SoundTog:
      return "SOUNDTOG";
    case Command::SimCtrl:
      return "SIM_CTRL";
    case Command::SimStat:
      return "SIM_STAT";
    case Command::SimMessage:
      return "SIM_MESSAGE";
  }
  return "#" + std::to_string(id);
}

std::uint16_t checksum(std::span<const std::uint8_t> body) {
  std::uint16_t sum = 0;
  std::size_t i = 0;
  for (; i + 1 < body.size(); i += 2)
    sum = static_cast<std::uint16_t>(sum + ((body[i] << 8) | body[i + 1]));
  if (i < body.size()) sum = static_cast<std::uint16_t>(sum ^ body[i]);
  return sum;
}

Bytes frame(std::span<const std::uint8_t> body) {
  Bytes p{kHeader0, kHeader1, static_cast<std::uint8_t>(body.size() + 2)};
  p.insert(p.end(), body.begin(), body.end());
  const std::uint16_t c = checksum(body);
  p.push_back(static_cast<std::uint8_t>(c >> 8));
  p.push_back(static_cast<std::uint8_t>(c & 0xFF));
  return p;
}

Bytes sync(int k) {
  const std::uint8_t b[1] = {static_cast<std::uint8_t>(k)};
  return frame(b);
}

Bytes command(Command c) {
  const std::uint8_t b[1] = {static_cast<std::uint8_t>(c)};
  return frame(b);
}

Bytes command(Command c, int value) {
  const int mag = std::min(std::abs(value), 0xFFFF);
  const std::uint8_t b[4] = {static_cast<std::uint8_t>(c), value < 0 ? kArgNegative : kArgPositive,
                             static_cast<std::uint8_t>(mag & 0xFF),
                             static_cast<std::uint8_t>(mag >> 8)};
  return frame(b);
}

Bytes command(Command c, std::string_view text) {
  const std::size_t n = std::min(text.size(), kMaxString);
  Bytes b{static_cast<std::uint8_t>(c), kArgString, static_cast<std::uint8_t>(n)};
  b.insert(b.end(), text.begin(), text.begin() + static_cast<long>(n));
  return frame(b);
}

Bytes vel2(double left_mms, double right_mms, double divisor) {
  auto side = [&](double v) {
    const long q = std::lround(std::clamp(v / divisor, -128.0, 127.0));
    return static_cast<std::uint8_t>(static_cast<std::int8_t>(q));
  };
  // Two bytes as one integer argument: high byte left, low byte right.
  const int packed = (side(left_mms) << 8) | side(right_mms);
  const std::uint8_t b[4] = {static_cast<std::uint8_t>(Command::Vel2), kArgPositive,
                             static_cast<std::uint8_t>(packed & 0xFF),
                             static_cast<std::uint8_t>(packed >> 8)};
  return frame(b);
}

std::pair<double, double> vel2_speeds(int value, double divisor) {
  // The 16 bits as sent, whichever sign the argument carried.
  const auto raw = static_cast<std::uint16_t>(value);
  return {static_cast<std::int8_t>(raw >> 8) * divisor,
          static_cast<std::int8_t>(raw & 0xFF) * divisor};
}

Bytes sim_set_pose(std::int32_t x_mm, std::int32_t y_mm, std::int32_t heading_deg) {
  Bytes b{static_cast<std::uint8_t>(Command::SimSetPose), kArgPositive};
  put_u32(b, static_cast<std::uint32_t>(x_mm));
  put_u32(b, static_cast<std::uint32_t>(y_mm));
  put_u32(b, static_cast<std::uint32_t>(heading_deg));
  return frame(b);
}

void PacketReader::feed(std::span<const std::uint8_t> bytes) {
  if (start_ > 0 && start_ >= buffer_.size() / 2) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<long>(start_));
    start_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

std::optional<Packet> PacketReader::next() {
  while (true) {
    // Find a header.
    std::size_t i = start_;
    while (i + 1 < buffer_.size() && !(buffer_[i] == kHeader0 && buffer_[i + 1] == kHeader1)) ++i;
    if (i + 1 >= buffer_.size()) {
      // Keep a trailing FA: it may start a header.
      const std::size_t keep = (i < buffer_.size() && buffer_[i] == kHeader0) ? 1 : 0;
      const std::size_t drop = buffer_.size() - keep - start_;
      stats_.skipped_bytes += static_cast<long>(drop);
      start_ = buffer_.size() - keep;
      return std::nullopt;
    }
    stats_.skipped_bytes += static_cast<long>(i - start_);
    start_ = i;
    if (start_ + 3 > buffer_.size()) return std::nullopt;  // length byte not here yet
    const std::size_t n = buffer_[start_ + 2];
    if (n < 3 || n > kMaxLengthByte) {
      ++stats_.bad_length;
      start_ += 1;  // resynchronise after this header byte
      continue;
    }
    if (start_ + 3 + n > buffer_.size()) return std::nullopt;  // incomplete
    const std::span<const std::uint8_t> body(buffer_.data() + start_ + 3, n - 2);
    const std::uint16_t sent = static_cast<std::uint16_t>((buffer_[start_ + 3 + n - 2] << 8) |
                                                          buffer_[start_ + 3 + n - 1]);
    if (checksum(body) != sent) {
      ++stats_.bad_checksum;
      start_ += 1;
      continue;
    }
    Packet p{Bytes(body.begin(), body.end())};
    start_ += 3 + n;
    ++stats_.packets;
    return p;
  }
}

std::optional<DecodedCommand> decode_command(const Packet& p, std::string* error) {
  if (p.body.empty()) {
    fail(error, "empty packet");
    return std::nullopt;
  }
  DecodedCommand c;
  c.id = p.body[0];
  if (p.body.size() == 1) return c;
  const std::uint8_t type = p.body[1];
  if (type == kArgPositive || type == kArgNegative) {
    if (p.body.size() != 4) {
      fail(error, "command " + command_name(c.id) +
                      ": integer argument needs 2 bytes at byte 2, got " +
                      std::to_string(p.body.size() - 2));
      return std::nullopt;
    }
    c.arg.kind = Argument::Kind::Int;
    const int mag = p.body[2] | (p.body[3] << 8);
    c.arg.value = type == kArgNegative ? -mag : mag;
    return c;
  }
  if (type == kArgString) {
    if (p.body.size() < 3 || p.body.size() != 3u + p.body[2]) {
      fail(error, "command " + command_name(c.id) + ": string length byte 2 does not match");
      return std::nullopt;
    }
    c.arg.kind = Argument::Kind::String;
    c.arg.text.assign(p.body.begin() + 3, p.body.end());
    return c;
  }
  fail(
      error, "command " + command_name(c.id) + ": unknown argument type 0x" + [&] {
        char buf[8];
        std::snprintf(buf, sizeof buf, "%02X", type);
        return std::string(buf);
      }() + " at byte 1");
  return std::nullopt;
}

const SubtypeParams& params(AmigoSubtype s) {
  // The fact sheet's AngleConvFactor 0.00153 is 2 pi / 4096 rounded; the
  // exact value keeps a full turn at 4096 counts.
  constexpr double kAngle = 2.0 * 3.14159265358979323846 / 4096.0;
  static const SubtypeParams amigo{"amigo", 0.5083, 0.6154, kAngle, 1.0, 20.0};
  static const SubtypeParams amigo_sh{"amigo-sh", 1.0, 1.0, kAngle, 1.0, 20.0};
  return s == AmigoSubtype::Amigo ? amigo : amigo_sh;
}

std::optional<AmigoSubtype> parse_subtype(std::string_view text) {
  std::string t(text);
  for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (t == "amigo") return AmigoSubtype::Amigo;
  if (t == "amigo-sh" || t == "amigo_sh" || t == "amigosh") return AmigoSubtype::AmigoSh;
  return std::nullopt;
}

std::optional<Sip> decode_sip(const Packet& p, std::string* error) {
  if (p.id() != kSipStopped && p.id() != kSipMoving) {
    fail(error, "not a standard SIP");
    return std::nullopt;
  }
  Cursor c(p.body);
  if (!c.has(19)) {
    fail(error, "SIP of " + std::to_string(p.body.size()) +
                    " bytes ends before the sonar count at byte 19");
    return std::nullopt;
  }
  Sip s;
  s.moving = p.id() == kSipMoving;
  s.x = c.u16();
  s.y = c.u16();
  s.heading = static_cast<std::int16_t>(c.u16());
  s.left_vel = static_cast<std::int16_t>(c.u16());
  s.right_vel = static_cast<std::int16_t>(c.u16());
  s.battery = c.u8();
  s.stall_bumpers = c.u16();
  s.control = static_cast<std::int16_t>(c.u16());
  s.flags = c.u16();
  s.compass = c.u8();
  const int n = c.u8();
  if (!c.has(3u * static_cast<std::size_t>(n))) {
    fail(error, "SIP announces " + std::to_string(n) + " sonar readings at byte 19 but carries " +
                    std::to_string((p.body.size() - c.at()) / 3));
    return std::nullopt;
  }
  for (int k = 0; k < n; ++k) {
    const std::uint8_t index = c.u8();
    s.sonars.emplace_back(index, c.u16());
  }
  return s;  // gripper, I/O and later optional fields are not needed
}

Bytes encode_sip(const Sip& s) {
  Bytes b{s.moving ? kSipMoving : kSipStopped};
  put_u16(b, s.x);
  put_u16(b, s.y);
  put_u16(b, static_cast<std::uint16_t>(s.heading));
  put_u16(b, static_cast<std::uint16_t>(s.left_vel));
  put_u16(b, static_cast<std::uint16_t>(s.right_vel));
  b.push_back(s.battery);
  put_u16(b, s.stall_bumpers);
  put_u16(b, static_cast<std::uint16_t>(s.control));
  put_u16(b, s.flags);
  b.push_back(s.compass);
  const std::size_t n = std::min<std::size_t>(s.sonars.size(), 50);
  b.push_back(static_cast<std::uint8_t>(n));
  for (std::size_t k = 0; k < n; ++k) {
    b.push_back(s.sonars[k].first);
    put_u16(b, s.sonars[k].second);
  }
  for (int k = 0; k < 5; ++k) b.push_back(0);  // gripper, analog port, analog, digital in/out
  return frame(b);
}

namespace {

// One visitor over the config packet's fields in wire order, for the encoder
// and the decoder alike, so that the two cannot disagree on the order.
template <class F>
bool config_fields(ConfigPacket& c, F&& f) {
  return f.str(c.robot_type, "robot type") && f.str(c.subtype, "subtype") &&
         f.str(c.serial, "serial number") && f.u8(c.four_mot) && f.u16(c.rot_vel_top) &&
         f.u16(c.trans_vel_top) && f.u16(c.rot_acc_top) && f.u16(c.trans_acc_top) &&
         f.u16(c.pwm_max) && f.str(c.name, "name") && f.u8(c.sip_cycle) && f.u8(c.host_baud) &&
         f.u8(c.aux_baud) && f.u16(c.gripper) && f.u16(c.front_sonar) && f.u8(c.rear_sonar) &&
         f.u16(c.low_battery) && f.u16(c.rev_count) && f.u16(c.watchdog_ms) &&
         f.u8(c.normal_mpacs) && f.u16(c.stall_val) && f.u16(c.stall_count) && f.u16(c.joy_vel) &&
         f.u16(c.joy_rot_vel) && f.u16(c.rot_vel_max) && f.u16(c.trans_vel_max) &&
         f.u16(c.rot_accel) && f.u16(c.rot_decel) && f.u16(c.rot_kp) && f.u16(c.rot_kv) &&
         f.u16(c.rot_ki) && f.u16(c.trans_accel) && f.u16(c.trans_decel) && f.u16(c.trans_kp) &&
         f.u16(c.trans_kv) && f.u16(c.trans_ki) && f.u8(c.front_bumps) && f.u8(c.rear_bumps) &&
         f.u8(c.has_charger) && f.u8(c.sonar_cycle) && f.u8(c.reset_baud) && f.u8(c.gyro_type) &&
         f.s16(c.drift_factor) && f.u8(c.aux2_baud) && f.u8(c.aux3_baud) && f.u16(c.ticks_mm) &&
         f.u16(c.shutdown_voltage) && f.str(c.firmware, "firmware version") && f.u16(c.gyro_cw) &&
         f.u16(c.gyro_ccw) && f.u8(c.kinematics_delay) && f.u16(c.lat_vel_top) &&
         f.u16(c.lat_acc_top) && f.u16(c.lat_vel_max) && f.u16(c.lat_accel) && f.u16(c.lat_decel) &&
         f.u16(c.charge_threshold);
}

struct ConfigWriter {
  Bytes& b;
  int& fields;
  bool str(const std::string& s, const char*) { return put_string(b, s), ++fields; }
  bool u8(std::uint8_t v) { return b.push_back(v), ++fields; }
  bool u16(std::uint16_t v) { return put_u16(b, v), ++fields; }
  bool s16(std::int16_t v) { return u16(static_cast<std::uint16_t>(v)); }
};

struct ConfigZero {
  bool str(std::string& s, const char*) { return s.clear(), true; }
  bool u8(std::uint8_t& v) { return v = 0, true; }
  bool u16(std::uint16_t& v) { return v = 0, true; }
  bool s16(std::int16_t& v) { return v = 0, true; }
};

struct ConfigReader {
  Cursor& c;
  int& fields;
  std::string* error;
  bool bad = false;
  bool str(std::string& out, const char* what) {
    if (!c.has(1)) return false;  // the packet ends here: the rest stays 0
    auto s = c.cstring();
    if (!s) {
      bad = true;
      return fail(error, std::string("config packet: ") + what + " at byte " +
                             std::to_string(c.at()) + " has no terminating NUL");
    }
    out = *s;
    return ++fields;
  }
  bool u8(std::uint8_t& v) { return c.has(1) && (v = c.u8(), ++fields); }
  bool u16(std::uint16_t& v) { return c.has(2) && (v = c.u16(), ++fields); }
  bool s16(std::int16_t& v) {
    std::uint16_t u = 0;
    return u16(u) && (v = static_cast<std::int16_t>(u), true);
  }
};

}  // namespace

Bytes encode_config(const ConfigPacket& c) {
  Bytes b{kConfigPacket};
  ConfigPacket copy = c;
  int fields = 0;
  config_fields(copy, ConfigWriter{b, fields});
  return frame(b);
}

std::optional<ConfigPacket> decode_config(const Packet& p, std::string* error) {
  if (p.id() != kConfigPacket) {
    fail(error, "not a config packet");
    return std::nullopt;
  }
  Cursor c(p.body);
  // Every field starts at 0 or empty: what the packet does not carry is 0.
  ConfigPacket k;
  config_fields(k, ConfigZero{});
  ConfigReader r{c, k.fields, error};
  config_fields(k, r);
  if (r.bad) return std::nullopt;
  // The speed tops (field 5) are what every client needs.
  if (k.fields < 9) {
    fail(error, "config packet ends at byte " + std::to_string(p.body.size()) +
                    " before the speed limits (field " + std::to_string(k.fields + 1) + ")");
    return std::nullopt;
  }
  return k;
}

Bytes encode_simstat(const SimStat& s) {
  Bytes b{kSimStatPacket, 0, 0};  // two empty strings, reserved
  put_u32(b, s.flags);
  put_u16(b, s.sim_interval_ms);
  put_u16(b, s.real_interval_ms);
  put_u16(b, s.last_interval_ms);
  for (std::int32_t v :
       {s.x_mm, s.y_mm, s.z_mm, s.heading_deg, s.latitude, s.longitude, s.altitude_cm,
        s.gps_quality, s.odom_error_x, s.odom_error_y, s.odom_error_heading})
    put_u32(b, static_cast<std::uint32_t>(v));
  return frame(b);
}

std::optional<SimStat> decode_simstat(const Packet& p, std::string* error) {
  if (p.id() != kSimStatPacket) {
    fail(error, "not a SIMSTAT packet");
    return std::nullopt;
  }
  Cursor c(p.body);
  // Two reserved NUL-terminated strings (empty in current simulators).
  if (!c.cstring() || !c.cstring()) {
    fail(error, "SIMSTAT: reserved strings at byte 1 are not NUL-terminated");
    return std::nullopt;
  }
  if (!c.has(4 + 6 + 16)) {
    fail(error, "SIMSTAT of " + std::to_string(p.body.size()) + " bytes ends at byte " +
                    std::to_string(p.body.size()) + " before the true heading (byte " +
                    std::to_string(c.at() + 22) + ")");
    return std::nullopt;
  }
  SimStat s;
  s.flags = c.u32();
  s.sim_interval_ms = c.u16();
  s.real_interval_ms = c.u16();
  s.last_interval_ms = c.u16();
  auto i32 = [&] { return static_cast<std::int32_t>(c.u32()); };
  s.x_mm = i32();
  s.y_mm = i32();
  s.z_mm = i32();
  s.heading_deg = i32();
  for (std::int32_t* v : {&s.latitude, &s.longitude, &s.altitude_cm, &s.gps_quality,
                          &s.odom_error_x, &s.odom_error_y, &s.odom_error_heading}) {
    if (!c.has(4)) break;
    *v = i32();
  }
  return s;
}

Bytes encode_sync2_reply(const Identity& id) {
  Bytes b{2};
  put_string(b, id.name);
  put_string(b, id.robot_class);
  put_string(b, id.subclass);
  return frame(b);
}

std::optional<Identity> decode_sync2_reply(const Packet& p) {
  if (p.id() != 2) return std::nullopt;
  Cursor c(p.body);
  Identity id;
  auto a = c.cstring(), b = a ? c.cstring() : std::nullopt, d = b ? c.cstring() : std::nullopt;
  if (a) id.name = *a;
  if (b) id.robot_class = *b;
  if (d) id.subclass = *d;
  return id;  // some robots send fewer strings; what is missing stays empty
}

int host_baud_code(int baud) {
  switch (baud) {
    case 9600:
      return 0;
    case 19200:
      return 1;
    case 38400:
      return 2;
    case 57600:
      return 3;
    case 115200:
      return 4;
  }
  return -1;
}

long Unwrapper::update(std::uint16_t raw) {
  const int v = raw & 0x7FFF;
  if (!started_) {
    started_ = true;
    last_ = v;
    total_ = v;
    return total_;
  }
  int d = v - last_;
  if (d > 0x1000) d -= 0x8000;
  if (d < -0x1000) d += 0x8000;
  last_ = v;
  total_ += d;
  return total_;
}

}  // namespace sectornav::robot::arcos
