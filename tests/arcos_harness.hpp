#pragma once
// Test harness for the ARCOS backend: an ARCOS server over a SimRobot in a
// thread (TCP on loopback or a pseudo-terminal), a fault-injecting TCP proxy,
// and a Robot that bundles a served ArcosRobot with its server so that the
// conformance suite can run against it.

#include <termios.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <random>
#include <thread>

#include "scenario/scenario.hpp"
#include "sectornav/arcos/arcos_robot.hpp"
#include "sectornav/arcos/transport.hpp"
#include "sectornav/sim/arcos_server.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::testing {

inline Scenario open_room(const std::string& extra = "") {
  return parse_scenario(R"(units: m
map: {boundary: [[0,0],[8,0],[8,8],[0,8]]}
robot: {start: [2.5, 2, 0], goal: [6, 6]}
sonar: {min_range: 0.1, max_range: 3, max_incidence: 15, dropout: 0,
        range_noise: 0, range_noise_fraction: 0}
slip: {slip_noise: 0}
)" + extra,
                        "open_room.yaml");
}

// The simulator served over TCP (loopback, a free port) or a pseudo-terminal,
// session after session, until destroyed.
class ServedSim {
 public:
  enum class Link { Tcp, Pty };
  explicit ServedSim(Link link = Link::Tcp, sim::ArcosServerDef def = {},
                     const Scenario& sc = open_room())
      : robot_(sim_robot_def(sc), robot::amigobot(def.subtype)), server_(robot_, def) {
    if (link == Link::Tcp) {
      listener_ = std::make_unique<robot::TcpListener>("127.0.0.1", 0);
      endpoint_ = "tcp:127.0.0.1:" + std::to_string(listener_->port());
      thread_ = std::thread([this] {
        while (!stop_) {
          auto c = listener_->accept(0.05);
          if (c) run(*c);
        }
      });
    } else {
      pty_ = robot::open_pseudo_terminal();
      endpoint_ = "serial:" + pty_.slave_path;
      thread_ = std::thread([this] {
        while (!stop_) {
          run(*pty_.master);
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
      });
    }
  }
  ~ServedSim() {
    stop_ = true;
    thread_.join();
  }
  const std::string& endpoint() const { return endpoint_; }
  // Read after the server thread is idle (or for coarse checks).
  sim::SimRobot& robot() { return robot_; }
  sim::ArcosSessionStats stats() {
    std::lock_guard<std::mutex> g(m_);
    return last_stats_;
  }
  std::string last_reason() {
    std::lock_guard<std::mutex> g(m_);
    return reason_;
  }
  int sessions() const { return sessions_; }
  // The line speed the server side of a pseudo-terminal is set to (termios).
  speed_t pty_speed() const {
    termios t{};
    if (!pty_.master || tcgetattr(pty_.master->fd(), &t) != 0) return B0;
    return cfgetospeed(&t);
  }

 private:
  void run(robot::Transport& t) {
    const std::string r = server_.serve(t, &stop_);
    std::lock_guard<std::mutex> g(m_);
    reason_ = r;
    last_stats_ = server_.stats();
    ++sessions_;
  }
  sim::SimRobot robot_;
  sim::ArcosServer server_;
  std::unique_ptr<robot::TcpListener> listener_;
  robot::PseudoTerminal pty_;
  std::string endpoint_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex m_;
  std::string reason_;
  sim::ArcosSessionStats last_stats_;
  std::atomic<int> sessions_{0};
};

// An ArcosRobot connected to its own served simulator.
class ServedArcosRobot final : public robot::Robot {
 public:
  explicit ServedArcosRobot(ServedSim::Link link, robot::ArcosDef def = {})
      : sim_(std::make_unique<ServedSim>(link)),
        arcos_(robot::parse_endpoint(sim_->endpoint()), with_start(def)) {}
  const robot::RobotDescription& description() const override { return arcos_.description(); }
  void command_velocity(double v, double w) override { arcos_.command_velocity(v, w); }
  void command_wheels(double l, double r) override { arcos_.command_wheels(l, r); }
  void stop() override { arcos_.stop(); }
  robot::Odometry odometry() override { return arcos_.odometry(); }
  std::vector<robot::SonarReading> take_sonar() override { return arcos_.take_sonar(); }
  double now() override { return arcos_.now(); }
  void wait_until(double t) override { arcos_.wait_until(t); }
  bool has_position_control() const override { return arcos_.has_position_control(); }
  void command_turn(double a, double w) override { arcos_.command_turn(a, w); }
  void command_move(double d, double v) override { arcos_.command_move(d, v); }
  double feedback_delay_s() const override { return arcos_.feedback_delay_s(); }
  double update_period_s() const override { return arcos_.update_period_s(); }
  void wait_for_update(double t) override { arcos_.wait_for_update(t); }
  std::optional<Pose2> ground_truth() override { return arcos_.ground_truth(); }

