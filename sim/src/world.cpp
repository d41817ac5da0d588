#include "sectornav/sim/world.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>

namespace sectornav::sim {

namespace {

b2Vec2 to_b2(Vec2 p) {
  return {static_cast<float>(p.x), static_cast<float>(p.y)};
}

Vec2 from_b2(b2Vec2 p) {
  return {p.x, p.y};
}

// What a fixture other than the robot's shell is, in its user data.
enum BodyKind : std::uintptr_t { kKnownWall = 1, kUnknownObstacle = 2, kMover = 3 };

void add_edges(b2Body* body, const Ring& ring, float friction, BodyKind kind) {
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    b2EdgeShape edge;
    edge.SetTwoSided(to_b2(ring[i]), to_b2(ring[(i + 1) % n]));
    b2FixtureDef fd;
    fd.shape = &edge;
    fd.friction = friction;
    fd.userData.pointer = kind;
    body->CreateFixture(&fd);
  }
}

void add_circle(b2Body* body, Vec2 center, double radius_m, float friction, BodyKind kind) {
  b2CircleShape circle;
  circle.m_p = to_b2(center);
  // A circle has no skin of its own: it grows by the second skin of the
  // shell's inset below.
  circle.m_radius = static_cast<float>(radius_m) + b2_polygonRadius;
  b2FixtureDef fd;
  fd.shape = &circle;
  fd.friction = friction;
  fd.userData.pointer = kind;
  body->CreateFixture(&fd);
}

// A convex counter-clockwise polygon with every edge moved inwards by d.
Ring inset_convex(const Ring& ring, double d) {
  const std::size_t n = ring.size();
  Ring out;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 prev = ring[(i + n - 1) % n], cur = ring[i], next = ring[(i + 1) % n];
    // Outward normals of the edges before and after the vertex.
    const Vec2 e1 = normalized(cur - prev), e2 = normalized(next - cur);
    const Vec2 n1{e1.y, -e1.x}, n2{e2.y, -e2.x};
    out.push_back(cur - (n1 + n2) * (d / (1.0 + dot(n1, n2))));
  }
  return out;
}

// Friction between the robot's shell and walls (plastic on painted walls).
constexpr float kWallFriction = 0.3f;

