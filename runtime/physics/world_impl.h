#pragma once
// World's insides, shared by world.cpp (the bodies, the walls, the steps) and scene_contact.cpp
// (collision with the scene's geometry); not part of the runtime's API (world.h is).
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <btBulletDynamicsCommon.h>

#include "physics/scene_collider.h"
#include "physics/world.h"

namespace sdfc::physics {
namespace detail {

inline btVector3 bt(const Vec3d& v) {
  return btVector3(static_cast<btScalar>(v[0]), static_cast<btScalar>(v[1]), static_cast<btScalar>(v[2]));
}
inline Vec3d vd(const btVector3& v) { return {double(v.x()), double(v.y()), double(v.z())}; }
inline bool finite(const btVector3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

inline std::string num(double d) {
  if (!std::isfinite(d)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", d);
  return buf;
}
inline std::string vec(const Vec3d& v) { return "[" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + "]"; }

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

}  // namespace detail

using Patches = std::vector<std::unique_ptr<detail::ScenePatch>>;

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
  detail::PatchFilter filter;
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

  void park(detail::ScenePatch& patch) {
    if (!patch.in_world) return;
    world.removeRigidBody(patch.body.get());
    patch.in_world = false;
  }
  void park(Patches& patches, std::size_t from = 0) {
    for (std::size_t i = from; i < patches.size(); ++i) park(*patches[i]);
  }
};

}  // namespace sdfc::physics
