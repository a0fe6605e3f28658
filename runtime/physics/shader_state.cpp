#include "physics/shader_state.h"

#include <algorithm>

#include "driver.h"

namespace sdfc::physics {

std::vector<UniformValues> shader_uniforms(const World& world, const std::vector<UniformInfo>& uniforms) {
  auto declared = [&](const std::string& name) {
    auto it = std::find_if(uniforms.begin(), uniforms.end(), [&](const UniformInfo& u) { return u.name == name; });
    return it == uniforms.end() ? nullptr : &*it;
  };
  std::vector<UniformValues> out;
  const std::string& balls = world.positions_param();
  if (world.settings().balls.param >= 0)
    if (const UniformInfo* array = declared(param_uniform_name(balls))) {
      std::vector<float> positions = world.positions_floats();
      std::vector<float> groups = instance_groups_for(uniforms, balls, positions);  // of the active ones
      const std::size_t active = std::min(positions.size() / 3, array->array_size);
      positions.resize(array->array_size * 3, 0.0f);  // the whole array uniform
      out.push_back({array->name, std::move(positions)});
      if (declared(param_count_uniform_name(balls))) out.push_back({param_count_uniform_name(balls), {static_cast<float>(active)}});
      if (!groups.empty()) out.push_back({param_groups_uniform_name(balls), std::move(groups)});
    }
  const std::vector<std::pair<int, Vec3d>> driven = world.driven_params();  // one per bound body, in order
  for (std::size_t i = 0; i < driven.size(); ++i) {
    const std::string name = param_uniform_name(world.settings().bodies[i].drives);
    const Vec3d& p = driven[i].second;
    if (declared(name)) out.push_back({name, {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])}});
  }
  return out;
}

std::vector<std::vector<double>> param_overrides(const World& world, std::size_t param_count) {
  std::vector<std::vector<double>> out(param_count);
  if (world.settings().balls.param >= 0) out.at(static_cast<std::size_t>(world.settings().balls.param)) = world.positions_doubles();
  for (const auto& [param, p] : world.driven_params()) out.at(static_cast<std::size_t>(param)) = {p[0], p[1], p[2]};
  return out;
}

}  // namespace sdfc::physics
