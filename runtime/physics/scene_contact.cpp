// Collision with the scene (physics.collide_with_scene): before each step, a patch for each surface
// near each body (world_impl.h says why patches), from the SceneCollider's batched queries.
#include <algorithm>
#include <cmath>

#include "physics/world_impl.h"

namespace sdfc::physics {

using namespace detail;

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

}  // namespace sdfc::physics
