#include "physics/world.h"

#include <algorithm>
#include <cmath>

#include "passes/culling.h"
#include "physics/world_impl.h"

namespace sdfc::physics {

std::uint64_t SplitMix64::next() {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double SplitMix64::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

using namespace detail;

namespace {

// Puts a body at rest at `to`.
void reset_body(btDiscreteDynamicsWorld& world, btRigidBody& body, const Vec3d& to) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(bt(to));
  body.setWorldTransform(t);
  body.setInterpolationWorldTransform(t);
  body.setLinearVelocity(btVector3(0, 0, 0));
  body.setAngularVelocity(btVector3(0, 0, 0));
  body.setInterpolationLinearVelocity(btVector3(0, 0, 0));
  body.setInterpolationAngularVelocity(btVector3(0, 0, 0));
  body.clearForces();
  world.updateSingleAabb(&body);
}

void set_velocity(btRigidBody& body, const Vec3d& v) {
  body.setLinearVelocity(bt(v));
  body.setInterpolationLinearVelocity(bt(v));
}

// Continuous collision detection: a body moving more than half its radius in a step is swept.
void set_ccd(btRigidBody& body, double radius) {
  body.setCcdMotionThreshold(static_cast<btScalar>(0.5 * radius));
  body.setCcdSweptSphereRadius(static_cast<btScalar>(0.9 * radius));
}

// Why a body must be reset (its state went non-finite, or it left the box), or nullptr.
const char* fault(const btRigidBody& body, const PhysicsBox& box) {
  const btVector3& p = body.getWorldTransform().getOrigin();
  const btMatrix3x3& basis = body.getWorldTransform().getBasis();
  if (!finite(p) || !finite(body.getLinearVelocity()) || !finite(body.getAngularVelocity()) || !finite(basis.getRow(0)) ||
      !finite(basis.getRow(1)) || !finite(basis.getRow(2)))
    return "non-finite state";
  for (int a = 0; a < 3; ++a)
    if (double(p[a]) < box.min[static_cast<std::size_t>(a)] || double(p[a]) > box.max[static_cast<std::size_t>(a)])
      return "left the box";
  return nullptr;
}

}  // namespace

std::unique_ptr<World> World::create(const Scene& scene, std::uint64_t seed) {
  if (!scene.physics_settings.enabled) return nullptr;
  return std::unique_ptr<World>(new World(scene, seed));
}

World::World(const Scene& scene, std::uint64_t seed)
    : settings_(scene.physics_settings), seed_(seed), impulse_rng_{seed ^ 0x5DEECE66DULL}, impl_(std::make_unique<Impl>()) {
  const auto& b = settings_.balls;
  if (b.param >= 0 && static_cast<std::size_t>(b.param) < scene.params.size())
    defaults_ = scene.params[static_cast<std::size_t>(b.param)].default_value;
  auto& w = impl_->world;
  w.setGravity(bt(settings_.gravity));
  // Walls: six thick static boxes just outside the box's faces, overlapping at the corners.
  const auto& lo = settings_.box.min;
  const auto& hi = settings_.box.max;
  double thick = 1.0;
  for (int a = 0; a < 3; ++a) thick = std::max(thick, hi[a] - lo[a]);
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      Vec3d half, centre;
      for (int k = 0; k < 3; ++k) {
        half[k] = 0.5 * (hi[k] - lo[k]) + thick;
        centre[k] = 0.5 * (hi[k] + lo[k]);
      }
      half[a] = 0.5 * thick;
      centre[a] = side == 0 ? lo[a] - 0.5 * thick : hi[a] + 0.5 * thick;
      auto shape = std::make_unique<btBoxShape>(bt(half));
      btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, shape.get());
      info.m_startWorldTransform.setIdentity();
      info.m_startWorldTransform.setOrigin(bt(centre));
      info.m_restitution = 1;  // Bullet multiplies the two: the balls' restitution applies
      info.m_friction = 1;
      auto body = std::make_unique<btRigidBody>(info);
      w.addRigidBody(body.get());
      impl_->wall_shapes.push_back(std::move(shape));
      impl_->walls.push_back(std::move(body));
    }
  impl_->ball_shape = std::make_unique<btSphereShape>(static_cast<btScalar>(b.radius));
  for (int i = 0; i < b.count; ++i) add_ball(static_cast<std::size_t>(i));
  impl_->bound.resize(settings_.bodies.size());
  for (std::size_t i = 0; i < settings_.bodies.size(); ++i) {
    Body& body = impl_->bound[i];
    body.kind = Body::Kind::Bound;
    body.index = i;
    body.own_shape = std::make_unique<btSphereShape>(static_cast<btScalar>(settings_.bodies[i].radius));
    body.shape = body.own_shape.get();
    add_body(body, home(body));
  }
  if (settings_.collide_with_scene) {
    std::vector<int> driven;
    if (b.param >= 0) driven.push_back(b.param);
    for (const BodySettings& s : settings_.bodies) driven.push_back(s.param);
    impl_->collider = std::make_unique<SceneCollider>(scene, driven);
    impl_->world.getPairCache()->setOverlapFilterCallback(&impl_->filter);
  }
}

