#pragma once
// The scene as an obstacle for the physics runtime: the static geometry (the scene's field without
// the shapes the bodies drive, passes/without_params.cpp), its distance and exact gradient at body
// centres in double (the CPU evaluator on dual numbers), in one batch per step, and the surfaces
// each body touches (one plane per surface, found by probing: touching() below). World turns each
// surface into a contact for Bullet (world.cpp); this file knows nothing of Bullet.
#include <array>
#include <memory>
#include <utility>
#include <vector>

#include "catalogue/bounds.h"
#include "scene/scene.h"

namespace sdfc::physics {

class SceneCollider {
 public:
  // `driven`: the param indices the bodies write (their shapes are not obstacles).
  SceneCollider(const Scene& scene, const std::vector<int>& driven);
  // The other params' values (index by param; an empty entry: its default), as a GUI sets them; the
  // field is rebuilt only when they change. The bounds need no rebuild: they hold over each param's
  // whole [min, max], where every value must lie (an animated param's too).
  void set_param_values(const std::vector<std::vector<double>>& values);
  // The scene's clock: params with "animate" take their value at t seconds (Param::value_at, the
  // formula the shaders and the CPU renderer use), whatever set_param_values gave them. Only the
  // animated params the static geometry reads count: a scene whose animation moves nothing the
  // bodies collide with never rebuilds its field here.
  void set_time(double t);
  bool animated() const { return !animated_.empty(); }
  ~SceneCollider();
  SceneCollider(const SceneCollider&) = delete;
  SceneCollider& operator=(const SceneCollider&) = delete;

  struct Sample {
    double distance = 0;               // a lower bound on the distance to the static surface (d / L)
    std::array<double, 3> normal{0, 1, 0};  // the unit gradient: the way out
    bool finite = true;                // false: the distance or gradient was NaN or infinite
    bool has_normal = true;            // false: the gradient vanished (a medial point); `normal` is a fallback
  };
  // Distance and normal at each centre, evaluated together. Counts the queries.
  void query(const std::vector<std::array<double, 3>>& centres, std::vector<Sample>& out);

  // The surfaces a body touches, for its contact patches. A surface is a plane: its unit normal (the
  // way out) and the centre's signed distance to it.
  static constexpr std::size_t kMaxSurfaces = 4;
  struct Body {
    std::array<double, 3> centre;
    double radius, reach;  // a surface matters when distance - radius <= reach
    // The normals of the surfaces the body touched in the last step (the first kept where it touched
    // none): the first probes look along them, in the same batch as the centres, and the first is
    // the fallback where the gradient vanishes.
    std::array<std::array<double, 3>, kMaxSurfaces> last{{{0, 1, 0}}};
    std::size_t last_count = 1;
  };
  struct Surface {
    std::array<double, 3> normal;
    double distance;
  };
  struct Touch {
    bool finite = true;  // false: NaN or infinity at the centre (World resets the body)
    std::size_t count = 0;  // surfaces within reach, the nearest first; 0: none
    std::array<Surface, kMaxSurfaces> surfaces{};
  };
  // One batch: each centre (counted in queries()) and a probe beside it along each last normal
  // (counted in probes()); then one batch a round for bodies that found a new surface, or whose
  // nearest surface turned more than 5 degrees since the last step.
  void touching(const std::vector<Body>& bodies, std::vector<Touch>& out);

  // Whether a body of radius r at p can be within `reach` of the static surface: false when p is
  // farther than r + reach from the static geometry's bounds (no query needed), or there is none.
  bool may_touch(const std::array<double, 3>& p, double r, double reach) const;
  bool empty() const { return bounds_.empty; }
  double lipschitz() const { return lipschitz_; }
  long long queries() const { return queries_; }
  long long probes() const { return probes_; }

 private:
  void rebuild();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::vector<double>> given_;   // from set_param_values
  std::vector<std::vector<double>> values_;  // what the evaluator was built with
  std::vector<std::pair<std::size_t, Param>> animated_;  // the animated params the static field reads
  double time_ = 0;
  Bounds bounds_;
  double lipschitz_ = 1.0;
  long long queries_ = 0;
  long long probes_ = 0;
};

}  // namespace sdfc::physics
