#include "physics/world.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <btBulletDynamicsCommon.h>

#include "passes/culling.h"
#include "physics/scene_collider.h"

namespace sdfc::physics {

std::uint64_t SplitMix64::next() {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double SplitMix64::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

namespace {

btVector3 bt(const Vec3d& v) {
  return btVector3(static_cast<btScalar>(v[0]), static_cast<btScalar>(v[1]), static_cast<btScalar>(v[2]));
}
Vec3d vd(const btVector3& v) { return {double(v.x()), double(v.y()), double(v.z())}; }
bool finite(const btVector3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

std::string num(double d) {
  if (!std::isfinite(d)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", d);
  return buf;
}
std::string vec(const Vec3d& v) { return "[" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + "]"; }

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

// The scene as Bullet sees it (physics.collide_with_scene): one static box per surface a body
// touches, its top face the surface's plane (the tangent plane at the nearest point for the first),
// re-placed before every step from the batched distance, gradient and probes (scene_collider.h). A
// ball in a groove or a corner gets a patch for each face: with only the nearest one, the other face
// is air to Bullet for that step, and the ball slides into it and is pushed back out by the next
// step's patch, over and over. Bullet's own sphere-box contact, solver, restitution, friction and
// swept-sphere CCD then do the rest; the filter below pairs each patch with its owner only (another
// body's patch is the surface where that body is, not where this one is). Why not a custom collision
// algorithm: Bullet's CCD sweep casts every concave shape it meets to btConcaveShape and walks its
// triangles, so a custom shape would have to go without CCD, and thin geometry would tunnel.
constexpr int kScenePatchTag = 0x5DFC;

struct PatchFilter : btOverlapFilterCallback {
  bool needBroadphaseCollision(btBroadphaseProxy* a, btBroadphaseProxy* b) const override {
    if (!(a->m_collisionFilterGroup & b->m_collisionFilterMask) || !(b->m_collisionFilterGroup & a->m_collisionFilterMask))
      return false;
    auto* oa = static_cast<const btCollisionObject*>(a->m_clientObject);
    auto* ob = static_cast<const btCollisionObject*>(b->m_clientObject);
    bool pa = oa->getUserIndex() == kScenePatchTag, pb = ob->getUserIndex() == kScenePatchTag;
    if (pa && pb) return false;
    if (pa) return oa->getUserPointer() == ob;
    if (pb) return ob->getUserPointer() == oa;
    return true;
  }
};

struct ScenePatch {
  std::unique_ptr<btBoxShape> shape{std::make_unique<btBoxShape>(btVector3(1, 1, 1))};  // scaled to the patch
  std::unique_ptr<btRigidBody> body;
  bool in_world = false;
  Vec3d normal{0, 1, 0};  // its surface's last normal: where a probe looks next step; the first's is kept as the fallback

  explicit ScenePatch(const btCollisionObject* owner) {
    btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, shape.get());
    info.m_restitution = 1;  // as the walls: Bullet multiplies, so the body's own values apply
    info.m_friction = 1;
    body = std::make_unique<btRigidBody>(info);
    body->setUserIndex(kScenePatchTag);
    body->setUserPointer(const_cast<btCollisionObject*>(owner));
  }
};

// Puts `patch` below the plane with unit normal `nrm` at signed distance `d` from the centre p: a
// box whose top face is the plane, centred under the point nearest p, c = p - n d. A centre inside
// the geometry (d < 0) gets a box deep and wide enough that its top face is the nearest one, so
// Bullet pushes the body out along n (split impulse: out, not launched).
void place(btDiscreteDynamicsWorld& world, ScenePatch& patch, const Vec3d& p, const Vec3d& nrm, double d, double radius,
           double motion) {
  double depth = std::max(0.0, -d);
  double half_thickness = radius + depth;
  double half_width = 2.0 * radius + depth + motion;
  Vec3d centre;
  for (int a = 0; a < 3; ++a) centre[a] = p[a] - nrm[a] * d - nrm[a] * half_thickness;
  // A basis whose second axis is n (the box's local +y, its top face).
  btVector3 y = bt(nrm);
  btVector3 x = std::fabs(nrm[0]) < 0.9 ? btVector3(1, 0, 0).cross(y) : btVector3(0, 0, 1).cross(y);
  x.normalize();
  btVector3 z = x.cross(y);
  btTransform t;
  t.setBasis(btMatrix3x3(x.x(), y.x(), z.x(), x.y(), y.y(), z.y(), x.z(), y.z(), z.z()));
  t.setOrigin(bt(centre));
  patch.shape->setLocalScaling(btVector3(static_cast<btScalar>(half_width), static_cast<btScalar>(half_thickness),
                                         static_cast<btScalar>(half_width)));
  patch.body->setWorldTransform(t);
  patch.body->setInterpolationWorldTransform(t);
  if (!patch.in_world) {
    world.addRigidBody(patch.body.get());
    patch.in_world = true;
  } else {
    world.updateSingleAabb(patch.body.get());
  }
}

}  // namespace

using Patches = std::vector<std::unique_ptr<ScenePatch>>;

// A body Bullet simulates: a ball (one of the vec3_array param's instances) or a bound body (one
// vec3 param). Both are this record, made, checked, reset, collided with the scene and shown by the
// same code; `kind` and `index` say where its settings are (the balls' shared ones, or
// settings().bodies[index]).
struct World::Body {
  enum class Kind { Ball, Bound };
  Kind kind = Kind::Ball;
  std::size_t index = 0;                     // the ball's, or the bound body's
  btSphereShape* shape = nullptr;            // the balls' shared sphere (its radius is live), or own_shape
  std::unique_ptr<btSphereShape> own_shape;  // a bound body's, of its own radius
  std::unique_ptr<btRigidBody> rigid;        // null in a ball slot at or past ball_count()
  // Its scene patches, one per surface it touches (at most SceneCollider::kMaxSurfaces), the nearest
  // first; those not in use are out of the world. A removed ball's slot keeps them, last normals
  // and all, for the ball added there next: the per-index patch lists before this record did, and
  // the simulation stayed bit-identical when balls and bodies became one record (issue 27).
  Patches patches;
};

struct World::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::unique_ptr<btSphereShape> ball_shape;
  std::vector<std::unique_ptr<btBoxShape>> wall_shapes;
  std::vector<std::unique_ptr<btRigidBody>> walls;
  std::vector<Body> balls;  // slots: the first ball_count hold a ball
  std::size_t ball_count = 0;
  std::vector<Body> bound;
  // Collision with the scene; none of it exists unless the scene asks for it.
  std::unique_ptr<SceneCollider> collider;
  PatchFilter filter;
  // collide_with_scene's scratch, kept so that a step allocates nothing.
  std::vector<Body*> near;
  std::vector<SceneCollider::Body> queried;
  std::vector<SceneCollider::Touch> touches;
  std::vector<const void*> touching;  // the bodies with a scene patch in contact

  // Every body in the world, the balls first: the order the checks, the scene queries and so the
  // reports have always visited them in.
  template <class F>
  void each_body(F&& f) {
    for (std::size_t i = 0; i < ball_count; ++i) f(balls[i]);
    for (Body& b : bound) f(b);
  }
  Body& ball(int i) {
    if (i < 0 || static_cast<std::size_t>(i) >= ball_count)
      throw std::out_of_range("sdfc::physics: no ball " + std::to_string(i) + " of " + std::to_string(ball_count));
    return balls[static_cast<std::size_t>(i)];
  }

  void park(ScenePatch& patch) {
    if (!patch.in_world) return;
    world.removeRigidBody(patch.body.get());
    patch.in_world = false;
  }
  void park(Patches& patches, std::size_t from = 0) {
    for (std::size_t i = from; i < patches.size(); ++i) park(*patches[i]);
  }
};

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

bool World::collides_with_scene() const { return impl_->collider != nullptr; }

void World::set_param_values(const std::vector<std::vector<double>>& values) {
  if (impl_->collider) impl_->collider->set_param_values(values);
}

void World::set_time(double t) {
  if (std::isfinite(t)) clock_offset_ = t - simulated_time();
}

double World::scene_time() const { return clock_offset_ + simulated_time(); }

void World::collide_with_scene() {
  SceneCollider& scene = *impl_->collider;
  scene.set_time(scene_time());  // the obstacle as it is now: animated params at the world's clock
  const double h = settings_.time_step;
  auto& near = impl_->near;
  auto& queried = impl_->queried;
  near.clear();
  queried.clear();
  // `near` points at the body records: nothing below adds or removes one.
  impl_->each_body([&](Body& body) {
    btRigidBody& rigid = *body.rigid;
    Patches& patches = body.patches;
    while (patches.size() < SceneCollider::kMaxSurfaces) patches.push_back(std::make_unique<ScenePatch>(&rigid));
    for (auto& patch : patches) patch->body->setUserPointer(&rigid);
    // How far the surface may be and still matter this step: the step's motion, twice (the sweep
    // and the solver's look-ahead), and half a radius of slack for resting contact.
    const double r = radius(body);
    double reach = 0.5 * r + 2.0 * h * double(rigid.getLinearVelocity().length());
    Vec3d p = vd(rigid.getWorldTransform().getOrigin());
    if (!std::isfinite(reach) || !scene.may_touch(p, r, reach)) {
      impl_->park(patches);
      return;
    }
    near.push_back(&body);
    SceneCollider::Body b{p, r, reach};
    b.last[0] = patches[0]->normal;
    b.last_count = 1;
    for (std::size_t j = 1; j < patches.size() && patches[j]->in_world; ++j) b.last[b.last_count++] = patches[j]->normal;
    queried.push_back(b);
  });
  auto& touches = impl_->touches;
  const long long probes_before = scene.probes();
  scene.touching(queried, touches);
  last_queries_ = static_cast<int>(queried.size());
  total_queries_ += last_queries_;
  last_probes_ = static_cast<int>(scene.probes() - probes_before);
  total_probes_ += last_probes_;
  last_patches_ = 0;
  for (std::size_t k = 0; k < near.size(); ++k) {
    Body& body = *near[k];
    const SceneCollider::Touch& touch = touches[k];
    Patches& patches = body.patches;
    if (!touch.finite) {
      impl_->park(patches);
      reset(body, "non-finite scene distance or gradient at " + vec(queried[k].centre) + " before step " + std::to_string(steps_));
      continue;
    }
    const double motion = 2.0 * h * double(body.rigid->getLinearVelocity().length());
    for (std::size_t j = 0; j < touch.count; ++j) {
      const SceneCollider::Surface& s = touch.surfaces[j];
      patches[j]->normal = s.normal;
      place(impl_->world, *patches[j], queried[k].centre, s.normal, s.distance, queried[k].radius, motion);
    }
    last_patches_ += static_cast<int>(touch.count);
    impl_->park(patches, touch.count);
  }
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