class Stopwatch {
 public:
  explicit Stopwatch(bool on) : on_(on) {
    if (on_) t0_ = std::chrono::steady_clock::now();
  }
  double seconds() const {
    if (!on_) return 0.0;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace

struct World::Physics {
  b2World world{b2Vec2(0.0f, 0.0f)};
  b2Body* robot = nullptr;
  std::vector<b2Body*> movers;
};

World::World(const SimRobotDef& def, const robot::RobotDescription& robot, const Rng& rng,
             const MotorDef& motor)
    : physics_(std::make_unique<Physics>()),
      robot_(robot),
      slip_(def.slip),
      dt_(def.sim.time_step_s),
      drive_(robot, def.slip, motor),
      scene_(def.map, def.world),
      sonar_(def.sonar),
      slip_rng_(rng.stream(1)),
      sonar_rng_(rng.stream(2)),
      movers_(def.world.movers) {
  b2World& w = physics_->world;
  b2BodyDef ground_def;
  b2Body* ground = w.CreateBody(&ground_def);
  for (const Ring& ring : def.map.rings()) add_edges(ground, ring, kWallFriction, kKnownWall);
  for (const UnknownObstacle& u : def.world.unknown_obstacles) {
    if (u.shape == UnknownObstacle::Shape::Circle)
      add_circle(ground, u.center, u.radius_m, kWallFriction, kUnknownObstacle);
    else
      add_edges(ground, u.polygon, kWallFriction, kUnknownObstacle);
  }
  // Movers: kinematic bodies (they push the robot, nothing pushes them),
  // shaped about their centre.
  for (const Mover& m : movers_) {
    b2BodyDef md;
    md.type = b2_kinematicBody;
    md.position = to_b2(m.position_at(0.0));
    b2Body* body = w.CreateBody(&md);
    if (m.shape == UnknownObstacle::Shape::Circle)
      add_circle(body, {0, 0}, m.radius_m, kWallFriction, kMover);
    else
      add_edges(body, m.polygon, kWallFriction, kMover);
    physics_->movers.push_back(body);
  }

  b2BodyDef body;
  body.type = b2_dynamicBody;
  body.allowSleep = false;
  body.bullet = true;  // continuous collision against the thin static edges
  physics_->robot = w.CreateBody(&body);
  b2PolygonShape shell;
  std::vector<b2Vec2> pts;
  // Box2D keeps shapes apart by their skins (b2_polygonRadius on the shell
  // and on each wall edge): inset the shell by both so that contact happens
  // at the true footprint.
  for (const Vec2 p : inset_convex(robot.footprint, 2.0 * b2_polygonRadius))
    pts.push_back(to_b2(p));
  shell.Set(pts.data(), static_cast<int>(pts.size()));
  b2FixtureDef fd;
  fd.shape = &shell;
  fd.density = 1.0f;
  fd.friction = kWallFriction;
  fd.restitution = 0.0f;
  physics_->robot->CreateFixture(&fd);
  // Mass and inertia from the drive model (Box2D wants inertia about the body origin).
  b2MassData mass;
  mass.mass = static_cast<float>(drive_.mass_kg());
  mass.center = to_b2(drive_.center_of_mass());
  const Vec2 c = drive_.center_of_mass();
  mass.I = static_cast<float>(drive_.inertia_kgm2() + drive_.mass_kg() * dot(c, c));
  physics_->robot->SetMassData(&mass);
  place(def.start);
}

World::~World() = default;

void World::place(const Pose2& pose) {
  b2Body* body = physics_->robot;
  body->SetTransform(to_b2(pose.position()), static_cast<float>(pose.heading_rad));
  body->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
  body->SetAngularVelocity(0.0f);
  drive_.reset_speeds();
}

Pose2 World::pose() const {
  const b2Body* body = physics_->robot;
  const b2Vec2 p = body->GetPosition();
  return {p.x, p.y, wrap_angle(body->GetAngle())};
}

std::array<double, 2> World::body_velocity() const {
  const b2Body* body = physics_->robot;
  const double a = body->GetAngle();
  // Velocity of the body origin (the wheel midpoint), along the heading.
  const b2Vec2 v = body->GetLinearVelocityFromLocalPoint(b2Vec2(0.0f, 0.0f));
  return {std::cos(a) * v.x + std::sin(a) * v.y, body->GetAngularVelocity()};
}

bool World::collides(const Pose2& pose) const {
  const b2Body* body = physics_->robot;
  b2Transform at;
  at.Set(to_b2(pose.position()), static_cast<float>(pose.heading_rad));
  const b2Shape* shell = body->GetFixtureList()->GetShape();
  for (const b2Body* b = physics_->world.GetBodyList(); b; b = b->GetNext()) {
    if (b == body) continue;
    for (const b2Fixture* f = b->GetFixtureList(); f; f = f->GetNext())
      for (int c = 0; c < f->GetShape()->GetChildCount(); ++c)
        if (b2TestOverlap(shell, 0, f->GetShape(), c, at, b->GetTransform())) return true;
  }
  return false;
}

double World::friction_at(Vec2 p) const {
  for (const FloorPatch& patch : slip_.floor_patches)
    if (inside_ring(patch.polygon, p)) return patch.friction;
  return slip_.friction;
}

std::vector<Ring> World::mover_polygons() const {
  std::vector<Ring> out;
  for (const Mover& m : movers_)
    if (m.shape == UnknownObstacle::Shape::Polygon) out.push_back(m.polygon_at(time_s()));
  return out;
}

std::vector<std::pair<Vec2, double>> World::mover_circles() const {
  std::vector<std::pair<Vec2, double>> out;
  for (const Mover& m : movers_)
    if (m.shape == UnknownObstacle::Shape::Circle)
      out.emplace_back(m.position_at(time_s()), m.radius_m);
  return out;
}

void World::move_movers() {
  // Each mover is given the velocity that brings it to where its path puts it
  // at the end of the step; its sonar outline follows the physics' position.
  const double t1 = time_s() + dt_;
  for (std::size_t i = 0; i < movers_.size(); ++i) {
    b2Body* body = physics_->movers[i];
    const Vec2 now = from_b2(body->GetPosition());
    const Vec2 next = movers_[i].position_at(t1);
    body->SetLinearVelocity(to_b2((next - now) * (1.0 / dt_)));
  }
}

void World::tally_contacts(Vec2 robot_velocity) {
  bool known = false, unknown = false, mover = false;
  Vec2 at_known, at_unknown, at_mover;
  double pen_known = 0.0, pen_unknown = 0.0, pen_mover = 0.0;
  bool mover_fault = false;
  b2Body* body = physics_->robot;
  for (b2ContactEdge* e = body->GetContactList(); e; e = e->next) {
    b2Contact* c = e->contact;
    if (!c->IsTouching()) continue;
    b2Fixture* other = c->GetFixtureA()->GetBody() == body ? c->GetFixtureB() : c->GetFixtureA();
    b2WorldManifold wm;
    c->GetWorldManifold(&wm);
    double pen = 0.0;
    for (int i = 0; i < c->GetManifold()->pointCount; ++i)
      pen = std::max(pen, -static_cast<double>(wm.separations[i]));
    const Vec2 at = from_b2(wm.points[0]);
    switch (other->GetUserData().pointer) {
      case kKnownWall:
        known = true;
        at_known = at;
        pen_known = std::max(pen_known, pen);
        break;
      case kMover: {
        mover = true;
        at_mover = at;
        pen_mover = std::max(pen_mover, pen);
        // Who closed the gap: the approach speeds of each along the normal
        // (which points from fixture A to fixture B).
        Vec2 n = from_b2(wm.normal);
        if (c->GetFixtureA()->GetBody() == body) n = n * -1.0;  // now from the mover to the robot
        // The robot's velocity is the one it had before the step's contact
        // solution took the approach out of it.
        const double robot_in = -dot(robot_velocity, n);
        const double mover_in = dot(from_b2(other->GetBody()->GetLinearVelocity()), n);
        mover_fault = mover_fault || mover_in > robot_in;
        break;
      }
      default:
        unknown = true;
        at_unknown = at;
        pen_unknown = std::max(pen_unknown, pen);
    }
  }
  using With = ContactEvent::With;
  if (mover) last_mover_touch_s_ = time_s();
  // A wall met within a second of a mover's push is the mover's doing.
  if (known && !touching_known_)
    known_pushed_ = mover_at_fault_ && time_s() - last_mover_touch_s_ <= 1.0;
  auto tally = [&](ContactTally& t, bool now, bool& before, double pen, With with, Vec2 at) {
    if (now && !before) {
      ++t.count;
      contacts_.events.push_back({with, time_s(), at});
    }
    if (now) t.duration_s += dt_;
    t.max_penetration_m = std::max(t.max_penetration_m, pen);
    before = now;
  };
  tally(known_pushed_ ? contacts_.mover : contacts_.known, known, touching_known_, pen_known,
        known_pushed_ ? With::Mover : With::Known, at_known);
  tally(contacts_.unknown, unknown, touching_unknown_, pen_unknown, With::Unknown, at_unknown);
  // A contact with a mover is the mover's when, as it began, the mover
  // approached faster than the robot did; it stays whose it was.
  if (mover && !touching_mover_) mover_at_fault_ = mover_fault;
  bool was = touching_mover_;
  tally(mover_at_fault_ ? contacts_.mover : contacts_.unknown, mover, was, pen_mover,
        mover_at_fault_ ? With::Mover : With::Unknown, at_mover);
  touching_mover_ = mover;
  touching_ = known || unknown || mover;
}

void World::step(const std::array<double, 2>& target_mps) {
  const Stopwatch watch(timing_);
  move_movers();
  b2Body* body = physics_->robot;
  BodyState s;
  s.com = from_b2(body->GetWorldCenter());
  s.angle_rad = body->GetAngle();
  s.velocity = from_b2(body->GetLinearVelocity());
  s.angular_velocity = body->GetAngularVelocity();
  const Pose2 p = pose();
  std::array<double, 2> mu;
  for (int i = 0; i < 2; ++i)
    mu[i] = friction_at(p.position() + rotated(drive_.wheel_points()[i], p.heading_rad));
  drive_.step(s, target_mps, mu, dt_, slip_rng_);
  const Vec2 driven = s.velocity;
  body->SetLinearVelocity(to_b2(s.velocity));
  body->SetAngularVelocity(static_cast<float>(s.angular_velocity));
  physics_->world.Step(static_cast<float>(dt_), 8, 3);
  s.com = from_b2(body->GetWorldCenter());
  s.angle_rad = body->GetAngle();
  s.velocity = from_b2(body->GetLinearVelocity());
  s.angular_velocity = body->GetAngularVelocity();
  drive_.settle(s, dt_);
  ++steps_;
  for (std::size_t i = 0; i < movers_.size(); ++i)
    scene_.place_mover(i, from_b2(physics_->movers[i]->GetPosition()));

  tally_contacts(driven);
  for (int i = 0; i < 2; ++i) {
    const WheelState& w = drive_.wheels()[i];
    const double rim = w.omega_radps * robot_.wheel_radius_m;
    stalled_[i] = touching_ && w.saturated && std::abs(target_mps[i] - rim) > 0.05;
  }
  timings_.physics_s += watch.seconds();
}

Echo World::fire(int sonar, bool noiseless) {
  const Stopwatch watch(timing_);
  const Pose2 mount = robot::compose(pose(), robot_.sonars.at(static_cast<std::size_t>(sonar)));
  Echo e = sonar_.fire(scene_, mount.position(), mount.heading_rad, sonar_rng_, noiseless);
  timings_.sonar_s += watch.seconds();
  return e;
}

}  // namespace sectornav::sim
