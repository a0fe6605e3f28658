#pragma once
// The scene as an obstacle for the physics runtime: the static geometry (the scene's field without
// the shapes the bodies drive, passes/without_params.cpp), its distance and exact gradient at body
// centres in double (the CPU evaluator on dual numbers), in one batch per step. World turns each
// answer into a contact for Bullet (world.cpp); this file knows nothing of Bullet.
#include <array>
#include <memory>
#include <vector>

#include "catalogue/bounds.h"
#include "scene/scene.h"

namespace sdfc::physics {

class SceneCollider {
 public:
  // `driven`: the param indices the bodies write (their shapes are not obstacles).
  SceneCollider(const Scene& scene, const std::vector<int>& driven);
  // The other params' values (index by param; an empty entry: its default), as a GUI or time sets
  // them; the field is rebuilt only when they change. The bounds need no rebuild: they hold over
  // each param's whole [min, max], where every value must lie.
  void set_param_values(const std::vector<std::vector<double>>& values);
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

  // Whether a body of radius r at p can be within `reach` of the static surface: false when p is
  // farther than r + reach from the static geometry's bounds (no query needed), or there is none.
  bool may_touch(const std::array<double, 3>& p, double r, double reach) const;
  bool empty() const { return bounds_.empty; }
  double lipschitz() const { return lipschitz_; }
  long long queries() const { return queries_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::vector<double>> values_;  // what the evaluator was built with
  Bounds bounds_;
  double lipschitz_ = 1.0;
  long long queries_ = 0;
};

}  // namespace sdfc::physics