World::~World() {
  if (!impl_) return;
  for (Body& ball : impl_->balls) impl_->park(ball.patches);
  for (Body& body : impl_->bound) impl_->park(body.patches);
  impl_->each_body([&](Body& body) { impl_->world.removeRigidBody(body.rigid.get()); });
  for (auto& body : impl_->walls) impl_->world.removeRigidBody(body.get());
}

bool World::has_world() const { return impl_ != nullptr; }

Vec3d World::spawn_position(int i) const {
  SplitMix64 rng{seed_ ^ (0xD1B54A32D192ED03ULL * static_cast<std::uint64_t>(i + 1))};
  const double r = settings_.balls.radius;
  Vec3d p;
  for (int a = 0; a < 3; ++a) p[a] = rng.uniform(settings_.box.min[a] + r, settings_.box.max[a] - r);
  return p;
}

double World::radius(const Body& body) const {
  return body.kind == Body::Kind::Ball ? settings_.balls.radius : settings_.bodies[body.index].radius;
}

Vec3d World::home(const Body& body) const {
  if (body.kind == Body::Kind::Ball) return spawn_position(static_cast<int>(body.index));
  const auto& start = settings_.bodies[body.index].start;
  return {start[0], start[1], start[2]};
}

Vec3d World::shown_position(const Body& body) const {
  Vec3d p = vd(body.rigid->getWorldTransform().getOrigin());
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) ? p : home(body);
}

