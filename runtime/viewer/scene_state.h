#pragma once
// What the viewer shows, without any GL: the last good scene file (its JSON and the validated
// scene), the panel's values on top of it, and compiling the two into a full shader. It is kept apart
// from the window so that reloading and recompiling can be tested without a display.
#include <array>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "driver.h"

namespace sdfc::viewer {

// One slider: a float or vec3 param (vec3 arrays get none). A uniform param reaches the shader as a
// uniform every frame; a static one is compiled in, so moving it recompiles.
struct ParamControl {
  std::string name;
  int components = 1;  // 1 or 3
  bool is_static = false;
  bool whole = false;  // static and feeding a count: the slider moves in whole numbers
  bool colour = false;  // a vec3 that feeds only colours: a colour picker instead of sliders
  std::array<double, 3> file_default{};  // a reload keeps a moved slider only while the file's default stays
  std::array<float, 3> value{};
  std::array<float, 3> slider_min{}, slider_max{};  // the param's bounds, or default +- a span where it has none
  std::array<double, 3> min{}, max{};               // the param's bounds (+-inf when none): values are kept inside
};

// The panel's render choices on top of the file's render block.
struct RenderChoices {
  MarchSettings march;
  RenderMode mode = RenderMode::Shaded;
  // Switching one off removes an effect the file enables; switching it on never adds one the file lacks.
  bool shadows = true, ambient_occlusion = true, fog = true;
  // Bounds culling and ray clipping (the render block's "cull"); off shows what they save.
  bool cull = true;
};

struct CompiledScene {
  std::string glsl;  // a complete glsl410 fragment shader
  std::vector<UniformInfo> uniforms;
  double compile_ms = 0;
};

class SceneState {
 public:
  // Reads and validates the file. On success this becomes the new file's state, keeping the panel
  // values of `previous` (may be null) that the edit did not touch; on failure *diagnostics holds
  // the errors and nothing changes. Warnings of a good file land in `warnings`.
  bool load(const std::string& path, const SceneState* previous, std::string* diagnostics);

  // The panel's values compiled into a full shader. False with *diagnostics when a static value is
  // invalid for a field it feeds, or when the compiler throws an InternalError.
  bool compile(CompiledScene& out, std::string* diagnostics) const;

  const std::string& path() const { return path_; }
  const Scene& scene() const { return scene_; }  // exactly as the file says
  const RenderSettings& file_render() const { return scene_.render_settings; }
  std::vector<ParamControl>& params() { return params_; }
  const std::vector<ParamControl>& params() const { return params_; }
  const ParamControl* find(const std::string& name) const;
  RenderChoices& choices() { return choices_; }
  const RenderChoices& choices() const { return choices_; }

  // The effects the file's render block enables: only these get a toggle.
  bool has_shadows() const { return file_render().shadows != Shadows::None; }
  bool has_soft_shadows() const { return file_render().shadows == Shadows::Soft; }
  bool has_ambient_occlusion() const { return file_render().ambient_occlusion; }
  bool has_fog() const { return file_render().fog; }

  std::string warnings;

 private:
  std::string path_;
  nlohmann::json doc_;  // kept so a moved static param can be validated like an edit of the file
  Scene scene_;
  std::vector<ParamControl> params_;
  RenderChoices choices_;
};

// Polls a file's modification time, at most once per interval.
class FileWatcher {
 public:
  // Records the current modification time: create it before reading the file, so that an edit made
  // while the file is read is still seen.
  FileWatcher(std::filesystem::path path, std::chrono::milliseconds interval);
  // True once per change of the modification time. A file that is missing for a while (editors that
  // save by rename) is no change until it is back.
  bool poll(std::chrono::steady_clock::time_point now);

 private:
  std::filesystem::path path_;
  std::chrono::milliseconds interval_;
  std::chrono::steady_clock::time_point next_{};
  std::filesystem::file_time_type seen_{};
  bool known_ = false;
};

}  // namespace sdfc::viewer