 private:
  static robot::ArcosDef with_start(robot::ArcosDef d) {
    d.initial_pose = open_room().robot.start;
    d.sonar_cycle_s = 0.15;
    return d;
  }
  std::unique_ptr<ServedSim> sim_;  // declared first: destroyed after the client closes
  robot::ArcosRobot arcos_;
};

// A TCP proxy that forwards between a client and the server and can corrupt,
// drop or delay bytes, or cut the connection.
class FaultyProxy {
 public:
  struct Faults {
    double corrupt = 0.0;        // probability that a byte is flipped
    double drop = 0.0;           // probability that a byte is dropped
    double delay_s = 0.0;        // latency added to every chunk
    double cut_after_s = 1e300;  // close both ends after this long
  };
  FaultyProxy(const std::string& upstream_endpoint, Faults f)
      : upstream_(robot::parse_endpoint(upstream_endpoint)), listener_("127.0.0.1", 0), faults_(f) {
    thread_ = std::thread([this] {
      while (!stop_) {
        auto client = listener_.accept(0.05);
        if (client) pump(*client);
      }
    });
  }
  ~FaultyProxy() {
    stop_ = true;
    thread_.join();
  }
  std::string endpoint() const { return "tcp:127.0.0.1:" + std::to_string(listener_.port()); }
  void set_faults(Faults f) {
    std::lock_guard<std::mutex> g(m_);
    faults_ = f;
  }

 private:
  void pump(robot::Transport& client) {
    std::unique_ptr<robot::FdTransport> server;
    try {
      server = robot::connect_tcp(upstream_.host, upstream_.port, 1.0);
    } catch (const std::exception&) {
      return;
    }
    const auto t0 = std::chrono::steady_clock::now();
    std::uint8_t buf[512];
    try {
      while (!stop_) {
        Faults f;
        {
          std::lock_guard<std::mutex> g(m_);
          f = faults_;
        }
        const double age =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (age > f.cut_after_s) return;  // both ends close here
        for (auto [from, to] :
             {std::pair<robot::Transport*, robot::Transport*>{&client, server.get()},
              {server.get(), &client}}) {
          const std::size_t n = from->read(buf, 0.005);
          if (n == 0) continue;
          std::vector<std::uint8_t> out;
          for (std::size_t i = 0; i < n; ++i) {
            if (u_(rng_) < f.drop) continue;
            out.push_back(u_(rng_) < f.corrupt
                              ? static_cast<std::uint8_t>(buf[i] ^ (1u << (rng_() % 8)))
                              : buf[i]);
          }
          if (f.delay_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(f.delay_s));
          to->write(out, 1.0);
        }
      }
    } catch (const std::exception&) {
      // one side closed: close the other by returning
    }
  }
  robot::Endpoint upstream_;
  robot::TcpListener listener_;
  Faults faults_;
  std::mutex m_;
  std::mt19937 rng_{1234};
  std::uniform_real_distribution<double> u_{0.0, 1.0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace sectornav::testing