void World::add_body(Body& body, const Vec3d& at) {
  const bool ball = body.kind == Body::Kind::Ball;
  const BodySettings* own = ball ? nullptr : &settings_.bodies[body.index];
  const BallSettings& balls = settings_.balls;
  auto m = static_cast<btScalar>(ball ? balls.mass : own->mass);
  btVector3 inertia(0, 0, 0);
  body.shape->calculateLocalInertia(m, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(m, nullptr, body.shape, inertia);
  info.m_startWorldTransform.setIdentity();
  info.m_startWorldTransform.setOrigin(bt(at));
  info.m_restitution = static_cast<btScalar>(ball ? balls.restitution : own->restitution);
  info.m_friction = static_cast<btScalar>(ball ? balls.friction : own->friction);
  body.rigid = std::make_unique<btRigidBody>(info);
  body.rigid->setActivationState(DISABLE_DEACTIVATION);
  set_ccd(*body.rigid, radius(body));
  impl_->world.addRigidBody(body.rigid.get());
}

void World::add_ball(std::size_t i) {
  if (impl_->balls.size() <= i) {
    impl_->balls.resize(i + 1);
    impl_->balls[i].index = i;
    impl_->balls[i].shape = impl_->ball_shape.get();
  }
  const double r = settings_.balls.radius;
  Vec3d p;
  if (3 * i + 2 < defaults_.size()) {
    for (std::size_t a = 0; a < 3; ++a)
      p[a] = std::clamp(defaults_[3 * i + a], settings_.box.min[a] + r, settings_.box.max[a] - r);
  } else {
    p = spawn_position(static_cast<int>(i));
  }
  add_body(impl_->balls[i], p);
  impl_->ball_count = i + 1;
}

int World::ball_count() const { return static_cast<int>(impl_->ball_count); }

void World::set_ball_count(int n) {
  n = std::clamp(n, 0, settings_.balls.max_count);
  while (ball_count() < n) add_ball(impl_->ball_count);
  while (ball_count() > n) {
    Body& ball = impl_->balls[--impl_->ball_count];
    impl_->park(ball.patches);
    impl_->world.removeRigidBody(ball.rigid.get());
    ball.rigid.reset();
  }
}

Vec3d World::ball_position(int i) const { return vd(impl_->ball(i).rigid->getWorldTransform().getOrigin()); }
Vec3d World::ball_velocity(int i) const { return vd(impl_->ball(i).rigid->getLinearVelocity()); }

void World::set_ball_position(int i, const Vec3d& p) {
  btRigidBody& body = *impl_->ball(i).rigid;
  btTransform t = body.getWorldTransform();
  t.setOrigin(bt(p));
  body.setWorldTransform(t);
  body.setInterpolationWorldTransform(t);
}

void World::set_ball_velocity(int i, const Vec3d& v) { set_velocity(*impl_->ball(i).rigid, v); }

int World::body_count() const { return static_cast<int>(impl_->bound.size()); }

void World::set_body_velocity(int i, const Vec3d& v) { set_velocity(*impl_->bound.at(static_cast<std::size_t>(i)).rigid, v); }

void World::reset(Body& body, const std::string& what) {
  const Vec3d to = home(body);
  reset_body(impl_->world, *body.rigid, to);
  ++resets_;
  if (reports_.size() >= 1000) return;
  std::string who = body.kind == Body::Kind::Ball
                        ? "ball " + std::to_string(body.index)
                        : "body " + std::to_string(body.index) + " (" + settings_.bodies[body.index].drives + ")";
  reports_.push_back(who + ": " + what + "; reset to " + vec(to));
}

// Bodies that went non-finite or left the box go back home: a ball to its seeded spot, a bound
// body to its start.
void World::check_bodies(const char* when) {
  impl_->each_body([&](Body& body) {
    if (const char* why = fault(*body.rigid, settings_.box))
      reset(body, std::string(why) + " " + when + " step " + std::to_string(steps_));
  });
}

std::vector<std::pair<int, Vec3d>> World::driven_params() const {
  std::vector<std::pair<int, Vec3d>> out;
  for (const Body& body : impl_->bound) out.push_back({settings_.bodies[body.index].param, shown_position(body)});
  return out;
}

void World::step() {
  check_bodies("before");
  if (impl_->collider) collide_with_scene();
  impl_->world.stepSimulation(static_cast<btScalar>(settings_.time_step), 0);
  ++steps_;
  check_bodies("after");
  int contacts = 0;
  auto& touching = impl_->touching;
  touching.clear();
  for (int m = 0; m < impl_->dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = impl_->dispatcher.getManifoldByIndexInternal(m);
    contacts += manifold->getNumContacts();
    if (manifold->getNumContacts() == 0) continue;
    if (manifold->getBody0()->getUserIndex() == kScenePatchTag) touching.push_back(manifold->getBody1());
    else if (manifold->getBody1()->getUserIndex() == kScenePatchTag) touching.push_back(manifold->getBody0());
  }
  std::sort(touching.begin(), touching.end());
  last_contacts_ = contacts;
  total_contacts_ += contacts;
  last_patch_contacts_ = static_cast<int>(touching.size());
  last_scene_contacts_ = static_cast<int>(std::unique(touching.begin(), touching.end()) - touching.begin());
}

AdvanceReport World::advance(double seconds) {
  AdvanceReport r;
  if (!(seconds > 0) || !std::isfinite(seconds)) return r;
  const double h = settings_.time_step;
  accumulator_ += seconds;
  auto owed = static_cast<long long>(std::floor(accumulator_ / h));
  long long cap = settings_.max_steps_per_advance;
  if (owed > cap) {
    r.dropped_time = static_cast<double>(owed - cap) * h;
    accumulator_ -= r.dropped_time;
    dropped_ += r.dropped_time;
    owed = cap;
  }
  for (long long i = 0; i < owed; ++i) step();
  accumulator_ = std::max(0.0, accumulator_ - static_cast<double>(owed) * h);
  r.steps = static_cast<int>(owed);
  return r;
}

void World::apply_random_impulses(double strength) {
  const double m = settings_.balls.mass;
  for (std::size_t i = 0; i < impl_->ball_count; ++i) {
    Vec3d j{m * impulse_rng_.uniform(-strength, strength), m * impulse_rng_.uniform(0, strength),
            m * impulse_rng_.uniform(-strength, strength)};
    impl_->balls[i].rigid->applyCentralImpulse(bt(j));
  }
}

void World::run_steps(int n, int impulse_every) {
  for (int i = 0; i < n; ++i) {
    if (i == 0 || (impulse_every > 0 && i % impulse_every == 0)) apply_random_impulses();
    step();
  }
}

std::vector<double> World::positions_doubles() const {
  std::vector<double> body_order;
  body_order.reserve(impl_->ball_count * 3);
  for (std::size_t i = 0; i < impl_->ball_count; ++i) {
    Vec3d p = shown_position(impl_->balls[i]);
    body_order.insert(body_order.end(), p.begin(), p.end());
  }
  // In spatial order, so that culled instances' groups of consecutive positions are compact
  // (passes/culling.h); the balls are interchangeable, so the order is the runtime's to choose.
  std::vector<double> out;
  out.reserve(body_order.size());
  for (std::size_t i : spatial_order(body_order)) out.insert(out.end(), body_order.begin() + 3 * i, body_order.begin() + 3 * i + 3);
  return out;
}

std::vector<float> World::positions_floats() const {
  std::vector<double> d = positions_doubles();
  return std::vector<float>(d.begin(), d.end());
}

std::string World::state_json() const {
  std::string s = "{\n  \"time\": " + num(simulated_time()) + ",\n  \"steps\": " + std::to_string(steps_) +
                  ",\n  \"seed\": " + std::to_string(seed_) + ",\n  \"resets\": " + std::to_string(resets_) +
                  ",\n  \"dropped_time\": " + num(dropped_) + ",\n  \"balls\": [";
  // Each kind's list: a ball is its position and velocity, a bound body says first what it drives.
  auto list = [&](Body::Kind kind) {
    bool any = false;
    impl_->each_body([&](const Body& body) {
      if (body.kind != kind) return;
      s += any ? ",\n    {" : "\n    {";
      any = true;
      if (kind == Body::Kind::Bound) s += "\"drives\": \"" + settings_.bodies[body.index].drives + "\", ";
      s += "\"position\": " + vec(vd(body.rigid->getWorldTransform().getOrigin())) + ", \"velocity\": " +
           vec(vd(body.rigid->getLinearVelocity())) + "}";
    });
    s += any ? "\n  ]" : "]";
  };
  list(Body::Kind::Ball);
  s += ",\n  \"bodies\": [";
  list(Body::Kind::Bound);
  return s + "\n}\n";
}

void World::set_collision_radius(double radius) {
  double room = 0.5 * std::min({settings_.box.max[0] - settings_.box.min[0], settings_.box.max[1] - settings_.box.min[1],
                                settings_.box.max[2] - settings_.box.min[2]});
  radius = std::clamp(radius, 1e-3, 0.999 * room);
  if (radius == settings_.balls.radius) return;
  settings_.balls.radius = radius;
  impl_->ball_shape->setUnscaledRadius(static_cast<btScalar>(radius));
  for (std::size_t i = 0; i < impl_->ball_count; ++i) {
    btRigidBody& body = *impl_->balls[i].rigid;
    set_ccd(body, radius);
    body.activate(true);
    impl_->world.updateSingleAabb(&body);
  }
}

}  // namespace sdfc::physics
