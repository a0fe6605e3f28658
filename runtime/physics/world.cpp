#include "physics/world.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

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

}  // namespace

struct World::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::unique_ptr<btSphereShape> sphere;
  std::vector<std::unique_ptr<btBoxShape>> wall_shapes;
  std::vector<std::unique_ptr<btRigidBody>> walls;
  std::vector<std::unique_ptr<btRigidBody>> balls;
  std::vector<std::unique_ptr<btSphereShape>> body_shapes;  // bound bodies: one shape each (own radius)
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  // Collision with the scene; none of it exists unless the scene asks for it.
  std::unique_ptr<SceneCollider> collider;
  PatchFilter filter;
  // Each body's patches, one per surface it touches (at most SceneCollider::kMaxSurfaces), the
  // nearest first; those not in use are out of the world.
  using Patches = std::vector<std::unique_ptr<ScenePatch>>;
  std::vector<Patches> ball_patches, body_patches;
  // collide_with_scene's scratch, kept so that a step allocates nothing.
  struct Near {
    btRigidBody* body;
    Patches* patches;
    int ball;  // the ball's index, or -1 - the bound body's index
  };
  std::vector<Near> near;
  std::vector<SceneCollider::Body> queried;
  std::vector<SceneCollider::Touch> touches;
  std::vector<const void*> touching;  // the bodies with a scene patch in contact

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
  impl_->sphere = std::make_unique<btSphereShape>(static_cast<btScalar>(b.radius));
  for (int i = 0; i < b.count; ++i) add_ball(i);
  for (const BodySettings& s : settings_.bodies) {
    auto shape = std::make_unique<btSphereShape>(static_cast<btScalar>(s.radius));
    auto m = static_cast<btScalar>(s.mass);
    btVector3 inertia(0, 0, 0);
    shape->calculateLocalInertia(m, inertia);
    btRigidBody::btRigidBodyConstructionInfo info(m, nullptr, shape.get(), inertia);
    info.m_startWorldTransform.setIdentity();
    info.m_startWorldTransform.setOrigin(bt(Vec3d{s.start[0], s.start[1], s.start[2]}));
    info.m_restitution = static_cast<btScalar>(s.restitution);
    info.m_friction = static_cast<btScalar>(s.friction);
    auto body = std::make_unique<btRigidBody>(info);
    body->setActivationState(DISABLE_DEACTIVATION);
    body->setCcdMotionThreshold(static_cast<btScalar>(0.5 * s.radius));
    body->setCcdSweptSphereRadius(static_cast<btScalar>(0.9 * s.radius));
    impl_->world.addRigidBody(body.get());
    impl_->body_shapes.push_back(std::move(shape));
    impl_->bodies.push_back(std::move(body));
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
  for (auto& patches : impl_->ball_patches) impl_->park(patches);
  for (auto& patches : impl_->body_patches) impl_->park(patches);
  for (auto& body : impl_->balls) impl_->world.removeRigidBody(body.get());
  for (auto& body : impl_->bodies) impl_->world.removeRigidBody(body.get());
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

void World::add_ball(int i) {
  const auto& b = settings_.balls;
  Vec3d p;
  if (static_cast<std::size_t>(3 * i + 2) < defaults_.size()) {
    for (int a = 0; a < 3; ++a)
      p[a] = std::clamp(defaults_[static_cast<std::size_t>(3 * i + a)], settings_.box.min[a] + b.radius,
                        settings_.box.max[a] - b.radius);
  } else {
    p = spawn_position(i);
  }
  auto m = static_cast<btScalar>(b.mass);
  btVector3 inertia(0, 0, 0);
  impl_->sphere->calculateLocalInertia(m, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(m, nullptr, impl_->sphere.get(), inertia);
  info.m_startWorldTransform.setIdentity();
  info.m_startWorldTransform.setOrigin(bt(p));
  info.m_restitution = static_cast<btScalar>(b.restitution);
  info.m_friction = static_cast<btScalar>(b.friction);
  auto body = std::make_unique<btRigidBody>(info);
  body->setActivationState(DISABLE_DEACTIVATION);
  // Continuous collision detection: a ball moving more than half its radius in a step is swept.
  body->setCcdMotionThreshold(static_cast<btScalar>(0.5 * b.radius));
  body->setCcdSweptSphereRadius(static_cast<btScalar>(0.9 * b.radius));
  impl_->world.addRigidBody(body.get());
  impl_->balls.push_back(std::move(body));
}

int World::ball_count() const { return static_cast<int>(impl_->balls.size()); }

void World::set_ball_count(int n) {
  n = std::clamp(n, 0, settings_.balls.max_count);
  while (ball_count() < n) add_ball(ball_count());
  while (ball_count() > n) {
    if (impl_->ball_patches.size() >= impl_->balls.size()) impl_->park(impl_->ball_patches[impl_->balls.size() - 1]);
    impl_->world.removeRigidBody(impl_->balls.back().get());
    impl_->balls.pop_back();
  }
}

Vec3d World::ball_position(int i) const { return vd(impl_->balls.at(static_cast<std::size_t>(i))->getWorldTransform().getOrigin()); }
Vec3d World::ball_velocity(int i) const { return vd(impl_->balls.at(static_cast<std::size_t>(i))->getLinearVelocity()); }

void World::set_ball_position(int i, const Vec3d& p) {
  auto& body = *impl_->balls.at(static_cast<std::size_t>(i));
  btTransform t = body.getWorldTransform();
  t.setOrigin(bt(p));
  body.setWorldTransform(t);
  body.setInterpolationWorldTransform(t);
}

void World::set_ball_velocity(int i, const Vec3d& v) {
  auto& body = *impl_->balls.at(static_cast<std::size_t>(i));
  body.setLinearVelocity(bt(v));
  body.setInterpolationLinearVelocity(bt(v));
}

void World::check_bodies(const char* when) {
  const auto& lo = settings_.box.min;
  const auto& hi = settings_.box.max;
  for (std::size_t i = 0; i < impl_->balls.size(); ++i) {
    auto& body = *impl_->balls[i];
    const btVector3& p = body.getWorldTransform().getOrigin();
    const char* why = nullptr;
    if (!finite(p) || !finite(body.getLinearVelocity()) || !finite(body.getAngularVelocity()) ||
        !finite(body.getWorldTransform().getBasis().getRow(0)) || !finite(body.getWorldTransform().getBasis().getRow(1)) ||
        !finite(body.getWorldTransform().getBasis().getRow(2)))
      why = "non-finite state";
    else
      for (int a = 0; a < 3; ++a)
        if (double(p[a]) < lo[a] || double(p[a]) > hi[a]) why = "left the box";
    if (!why) continue;
    Vec3d s = spawn_position(static_cast<int>(i));
    reset_body(impl_->world, body, s);
    ++resets_;
    if (reports_.size() < 1000)
      reports_.push_back("ball " + std::to_string(i) + ": " + why + " " + when + " step " + std::to_string(steps_) +
                         "; reset to " + vec(s));
  }
}

int World::body_count() const { return static_cast<int>(impl_->bodies.size()); }

void World::set_body_velocity(int i, const Vec3d& v) {
  auto& body = *impl_->bodies.at(static_cast<std::size_t>(i));
  body.setLinearVelocity(bt(v));
  body.setInterpolationLinearVelocity(bt(v));
}

std::vector<std::pair<int, Vec3d>> World::driven_params() const {
  std::vector<std::pair<int, Vec3d>> out;
  for (std::size_t i = 0; i < impl_->bodies.size(); ++i) {
    Vec3d p = vd(impl_->bodies[i]->getWorldTransform().getOrigin());
    const auto& start = settings_.bodies[i].start;
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(p[a])) p[a] = start[static_cast<std::size_t>(a)];  // never NaN to the shader
    out.push_back({settings_.bodies[i].param, p});
  }
  return out;
}

// Bound bodies that went non-finite or left the box go back to their start, like balls do.
void World::check_bound_bodies(const char* when) {
  for (std::size_t i = 0; i < impl_->bodies.size(); ++i) {
    auto& body = *impl_->bodies[i];
    const btVector3& p = body.getWorldTransform().getOrigin();
    bool bad = !finite(p) || !finite(body.getLinearVelocity()) || !finite(body.getAngularVelocity());
    for (int a = 0; a < 3 && !bad; ++a)
      bad = double(p[a]) < settings_.box.min[static_cast<std::size_t>(a)] || double(p[a]) > settings_.box.max[static_cast<std::size_t>(a)];
    if (!bad) continue;
    const auto& st = settings_.bodies[i].start;
    reset_body(impl_->world, body, Vec3d{st[0], st[1], st[2]});
    ++resets_;
    if (reports_.size() < 1000)
      reports_.push_back("body " + std::to_string(i) + " (" + settings_.bodies[i].drives + "): reset " + when + " step " +
                         std::to_string(steps_));
  }
}

bool World::collides_with_scene() const { return impl_->collider != nullptr; }

void World::set_param_values(const std::vector<std::vector<double>>& values) {
  if (impl_->collider) impl_->collider->set_param_values(values);
}

void World::set_time(double t) {
  if (std::isfinite(t)) clock_offset_ = t - simulated_time();
}

double World::scene_time() const { return clock_offset_ + simulated_time(); }

namespace {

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

void World::collide_with_scene() {
  SceneCollider& scene = *impl_->collider;
  scene.set_time(scene_time());  // the obstacle as it is now: animated params at the world's clock
  const double h = settings_.time_step;
  auto& near = impl_->near;
  auto& queried = impl_->queried;
  near.clear();
  queried.clear();
  // Every body's patch list exists before the loop below keeps pointers to them (`near`): growing
  // the vectors there moved the lists of earlier bodies (bench's 64 balls: a crash).
  if (impl_->ball_patches.size() < impl_->balls.size()) impl_->ball_patches.resize(impl_->balls.size());
  if (impl_->body_patches.size() < impl_->bodies.size()) impl_->body_patches.resize(impl_->bodies.size());
  auto consider = [&](btRigidBody& body, std::vector<Impl::Patches>& all, std::size_t i, double r, int tag) {
    Impl::Patches& patches = all.at(i);
    while (patches.size() < SceneCollider::kMaxSurfaces) patches.push_back(std::make_unique<ScenePatch>(&body));
    for (auto& patch : patches) patch->body->setUserPointer(&body);
    // How far the surface may be and still matter this step: the step's motion, twice (the sweep
    // and the solver's look-ahead), and half a radius of slack for resting contact.
    double reach = 0.5 * r + 2.0 * h * double(body.getLinearVelocity().length());
    Vec3d p = vd(body.getWorldTransform().getOrigin());
    if (!std::isfinite(reach) || !scene.may_touch(p, r, reach)) {
      impl_->park(patches);
      return;
    }
    near.push_back({&body, &patches, tag});
    SceneCollider::Body b{p, r, reach};
    b.last[0] = patches[0]->normal;
    b.last_count = 1;
    for (std::size_t j = 1; j < patches.size() && patches[j]->in_world; ++j) b.last[b.last_count++] = patches[j]->normal;
    queried.push_back(b);
  };
  for (std::size_t i = 0; i < impl_->balls.size(); ++i)
    consider(*impl_->balls[i], impl_->ball_patches, i, settings_.balls.radius, static_cast<int>(i));
  for (std::size_t i = 0; i < impl_->bodies.size(); ++i)
    consider(*impl_->bodies[i], impl_->body_patches, i, settings_.bodies[i].radius, -1 - static_cast<int>(i));
  auto& touches = impl_->touches;
  const long long probes_before = scene.probes();
  scene.touching(queried, touches);
  last_queries_ = static_cast<int>(queried.size());
  total_queries_ += last_queries_;
  last_probes_ = static_cast<int>(scene.probes() - probes_before);
  total_probes_ += last_probes_;
  last_patches_ = 0;
  for (std::size_t k = 0; k < near.size(); ++k) {
    const Impl::Near& n = near[k];
    const SceneCollider::Touch& touch = touches[k];
    Impl::Patches& patches = *n.patches;
    if (!touch.finite) {
      impl_->park(patches);
      Vec3d to = n.ball >= 0 ? spawn_position(n.ball) : Vec3d{settings_.bodies[static_cast<std::size_t>(-1 - n.ball)].start[0],
                                                              settings_.bodies[static_cast<std::size_t>(-1 - n.ball)].start[1],
                                                              settings_.bodies[static_cast<std::size_t>(-1 - n.ball)].start[2]};
      std::string who = n.ball >= 0 ? "ball " + std::to_string(n.ball) : "body " + std::to_string(-1 - n.ball);
      reset_body(impl_->world, *n.body, to);
      ++resets_;
      if (reports_.size() < 1000)
        reports_.push_back(who + ": non-finite scene distance or gradient at " + vec(queried[k].centre) + " before step " +
                           std::to_string(steps_) + "; reset to " + vec(to));
      continue;
    }
    const double motion = 2.0 * h * double(n.body->getLinearVelocity().length());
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
  check_bound_bodies("before");
  if (impl_->collider) collide_with_scene();
  impl_->world.stepSimulation(static_cast<btScalar>(settings_.time_step), 0);
  ++steps_;
  check_bodies("after");
  check_bound_bodies("after");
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
  for (auto& body : impl_->balls) {
    double m = settings_.balls.mass;
    Vec3d j{m * impulse_rng_.uniform(-strength, strength), m * impulse_rng_.uniform(0, strength),
            m * impulse_rng_.uniform(-strength, strength)};
    body->applyCentralImpulse(bt(j));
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
  body_order.reserve(impl_->balls.size() * 3);
  for (std::size_t i = 0; i < impl_->balls.size(); ++i) {
    Vec3d p = vd(impl_->balls[i]->getWorldTransform().getOrigin());
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) p = spawn_position(static_cast<int>(i));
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
  for (std::size_t i = 0; i < impl_->balls.size(); ++i) {
    s += i ? ",\n" : "\n";
    s += "    {\"position\": " + vec(ball_position(static_cast<int>(i))) + ", \"velocity\": " +
         vec(ball_velocity(static_cast<int>(i))) + "}";
  }
  s += impl_->balls.empty() ? "]" : "\n  ]";
  s += ",\n  \"bodies\": [";
  for (std::size_t i = 0; i < impl_->bodies.size(); ++i) {
    s += i ? ",\n" : "\n";
    s += "    {\"drives\": \"" + settings_.bodies[i].drives + "\", \"position\": " +
         vec(vd(impl_->bodies[i]->getWorldTransform().getOrigin())) + ", \"velocity\": " +
         vec(vd(impl_->bodies[i]->getLinearVelocity())) + "}";
  }
  s += impl_->bodies.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return s;
}

void World::set_collision_radius(double radius) {
  double room = 0.5 * std::min({settings_.box.max[0] - settings_.box.min[0], settings_.box.max[1] - settings_.box.min[1],
                                settings_.box.max[2] - settings_.box.min[2]});
  radius = std::clamp(radius, 1e-3, 0.999 * room);
  if (radius == settings_.balls.radius) return;
  settings_.balls.radius = radius;
  impl_->sphere->setUnscaledRadius(static_cast<btScalar>(radius));
  for (auto& body : impl_->balls) {
    body->setCcdMotionThreshold(static_cast<btScalar>(0.5 * radius));
    body->setCcdSweptSphereRadius(static_cast<btScalar>(0.9 * radius));
    body->activate(true);
    impl_->world.updateSingleAabb(body.get());
  }
}

}  // namespace sdfc::physics
