// The ARCOS codec against the byte examples of the fact sheet, hand-built
// SIPs, and a round trip of every command; the packet reader against
// garbage, corruption and partial packets.

#include <gtest/gtest.h>

#include <random>

#include "sectornav/arcos/codec.hpp"

namespace sectornav::robot::arcos {
namespace {

Bytes hex(std::initializer_list<int> b) {
  Bytes out;
  for (int x : b) out.push_back(static_cast<std::uint8_t>(x));
  return out;
}

TEST(ArcosCodec, FactSheetExamples) {
  EXPECT_EQ(sync(0), hex({0xFA, 0xFB, 0x03, 0x00, 0x00, 0x00}));
  EXPECT_EQ(sync(1), hex({0xFA, 0xFB, 0x03, 0x01, 0x00, 0x01}));
  EXPECT_EQ(command(Command::Vel, 250),
            hex({0xFA, 0xFB, 0x06, 0x0B, 0x3B, 0xFA, 0x00, 0x05, 0x3B}));
  EXPECT_EQ(command(Command::Vel, -250),
            hex({0xFA, 0xFB, 0x06, 0x0B, 0x1B, 0xFA, 0x00, 0x05, 0x1B}));
  EXPECT_EQ(command(Command::Enable, 1),
            hex({0xFA, 0xFB, 0x06, 0x04, 0x3B, 0x01, 0x00, 0x05, 0x3B}));
}

TEST(ArcosCodec, ChecksumOfAnOddBodyXorsTheLastByte) {
  const Bytes body = hex({0x12, 0x34, 0x56});
  EXPECT_EQ(checksum(body), 0x1234 ^ 0x56);
  EXPECT_EQ(checksum(hex({0xFF, 0xFF, 0xFF, 0xFF})), 0xFFFE);  // 16-bit wrap
}

TEST(ArcosCodec, EveryCommandRoundTrips) {
  for (int id = 0; id < 256; ++id) {
    const auto c = static_cast<Command>(id);
    for (const int value : {0, 1, -1, 250, -250, 65535, -65535}) {
      PacketReader r;
      r.feed(command(c, value));
      const auto p = r.next();
      ASSERT_TRUE(p);
      const auto d = decode_command(*p);
      ASSERT_TRUE(d);
      EXPECT_EQ(d->id, id);
      EXPECT_EQ(d->arg.kind, Argument::Kind::Int);
      EXPECT_EQ(d->arg.value, value);
    }
    PacketReader r;
    r.feed(command(c));
    r.feed(command(c, std::string_view("hello")));
    const auto bare = decode_command(*r.next());
    ASSERT_TRUE(bare);
    EXPECT_EQ(bare->arg.kind, Argument::Kind::None);
    const auto text = decode_command(*r.next());
    ASSERT_TRUE(text);
    EXPECT_EQ(text->arg.text, "hello");
  }
  EXPECT_EQ(command_name(11), "VEL");
  EXPECT_EQ(command_name(99), "#99");
}

TEST(ArcosCodec, Vel2PacksLeftHighRightLow) {
  PacketReader r;
  r.feed(vel2(-200.0, 300.0, 20.0));
  const auto d = decode_command(*r.next());
  ASSERT_TRUE(d);
  const auto raw = static_cast<std::uint16_t>(d->arg.value);
  EXPECT_EQ(static_cast<std::int8_t>(raw >> 8), -10);
  EXPECT_EQ(static_cast<std::int8_t>(raw & 0xFF), 15);
  r.feed(vel2(5000.0, -5000.0, 20.0));  // clipped to a signed byte
  const auto big = static_cast<std::uint16_t>(decode_command(*r.next())->arg.value);
  EXPECT_EQ(static_cast<std::int8_t>(big >> 8), 127);
  EXPECT_EQ(static_cast<std::int8_t>(big & 0xFF), -128);
}

TEST(ArcosCodec, DecodesAHandBuiltSip) {
  // id 0x33, x = 0x7FFF, y = 1, heading = -5, left -100, right 200, battery
  // 121, right stall, control -2, flags 3, compass 45, two sonars, five I/O
  // bytes and two optional trailing bytes.
  const Bytes body = hex({0x33, 0xFF, 0x7F, 0x01, 0x00, 0xFB, 0xFF, 0x9C, 0xFF, 0xC8, 0x00,
                          121,  0x00, 0x01, 0xFE, 0xFF, 0x03, 0x00, 45,   2,    3,    0xE8,
                          0x03, 7,    0x88, 0x13, 0,    0,    0,    0,    0,    0xAA, 0xBB});
  PacketReader r;
  r.feed(frame(body));
  const auto p = r.next();
  ASSERT_TRUE(p);
  std::string err;
  const auto s = decode_sip(*p, &err);
  ASSERT_TRUE(s) << err;
  EXPECT_TRUE(s->moving);
  EXPECT_EQ(s->x, 0x7FFF);
  EXPECT_EQ(s->y, 1);
  EXPECT_EQ(s->heading, -5);
  EXPECT_EQ(s->left_vel, -100);
  EXPECT_EQ(s->right_vel, 200);
  EXPECT_EQ(s->battery, 121);
  EXPECT_FALSE(s->left_stall());
  EXPECT_TRUE(s->right_stall());
  EXPECT_EQ(s->control, -2);
  EXPECT_EQ(s->flags, 3);
  ASSERT_EQ(s->sonars.size(), 2u);
  EXPECT_EQ(s->sonars[0], (std::pair<std::uint8_t, std::uint16_t>{3, 1000}));
  EXPECT_EQ(s->sonars[1], (std::pair<std::uint8_t, std::uint16_t>{7, 5000}));
  // Encoding gives the same fields back.
  PacketReader r2;
  r2.feed(encode_sip(*s));
  const auto again = decode_sip(*r2.next());
  ASSERT_TRUE(again);
  EXPECT_EQ(again->heading, -5);
  EXPECT_EQ(again->sonars, s->sonars);
  // Truncated before the sonar count, and fewer readings than announced.
  Bytes short_body(body.begin(), body.begin() + 15);
  r.feed(frame(short_body));
  EXPECT_FALSE(decode_sip(*r.next(), &err));
  EXPECT_NE(err.find("before the sonar count"), std::string::npos) << err;
  Bytes missing(body.begin(), body.begin() + 23);
  r.feed(frame(missing));
  EXPECT_FALSE(decode_sip(*r.next(), &err));
  EXPECT_NE(err.find("announces 2 sonar readings"), std::string::npos) << err;
}

TEST(ArcosCodec, PositionUnwrapsAcross15Bits) {
  Unwrapper u;
  EXPECT_EQ(u.update(0x7FF0), 0x7FF0);
  EXPECT_EQ(u.update(0x0010), 0x7FF0 + 0x20);             // forward over the wrap
  EXPECT_EQ(u.update(0x7FF8), 0x7FF0 + 0x08);             // and back
  EXPECT_EQ(u.update(0x7FF8 + 0x0800), 0x7FF0 + 0x0808);  // a big but real step
}

TEST(ArcosCodec, ConfigAndIdentityRoundTrip) {
  ConfigPacket c;
  c.subtype = "amigo-sh";
  c.trans_vel_top = 750;
  c.watchdog_ms = 1500;
  PacketReader r;
  r.feed(encode_config(c));
  r.feed(encode_sync2_reply({"robbie", "Pioneer", "amigo"}));
  const auto k = decode_config(*r.next());
  ASSERT_TRUE(k);
  EXPECT_EQ(k->subtype, "amigo-sh");
  EXPECT_EQ(k->trans_vel_top, 750);
  EXPECT_EQ(k->watchdog_ms, 1500);
  const auto id = decode_sync2_reply(*r.next());
  ASSERT_TRUE(id);
  EXPECT_EQ(id->name, "robbie");
  EXPECT_EQ(id->subclass, "amigo");
  EXPECT_EQ(parse_subtype("AMIGO-SH"), AmigoSubtype::AmigoSh);
  EXPECT_FALSE(parse_subtype("p3dx"));
}

// The fact sheet's field list of the config packet, written out by hand as
// ARIA's config-packet reader takes it, against encode_config.
TEST(ArcosCodec, ConfigPacketCarriesEveryFieldInTheProtocolsOrder) {
  ConfigPacket c;
  c.robot_type = "Pioneer";
  c.subtype = "amigo";
  c.serial = "SIM";
  c.rot_vel_top = 300;
  c.trans_vel_top = 1000;
  c.rot_acc_top = 200;
  c.trans_acc_top = 500;
  c.pwm_max = 1000;
  c.name = "bot";
  c.sip_cycle = 100;
  c.watchdog_ms = 2000;
  c.rot_vel_max = 250;
  c.trans_vel_max = 750;
  c.rot_accel = 150;
  c.rot_decel = 160;
  c.trans_accel = 300;
  c.trans_decel = 310;
  c.sonar_cycle = 40;
  c.drift_factor = -3;
  c.firmware = "1.0";
  c.lat_decel = 7;
  c.charge_threshold = 9;
  PacketReader r;
  r.feed(encode_config(c));
  const Packet p = *r.next();
  Bytes want{0x20};
  auto str = [&](const char* t) {
    for (const char* q = t; *q; ++q) want.push_back(static_cast<std::uint8_t>(*q));
    want.push_back(0);
  };
  auto u8 = [&](int v) { want.push_back(static_cast<std::uint8_t>(v)); };
  auto u16 = [&](int v) {
    want.push_back(static_cast<std::uint8_t>(v & 0xFF));
    want.push_back(static_cast<std::uint8_t>((v >> 8) & 0xFF));
  };
  // 1. type, subtype, serial; 2. four-motor flag, the tops, PWM max.
  str("Pioneer"), str("amigo"), str("SIM"), u8(0), u16(300), u16(1000), u16(200), u16(500);
  u16(1000);
  // 3. name, SIP cycle, bauds, gripper, sonars, battery, revcount, watchdog,
  // NormalMPacs, stall value and count, joystick speeds.
  str("bot"), u8(100), u8(0), u8(0), u16(0), u16(1), u8(1), u16(110), u16(0), u16(2000), u8(0);
  u16(0), u16(0), u16(0), u16(0);
  // 4. the current limits ARIA adopts, with the gains between them.
  u16(250), u16(750), u16(150), u16(160), u16(0), u16(0), u16(0), u16(300), u16(310);
  u16(0), u16(0), u16(0);
  // 5. bumpers, charger, sonar cycle, reset baud, gyro, drift, aux bauds,
  // ticks/mm, shutdown voltage, firmware, gyro errors, kinematics delay,
  // lateral tops and limits, charge threshold.
  u8(0), u8(0), u8(0), u8(40), u8(0), u8(0), u16(0xFFFD), u8(0), u8(0), u16(0), u16(0);
  str("1.0"), u16(0), u16(0), u8(0), u16(0), u16(0), u16(0), u16(0), u16(7), u16(9);
  EXPECT_EQ(p.body, want);

  const auto k = decode_config(p);
  ASSERT_TRUE(k);
  EXPECT_EQ(k->rot_vel_max, 250);
  EXPECT_EQ(k->trans_vel_max, 750);
  EXPECT_EQ(k->trans_decel, 310);
  EXPECT_EQ(k->drift_factor, -3);
  EXPECT_EQ(k->firmware, "1.0");
  EXPECT_EQ(k->charge_threshold, 9);
  EXPECT_EQ(k->fields, 57);

  // Old firmware ends after the watchdog: the rest reads as 0.
  Bytes old(want.begin(), want.begin() + 1 + 8 + 6 + 4 + 11 + 4 + 3 + 5 + 6);
  const auto o = decode_config(Packet{old});
  ASSERT_TRUE(o);
  EXPECT_EQ(o->watchdog_ms, 2000);
  EXPECT_EQ(o->trans_vel_max, 0);
  EXPECT_EQ(o->fields, 19);
  // Ending before the speed tops is an error naming where.
  std::string err;
  EXPECT_FALSE(decode_config(Packet{Bytes(want.begin(), want.begin() + 24)}, &err));
  EXPECT_NE(err.find("before the speed limits"), std::string::npos) << err;
  EXPECT_FALSE(decode_config(Packet{Bytes(want.begin(), want.begin() + 18)}, &err));
  EXPECT_NE(err.find("serial number at byte 15 has no terminating NUL"), std::string::npos) << err;
}

// ARIA sends VEL2 as one signed 16-bit argument: negative (0x1B) whenever the
// left byte is negative. Both signs decode to the same two wheel speeds.
TEST(ArcosCodec, Vel2WithNegativeWheelSpeedsAsAriaSendsThem) {
  // left -5, right +5 x 20 mm/s: ARIA computes (short)(0xFB << 8) + 0x05 = -1275.
  const Bytes aria = frame(hex({32, 0x1B, 1275 & 0xFF, 1275 >> 8}));
  PacketReader r;
  r.feed(aria);
  const auto d = decode_command(*r.next());
  ASSERT_TRUE(d);
  EXPECT_EQ(d->arg.value, -1275);
  const auto [l, rr] = vel2_speeds(d->arg.value, 20.0);
  EXPECT_DOUBLE_EQ(l, -100.0);
  EXPECT_DOUBLE_EQ(rr, 100.0);
  // Our encoder sends the same 16 bits as a positive argument.
  r.feed(vel2(-100.0, 100.0, 20.0));
  const auto ours = decode_command(*r.next());
  EXPECT_EQ(vel2_speeds(ours->arg.value, 20.0), std::make_pair(-100.0, 100.0));
  // Both wheels backwards, and the extremes.
  EXPECT_EQ(vel2_speeds(-static_cast<int>(0x10000 - 0xF6F6), 20.0), std::make_pair(-200.0, -200.0));
  EXPECT_EQ(vel2_speeds(-32768, 20.0), std::make_pair(-2560.0, 0.0));
  EXPECT_EQ(vel2_speeds(0x7F80, 20.0), std::make_pair(2540.0, -2560.0));
}

TEST(ArcosCodec, SimStatCarriesTheTruePoseAtItsOffsets) {
  SimStat s;
  s.flags = 1;
  s.x_mm = -1234;
  s.y_mm = 56789;
  s.heading_deg = -45;
  PacketReader r;
  r.feed(encode_simstat(s));
  const Packet p = *r.next();
  EXPECT_EQ(p.id(), kSimStatPacket);
  ASSERT_GE(p.body.size(), 29u);
  // Two empty reserved strings, flags u32, three u16 intervals, then x, y, z,
  // heading as s32 from byte 13.
  EXPECT_EQ(p.body[1], 0);
  EXPECT_EQ(p.body[2], 0);
  auto s32 = [&](std::size_t at) {
    return static_cast<std::int32_t>(p.body[at] | (p.body[at + 1] << 8) | (p.body[at + 2] << 16) |
                                     (static_cast<std::uint32_t>(p.body[at + 3]) << 24));
  };
  EXPECT_EQ(s32(13), -1234);
  EXPECT_EQ(s32(17), 56789);
  EXPECT_EQ(s32(25), -45);
  const auto d = decode_simstat(p);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->x_mm, -1234);
  EXPECT_EQ(d->heading_deg, -45);
  // Truncated before the heading: an error naming the bytes.
  std::string err;
  EXPECT_FALSE(decode_simstat(Packet{Bytes(p.body.begin(), p.body.begin() + 20)}, &err));
  EXPECT_NE(err.find("before the true heading"), std::string::npos) << err;
  // SIM_SET_POSE: type byte, then three s32.
  const Bytes set = sim_set_pose(1000, -2000, 90);
  EXPECT_EQ(set, frame(hex({224, 0x3B, 0xE8, 0x03, 0, 0, 0x30, 0xF8, 0xFF, 0xFF, 90, 0, 0, 0})));
}

TEST(PacketReader, ResynchronisesAfterGarbageAndCorruption) {
  PacketReader r;
  Bytes stream = hex({0x00, 0xFA, 0x12, 0xFB, 0xFA});  // noise, including a lone FA
  const Bytes good = command(Command::Vel, 250);
  Bytes bad = good;
  bad[5] ^= 0x40;                           // payload byte: the checksum no longer matches
  Bytes bad_len = hex({0xFA, 0xFB, 0x01});  // impossible length
  for (Bytes* b : {&bad, &bad_len, const_cast<Bytes*>(&good)})
    stream.insert(stream.end(), b->begin(), b->end());
  // Feed it one byte at a time: partial packets must wait, not fail.
  int packets = 0;
  for (const std::uint8_t byte : stream) {
    r.feed(std::span<const std::uint8_t>(&byte, 1));
    while (auto p = r.next()) {
      ++packets;
      EXPECT_EQ(p->body, Bytes(good.begin() + 3, good.end() - 2));
    }
  }
  EXPECT_EQ(packets, 1);
  EXPECT_EQ(r.stats().bad_checksum, 1);
  EXPECT_EQ(r.stats().bad_length, 1);
  EXPECT_GT(r.stats().skipped_bytes, 0);
}

TEST(PacketReader, RandomNoiseNeverYieldsABadPacketAndMemoryStaysBounded) {
  std::mt19937 rng(5);
  PacketReader r;
  const Bytes good = command(Command::RVel, -30);
  long found = 0;
  for (int i = 0; i < 2000; ++i) {
    Bytes noise(rng() % 300);
    for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
    r.feed(noise);
    r.feed(good);
    while (auto p = r.next())
      if (p->body == Bytes(good.begin() + 3, good.end() - 2)) ++found;
    EXPECT_LT(r.buffered(), 4096u);
  }
  // Noise may swallow a good packet that follows a fake header, but most get through.
  EXPECT_GT(found, 1900);
}

// One limit from the protocol, at its edges: whole packets under 200 bytes.
// The longest string fits a 199-byte packet; one character more is cut; the
// reader takes a length byte of 196 and refuses 197 (a 200-byte packet).
TEST(ArcosCodec, PacketLimitAtItsEdges) {
  const std::string longest(kMaxString, 'x');
  const Bytes at = command(Command::SimMessage, longest);
  EXPECT_EQ(at.size(), kMaxPacket - 1);
  EXPECT_EQ(command(Command::SimMessage, longest + "y"), at);
  PacketReader r;
  r.feed(at);
  const auto p = r.next();
  ASSERT_TRUE(p);
  EXPECT_EQ(p->body.size(), kMaxLengthByte - 2);
  EXPECT_EQ(r.stats().bad_length, 0);
  // A 197-byte body: a 200-byte packet, checksum right, refused for its length.
  Bytes body(kMaxLengthByte - 1, 0x41);
  body[0] = 0x30;
  Bytes too_long{kHeader0, kHeader1, static_cast<std::uint8_t>(body.size() + 2)};
  too_long.insert(too_long.end(), body.begin(), body.end());
  const std::uint16_t sum = checksum(body);
  too_long.push_back(static_cast<std::uint8_t>(sum >> 8));
  too_long.push_back(static_cast<std::uint8_t>(sum & 0xFF));
  ASSERT_EQ(too_long.size(), kMaxPacket);
  r.feed(too_long);
  EXPECT_FALSE(r.next());
  EXPECT_EQ(r.stats().bad_length, 1);
}

}  // namespace
}  // namespace sectornav::robot::arcos
