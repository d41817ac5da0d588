// The ARCOS client against the simulator's ARCOS server over loopback TCP and
// a pseudo-terminal: the Robot conformance suite, the same motion as the
// in-process simulator, and fault injection (corruption, a cut link, a
// silent or babbling peer, a watchdog, an interrupt). These run in real time.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <set>

#include "arcos_harness.hpp"
#include "robot_conformance.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/core/stats.hpp"

namespace sectornav {
namespace {

using robot::ArcosDef;
using robot::ArcosRobot;
using robot::RobotError;
using testing::FaultyProxy;
using testing::ServedSim;

double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

ArcosDef quick_def() {
  ArcosDef d;
  d.initial_pose = testing::open_room().robot.start;
  d.sonar_cycle_s = 0.15;
  return d;
}

using robot::testing::RobotConformance;
INSTANTIATE_TEST_SUITE_P(
    Arcos, RobotConformance,
    ::testing::Values(
        robot::testing::BackendFactory{"tcp",
                                       [] {
                                         return std::unique_ptr<robot::Robot>(
                                             new testing::ServedArcosRobot(ServedSim::Link::Tcp));
                                       }},
        robot::testing::BackendFactory{"pty",
                                       [] {
                                         return std::unique_ptr<robot::Robot>(
                                             new testing::ServedArcosRobot(ServedSim::Link::Pty));
                                       }}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace

namespace {

TEST(ArcosLink, HandshakeReportsAnAmigoBotAndItsConfig) {
  ServedSim sim;
  ArcosRobot r(robot::parse_endpoint(sim.endpoint()), quick_def());
  EXPECT_EQ(r.identity().name, "sectornav");
  EXPECT_EQ(r.identity().robot_class, "Pioneer");
  EXPECT_EQ(r.identity().subclass, "amigo");
  EXPECT_EQ(r.subtype(), robot::AmigoSubtype::Amigo);
  EXPECT_EQ(r.config().watchdog_ms, 2000);
  EXPECT_EQ(r.description().sonars.size(), 8u);
  // Sonar readings arrive with valid indices and ranges in metres.
  r.wait_until(r.now() + 1.0);
  const auto readings = r.take_sonar();
  EXPECT_GE(readings.size(), 5u);
  int echoes = 0;
  for (const auto& s : readings) {
    if (s.range_m) {
      ++echoes;
      EXPECT_GT(*s.range_m, 0.1);
      EXPECT_LT(*s.range_m, 3.0);
    }
  }
  EXPECT_GT(echoes, 0);
  r.close();
}

TEST(ArcosLink, SubtypeFromTheRobotOrForced) {
  sim::ArcosServerDef def;
  def.subtype = robot::AmigoSubtype::AmigoSh;
  ServedSim sim(ServedSim::Link::Tcp, def);
  {
    ArcosRobot r(robot::parse_endpoint(sim.endpoint()), quick_def());
    EXPECT_EQ(r.subtype(), robot::AmigoSubtype::AmigoSh);
    EXPECT_EQ(r.description().name, "amigo-sh");
    // amigo-sh counts 1 mm per unit: a drive of 0.4 m reads as 0.4 m.
    const auto m = robot::drive_straight(r, 0.4);
    ASSERT_TRUE(m.ok());
    EXPECT_NEAR(m.end.pose.x_m - 2.5, 0.4, 0.01);
  }
  ArcosDef forced = quick_def();
  forced.subtype = robot::AmigoSubtype::Amigo;  // wrong on purpose: distances scale by 0.5083
  ArcosRobot r(robot::parse_endpoint(sim.endpoint()), forced);
  EXPECT_EQ(r.subtype(), robot::AmigoSubtype::Amigo);
  const auto m = robot::drive_straight(r, 0.4);
  ASSERT_TRUE(m.ok());
  const double true_m = sim.robot().odometry().pose.x_m;  // server-side odometry, metres
  EXPECT_GT(true_m, 2.9 + 0.3);  // it drove 0.4 / 0.5083 m by its own odometry
}

// The same motion through ARCOS and in process gives the same odometry,
// within what real-time control allows.
TEST(ArcosLink, SameMotionSameOdometryAsInProcess) {
  ServedSim served;
  ArcosRobot remote(robot::parse_endpoint(served.endpoint()), quick_def());
  sim::SimRobot local(sim_robot_def(testing::open_room()));
  for (robot::Robot* r :
       {static_cast<robot::Robot*>(&remote), static_cast<robot::Robot*>(&local)}) {
    ASSERT_TRUE(robot::drive_straight(*r, 0.6).ok());
    ASSERT_TRUE(robot::turn_by(*r, std::numbers::pi / 2).ok());
    ASSERT_TRUE(robot::drive_straight(*r, 0.3).ok());
  }
  const Pose2 a = remote.odometry().pose, b = local.odometry().pose;
  EXPECT_NEAR(a.x_m, b.x_m, 0.02);
  EXPECT_NEAR(a.y_m, b.y_m, 0.02);
  EXPECT_NEAR(wrap_angle(a.heading_rad - b.heading_rad), 0.0, 0.02);
}

TEST(ArcosFaults, CorruptedAndDroppedBytesAreCountedAndSurvived) {
  ServedSim sim;
  FaultyProxy proxy(sim.endpoint(), {});
  ArcosRobot r(robot::parse_endpoint(proxy.endpoint()), quick_def());
  proxy.set_faults({0.002, 0.002, 0.0, 1e300});
  const auto m = robot::drive_straight(r, 0.5);
  EXPECT_TRUE(m.ok()) << m.describe();
  const auto s = r.stats();
  EXPECT_GT(s.reader.bad_checksum + s.reader.bad_length + s.bad_sips, 0);
  EXPECT_GT(s.sips, 15);
}

TEST(ArcosFaults, CutLinkStopsTheRobotAndReportsWithinTheTimeout) {
  ServedSim sim;
  FaultyProxy proxy(sim.endpoint(), {});
  ArcosDef def = quick_def();
  def.link_timeout_s = 1.0;
  ArcosRobot r(robot::parse_endpoint(proxy.endpoint()), def);
  r.command_velocity(0.2, 0.0);
  r.wait_until(r.now() + 0.5);
  proxy.set_faults({0, 0, 0, 0.0});  // cut now
  const double t0 = wall_s();
  EXPECT_THROW(
      {
        while (wall_s() - t0 < 10.0) r.wait_until(r.now() + 0.1);
      },
      RobotError);
  EXPECT_LT(wall_s() - t0, def.link_timeout_s + 1.5);
  // The server saw the link go and stopped its robot.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const auto o = sim.robot().odometry();
  EXPECT_LT(std::abs(o.left_mps) + std::abs(o.right_mps), 0.01);
}

TEST(ArcosFaults, ReconnectsWithBackOffAfterACut) {
  ServedSim sim;
  FaultyProxy proxy(sim.endpoint(), {});
  ArcosDef def = quick_def();
  def.link_timeout_s = 1.0;
  def.reconnect_attempts = 3;
  def.reconnect_backoff_s = 0.2;
  ArcosRobot r(robot::parse_endpoint(proxy.endpoint()), def);
  const double x0 = r.odometry().pose.x_m;
  proxy.set_faults({0, 0, 0, 0.0});  // cut the current connection...
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  proxy.set_faults({});  // ...and let the next one through
  r.wait_until(r.now() + 2.0);
  EXPECT_EQ(r.stats().reconnects, 1);
  const auto m = robot::drive_straight(r, 0.3);
  ASSERT_TRUE(m.ok()) << m.describe();
  EXPECT_NEAR(m.end.pose.x_m - x0, 0.3, 0.01);  // odometry continued across the reconnection
}

TEST(ArcosFaults, SilentPeerFailsTheHandshakeInBoundedTime) {
  robot::TcpListener quiet("127.0.0.1", 0);
  std::atomic<bool> stop{false};
  std::thread t([&] {
    auto c = quiet.accept(5.0);
    std::uint8_t buf[64];
    while (c && !stop) {
      try {
        c->read(buf, 0.05);  // read and say nothing
      } catch (const std::exception&) {
        break;
      }
    }
  });
  ArcosDef def = quick_def();
  def.sync_tries = 3;
  def.sync_timeout_s = 0.3;
  const double t0 = wall_s();
  try {
    ArcosRobot r(robot::parse_endpoint("tcp:127.0.0.1:" + std::to_string(quiet.port())), def);
    ADD_FAILURE() << "connected to a silent peer";
  } catch (const RobotError& e) {
    EXPECT_NE(std::string(e.what()).find("no ARCOS handshake after 3 tries"), std::string::npos)
        << e.what();
  }
  EXPECT_LT(wall_s() - t0, 3 * 0.3 + 2.0);
  stop = true;
  t.join();
}

TEST(ArcosFaults, BabblingPeerNeitherCrashesNorHangs) {
  robot::TcpListener noisy("127.0.0.1", 0);
  std::atomic<bool> stop{false};
  std::thread t([&] {
    auto c = noisy.accept(5.0);
    std::mt19937 rng(9);
    std::vector<std::uint8_t> junk(97);
    while (c && !stop) {
      for (auto& b : junk) b = static_cast<std::uint8_t>(rng() % 3 == 0 ? 0xFA : rng());
      try {
        c->write(junk, 0.5);
      } catch (const std::exception&) {
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  ArcosDef def = quick_def();
  def.sync_tries = 3;
  def.sync_timeout_s = 0.3;
  const double t0 = wall_s();
  EXPECT_THROW(
      ArcosRobot(robot::parse_endpoint("tcp:127.0.0.1:" + std::to_string(noisy.port())), def),
      RobotError);
  EXPECT_LT(wall_s() - t0, 3 * 0.3 + 2.0);
  stop = true;
  t.join();
}

TEST(ArcosFaults, ServerWatchdogStopsASilentClientsRobot) {
  sim::ArcosServerDef def;
  def.watchdog_s = 0.5;
  ServedSim sim(ServedSim::Link::Tcp, def);
  // A raw client: handshake, OPEN, ENABLE, VEL, then silence.
  auto link = robot::connect_tcp("127.0.0.1", std::stoi(sim.endpoint().substr(14)), 1.0);
  using namespace robot::arcos;
  PacketReader reader;
  std::uint8_t buf[512];
  auto expect_reply = [&](std::uint8_t id) {
    const double t0 = wall_s();
    while (wall_s() - t0 < 2.0) {
      reader.feed(std::span<const std::uint8_t>(buf, link->read(buf, 0.05)));
      while (auto p = reader.next())
        if (p->id() == id) return true;
    }
    return false;
  };
  for (int k = 0; k < 3; ++k) {
    link->write(sync(k), 1.0);
    ASSERT_TRUE(expect_reply(static_cast<std::uint8_t>(k)));
  }
  link->write(command(Command::Open), 1.0);
  link->write(command(Command::Enable, 1), 1.0);
  link->write(command(Command::Vel, 300), 1.0);
  // Moving first, then stopped by the watchdog about 0.5 s after the last command.
  bool moved = false, stopped = false;
  const double t0 = wall_s();
  while (wall_s() - t0 < 3.0 && !stopped) {
    reader.feed(std::span<const std::uint8_t>(buf, link->read(buf, 0.05)));
    while (auto p = reader.next()) {
      if (auto s = decode_sip(*p)) {
        if (s->left_vel > 100) moved = true;
        if (moved && s->left_vel == 0 && wall_s() - t0 > 0.5) stopped = true;
      }
    }
  }
  EXPECT_TRUE(moved);
  EXPECT_TRUE(stopped);
  EXPECT_GT(wall_s() - t0, 0.5);
}

// A client that stopped without CLOSE (the line still attached) leaves the
// robot open: it streams SIPs and takes SYNC0 for a PULSE. The next client's
// handshake fails until it sends CLOSE (from its fourth attempt), then
// succeeds.
TEST(ArcosFaults, RecoversARobotLeftOpen) {
  ServedSim sim(ServedSim::Link::Pty);
  auto stale = robot::open_serial(sim.endpoint().substr(7), 9600);
  using namespace robot::arcos;
  for (int k = 0; k < 3; ++k) {
    stale->write(sync(k), 1.0);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  stale->write(command(Command::Open), 1.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::uint8_t drain[4096];
  while (stale->read(drain, 0.05) > 0) {
  }
  ArcosDef def = quick_def();
  def.sync_timeout_s = 0.3;
  ArcosRobot r(robot::parse_endpoint(sim.endpoint()), def);
  EXPECT_EQ(r.identity().subclass, "amigo");
  EXPECT_GE(r.stats().sync_attempts, 4);  // it took the CLOSE to get through
  EXPECT_TRUE(robot::drive_straight(r, 0.2).ok());
}

// Idle but connected: the backend's keep-alive holds off the server's
// watchdog, so a commanded motion goes on.
TEST(ArcosFaults, KeepAliveHoldsOffTheWatchdog) {
  sim::ArcosServerDef sd;
  sd.watchdog_s = 0.8;
  ServedSim sim(ServedSim::Link::Tcp, sd);
  ArcosRobot r(robot::parse_endpoint(sim.endpoint()), quick_def());
  r.command_velocity(0.0, 0.3);
  r.wait_until(r.now() + 3.0);  // no new command from the caller for 3 s
  const auto o = r.odometry();
  EXPECT_NEAR((o.right_mps - o.left_mps) / r.description().wheel_base_m, 0.3, 0.03);
}

// Over a serial line (here a pseudo-terminal) the backend switches to a
// faster rate with HOSTBAUD after CONFIG and keeps talking.
// A pseudo-terminal ignores the rate, so the test reads what the server set
// its side of the line to after HOSTBAUD: 9600 at the handshake, then 115200.
TEST(ArcosLink, SwitchesTheSerialRateWithHostBaud) {
  ServedSim sim(ServedSim::Link::Pty);
  EXPECT_EQ(sim.pty_speed(), static_cast<speed_t>(B9600));
  ArcosRobot r(robot::parse_endpoint(sim.endpoint() + ":115200"), quick_def());
  EXPECT_TRUE(robot::drive_straight(r, 0.2).ok());
  EXPECT_GT(r.stats().sips, 5);
  EXPECT_EQ(sim.pty_speed(), static_cast<speed_t>(B115200));
}

TEST(ArcosFaults, InterruptStopsAndClosesTheRobot) {
  ServedSim sim;
  std::atomic<bool> interrupt{false};
  ArcosDef def = quick_def();
  def.interrupt = &interrupt;
  {
    ArcosRobot r(robot::parse_endpoint(sim.endpoint()), def);
    r.command_velocity(0.3, 0.0);
    r.wait_until(r.now() + 0.5);
    interrupt = true;
    EXPECT_THROW(r.wait_until(r.now() + 1.0), RobotError);
    EXPECT_THROW(r.odometry(), RobotError);  // closed for good
  }
  const double t0 = wall_s();
  while (wall_s() - t0 < 2.0 && sim.last_reason().empty())
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(sim.last_reason(), "client closed the robot");
  const auto o = sim.robot().odometry();
  EXPECT_LT(std::abs(o.left_mps) + std::abs(o.right_mps), 1e-3);
}

}  // namespace

namespace {

// A robot at the end of a real line: 100 ms SIPs, commands acting 100 +- 50 ms
// after they arrive, 3 % of the packets lost each way and 1 % corrupted.
sim::ArcosServerDef realistic_timing() {
  sim::ArcosServerDef d;
  d.sip_period_s = 0.1;
  d.faults.latency_s = 0.1;
  d.faults.jitter_s = 0.05;
  d.faults.drop = 0.03;
  d.faults.corrupt = 0.01;
  d.faults.seed = 7;
  return d;
}

// Three 60-stop scans in a row against the realistic-timing server: each
// completes, and the bearing of every kept reading agrees with the truth
// that the server reports in SIMSTAT. SIMSTAT gives whole degrees, so a
// bearing can be up to 0.5 deg from it when exact; the bound is 0.5 deg of
// our own error on top of that, and the median must stay below 0.5 deg.
// The first two scans overlap each turn's latency with the listening (a
// lost SIP costs its stop's readings: a few stops of 60 at 3 % loss), the
// third hears every stop.
TEST(ArcosRealTiming, ThreeStepScansCompleteWithTheTrueBearings) {
  ServedSim sim(ServedSim::Link::Tcp, realistic_timing());
  ArcosDef def;
  def.initial_pose = testing::open_room().robot.start;  // odometry in the map's frame
  auto client = std::make_unique<ArcosRobot>(robot::parse_endpoint(sim.endpoint()), def);
  ArcosRobot& r = *client;
  ASSERT_TRUE(r.is_simulator());
  for (int i = 0; i < 40 && !r.ground_truth(); ++i) r.wait_until(r.now() + 0.05);
  constexpr double kDeg = std::numbers::pi / 180.0;
  std::vector<double> errors;
  for (int k = 0; k < 3; ++k) {
    // The true heading at each stop: the robot stands still from the end of
    // one turn to the start of the next, so SIMSTAT then is its pose there.
    std::vector<std::pair<double, double>> stops;  // (odometry, true heading)
    auto record = [&] {
      // A SIMSTAT newer than the stop (the one before may have been lost).
      const long n = r.stats().simstats;
      for (int i = 0; i < 50 && r.stats().simstats <= n; ++i) r.wait_until(r.now() + 0.02);
      const auto t = r.ground_truth();
      ASSERT_TRUE(t);
      stops.emplace_back(r.odometry().pose.heading_rad, t->heading_rad);
    };
    record();
    robot::ScanDef sd;
    sd.steps = 60;
    sd.hear_every_stop = k == 2;
    sd.progress = [&](int, int) { record(); };
    const robot::Scan s = robot::scan(r, sd);
    ASSERT_TRUE(s.complete) << "scan " << k + 1 << ": " << s.problem;
    ASSERT_EQ(stops.size(), 61u);
    std::set<std::size_t> heard;
    for (const robot::ScanReading& x : s.readings) {
      // The stop whose odometry heading the reading's is nearest.
      std::size_t j = 0;
      for (std::size_t i = 1; i < stops.size(); ++i)
        if (std::abs(wrap_angle(x.reading.odometry.heading_rad - stops[i].first)) <
            std::abs(wrap_angle(x.reading.odometry.heading_rad - stops[j].first)))
          j = i;
      heard.insert(j % 60);
      const double e = wrap_angle(x.reading.odometry.heading_rad - stops[j].second);
      errors.push_back(std::abs(e));
      EXPECT_LE(std::abs(e), 1.0 * kDeg) << "scan " << k + 1 << ", stop " << j;
    }
    if (sd.hear_every_stop) {
      EXPECT_EQ(heard.size(), 60u) << "scan " << k + 1 << ": every stop heard something";
    } else {
      EXPECT_LE(s.stops_unheard, 8) << "scan " << k + 1;
      EXPECT_GE(heard.size() + static_cast<std::size_t>(s.stops_unheard), 60u) << "scan " << k + 1;
    }
  }
  ASSERT_FALSE(errors.empty());
  EXPECT_LE(median(errors), 0.5 * kDeg);
  const robot::ArcosStats st = r.stats();
  EXPECT_GT(st.simstats, 100);
  EXPECT_GT(st.reader.bad_checksum + st.reader.bad_length, 0);  // corruption was met
  client.reset();  // closes the robot and the link: the session ends
  for (int i = 0; i < 100 && sim.sessions() == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const sim::ArcosSessionStats ss = sim.stats();
  EXPECT_GT(ss.dropped_in + ss.dropped_out, 0);  // and lost packets
}

// With latency and jitter but no lost packets, overlapping the turns'
// latency with the listening costs at most one stop's readings: no turn
// starts before its stop's listening SIP, except once if a command acts
// sooner than any before it, after which the learnt latency is no longer
// trusted (the time it saves is measured by bench_arcos).
TEST(ArcosRealTiming, OverlappedStopsLoseNoReadingOnALosslessLink) {
  sim::ArcosServerDef timing = realistic_timing();
  timing.faults.drop = 0.0;
  timing.faults.corrupt = 0.0;
  ServedSim sim(ServedSim::Link::Tcp, timing);
  ArcosDef def;
  def.initial_pose = testing::open_room().robot.start;
  ArcosRobot r(robot::parse_endpoint(sim.endpoint()), def);
  robot::ScanDef sd;
  sd.steps = 60;
  const robot::Scan s = robot::scan(r, sd);
  ASSERT_TRUE(s.complete) << s.problem;
  EXPECT_LE(s.stops_unheard, 1);
  EXPECT_GE(s.readings.size(), 59u * 8u);
}

}  // namespace

namespace {

// A bare ARCOS client written against the fact sheet, packet by packet, as an
// ARIA program talks to the robot: what serve-arcos answers.
class RawClient {
 public:
  explicit RawClient(const std::string& endpoint) {
    const robot::Endpoint e = robot::parse_endpoint(endpoint);
    link_ = robot::connect_tcp(e.host, e.port, 1.0);
  }
  void send(const robot::arcos::Bytes& b) { link_->write(b, 1.0); }
  // Reads for `wait_s`; returns the first packet with `id`, if one came.
  std::optional<robot::arcos::Packet> await(std::uint8_t id, double wait_s = 2.0) {
    const double until = wall_s() + wait_s;
    std::uint8_t buf[512];
    while (true) {
      while (auto p = reader_.next()) {
        note(*p);
        if (p->id() == id) return p;
      }
      if (wall_s() >= until) return std::nullopt;
      reader_.feed(std::span<const std::uint8_t>(buf, link_->read(buf, 0.02)));
    }
  }
  // Reads for `wait_s`, keeping the newest SIP and SIMSTAT.
  void pump(double wait_s) { await(0xFF, wait_s); }
  std::optional<robot::arcos::Sip> sip;
  std::optional<robot::arcos::SimStat> simstat;

 private:
  void note(const robot::arcos::Packet& p) {
    if (auto s = robot::arcos::decode_sip(p)) sip = s;
    if (auto s = robot::arcos::decode_simstat(p)) simstat = s;
  }
  std::unique_ptr<robot::FdTransport> link_;
  robot::arcos::PacketReader reader_;
};

// The server side for an ARIA program: the whole config packet with the
// current maxima, VEL2 with negative wheel speeds as ARIA encodes them, the
// simulator commands, commands it does not support (logged, not fatal), and
// a second client after the first vanished.
TEST(ServeArcos, AnswersWhatAriaProgramsSend) {
  using namespace robot::arcos;
  ServedSim sim;
  for (int session = 0; session < 2; ++session) {
    RawClient c(sim.endpoint());
    for (int k = 0; k < 3; ++k) {
      c.send(sync(k));
      ASSERT_TRUE(c.await(static_cast<std::uint8_t>(k))) << "SYNC" << k;
    }
    c.send(command(Command::Open, 1));  // ARIA sends OPEN with an argument
    c.send(command(Command::Config, 1));
    const auto cfg = c.await(kConfigPacket);
    ASSERT_TRUE(cfg);
    const auto k = decode_config(*cfg);
    ASSERT_TRUE(k);
    EXPECT_EQ(k->fields, 57);  // every field ARIA's reader takes, to the last
    EXPECT_EQ(k->serial, "SIM");
    EXPECT_GT(k->trans_vel_max, 0);  // ARIA adopts these: 0 would stop it driving
    EXPECT_GT(k->rot_vel_max, 0);
    EXPECT_GT(k->trans_accel, 0);
    EXPECT_GT(k->trans_decel, 0);
    EXPECT_GT(k->rot_accel, 0);
    EXPECT_GT(k->rot_decel, 0);
    EXPECT_EQ(k->sip_cycle, 100);
    c.send(command(Command::Enable, 1));
    c.send(command(Command::IoRequest, 2));     // not simulated: logged
    c.send(command(static_cast<Command>(62)));  // ARIA's BATT_REQUEST
    c.send(command(Command::SimStat, 2));
    // Both wheels backwards at 5 x 20 mm/s, sent as ARIA does: one negative
    // argument, (short)(0xFB << 8) + 0xFB.
    c.send(frame(Bytes{32, kArgNegative, 0x05, 0x04}));  // -(0x0405) = 0xFBFB
    c.pump(1.0);
    ASSERT_TRUE(c.sip);
    EXPECT_LT(c.sip->left_vel, -100);  // counts of 0.6154 mm/s: about -100 mm/s
    EXPECT_LT(c.sip->right_vel, -100);
    EXPECT_NEAR(c.sip->left_vel, c.sip->right_vel, 10);
    ASSERT_TRUE(c.simstat);
    c.send(command(Command::Stop));
    c.pump(0.5);
    // SIM_SET_POSE moves the robot in the world, odometry unchanged.
    const std::uint16_t x_before = c.sip->x;
    c.send(sim_set_pose(4000, 5000, 90));
    c.pump(0.5);
    EXPECT_EQ(c.simstat->x_mm, 4000);
    EXPECT_EQ(c.simstat->y_mm, 5000);
    EXPECT_EQ(c.simstat->heading_deg, 90);
    EXPECT_NEAR(c.sip->x, x_before, 2);
    // SIM_RESET: back to the start, odometry 0, 0, 0.
    c.send(command(Command::SimReset));
    c.pump(0.5);
    const Pose2 home = testing::open_room().robot.start;
    EXPECT_NEAR(c.simstat->x_mm, home.x_m * 1000, 2);
    EXPECT_NEAR(c.simstat->y_mm, home.y_m * 1000, 2);
    EXPECT_EQ(c.sip->x, 0);
    EXPECT_EQ(c.sip->y, 0);
    // The client vanishes without closing: the next one is served.
  }
  for (int i = 0; i < 100 && sim.sessions() < 2; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(sim.sessions(), 2);
  EXPECT_GE(sim.stats().unsupported, 2);
  EXPECT_EQ(sim.stats().bad_commands, 0);
}

}  // namespace

}  // namespace sectornav
