// The ARCOS codec against the byte examples of the fact sheet, hand-built
// SIPs, and a round trip of every command; the packet reader against
// garbage, corruption and partial packets.

#include <gtest/gtest.h>

#include <random>

#include "sectornav/robot/arcos.hpp"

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

}  // namespace
}  // namespace sectornav::robot::arcos
