#include "viewer/scene_state.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace sdfc::viewer {

namespace {

bool same_march(const MarchSettings& a, const MarchSettings& b) {
  return a.max_steps == b.max_steps && a.epsilon == b.epsilon && a.epsilon_mode == b.epsilon_mode &&
         a.max_distance == b.max_distance && a.normals == b.normals && a.normal_step == b.normal_step &&
         a.step_scale == b.step_scale && a.method == b.method && a.relaxation == b.relaxation &&
         a.shadow_max_step == b.shadow_max_step && a.shadow_steps == b.shadow_steps &&
         a.shadow_epsilon == b.shadow_epsilon;
}

// Whether param `index` feeds a Count field anywhere: such a param is a whole number by validation,
// and a fractional slider value would only produce errors.
bool feeds_count(const Scene& scene, int index) {
  for (const auto& node : scene.nodes)
    for (std::size_t f = 0; f < node.kind->fields.size() && f < node.fields.size(); ++f) {
      FieldType t = node.kind->fields[f].type;
      if (t != FieldType::Count && t != FieldType::CountVec3) continue;
      for (const auto& s : node.fields[f].scalars)
        if (s.param == index) return true;
    }
  return false;
}

// Whether a vec3 param is a colour: it feeds a color node's colour or a node's color member
// (spec/nodes.md, "Colour"), and nothing else: the panel then shows a colour picker.
bool feeds_only_colours(const Scene& scene, int index) {
  bool colour = false, other = false;
  auto look = [&](const FieldValue& fv, bool is_colour) {
    bool uses = fv.vec_param == index;
    for (const auto& s : fv.scalars) uses = uses || s.param == index;
    if (uses) (is_colour ? colour : other) = true;
  };
  for (const auto& node : scene.nodes) {
    if (!node.kind) continue;
    for (std::size_t f = 0; f < node.kind->fields.size() && f < node.fields.size(); ++f)
      look(node.fields[f], node.kind->id == KindId::Color && node.kind->fields[f].name == "color");
    look(node.color, true);
  }
  return colour && !other;
}

ParamControl control_for(const Scene& scene, std::size_t index) {
  const Param& p = scene.params[index];
  ParamControl c;
  c.name = p.name;
  c.components = static_cast<int>(p.components());
  c.is_static = p.is_static;
  c.whole = p.is_static && feeds_count(scene, static_cast<int>(index));
  c.colour = p.type == ParamType::Vec3 && feeds_only_colours(scene, static_cast<int>(index));
  for (std::size_t i = 0; i < p.components(); ++i) {
    double d = p.default_value[i];
    double span = c.whole ? std::max(4.0, std::fabs(d)) : std::max(1.0, std::fabs(d));
    c.file_default[i] = d;
    c.value[i] = static_cast<float>(d);
    c.min[i] = p.min[i];
    c.max[i] = p.max[i];
    c.slider_min[i] = static_cast<float>(std::isfinite(p.min[i]) ? p.min[i] : d - span);
    c.slider_max[i] = static_cast<float>(std::isfinite(p.max[i]) ? p.max[i] : d + span);
  }
  return c;
}

// The value a static control gives its param, inside the param's bounds in double (a float just
// above a bound such as 0.1 would fail validation).
double static_value(const ParamControl& c, int i) {
  if (c.value[i] == static_cast<float>(c.file_default[i])) return c.file_default[i];
  return std::clamp(static_cast<double>(c.value[i]), c.min[i], c.max[i]);
}

bool moved(const ParamControl& c) {
  for (int i = 0; i < c.components; ++i)
    if (c.value[i] != static_cast<float>(c.file_default[i])) return true;
  return false;
}

}  // namespace

bool SceneState::load(const std::string& path, const SceneState* previous, std::string* diagnostics) {
  DiagnosticSink sink(path);
  std::string bytes;
  nlohmann::json doc;
  Scene scene;
  if (!read_file_bytes(path, bytes, sink) || !read_scene_json(bytes, sink, doc) || !validate_scene(doc, sink, scene)) {
    *diagnostics = sink.format_all();
    return false;
  }
  std::vector<ParamControl> params;
  for (std::size_t i = 0; i < scene.params.size(); ++i) {
    if (scene.params[i].type == ParamType::Vec3Array) continue;
    ParamControl c = control_for(scene, i);
    const ParamControl* old = previous ? previous->find(c.name) : nullptr;
    if (old && old->components == c.components && old->is_static == c.is_static && old->file_default == c.file_default)
      for (int k = 0; k < c.components; ++k)
        c.value[k] = std::clamp(old->value[k], static_cast<float>(c.min[k]), static_cast<float>(c.max[k]));
    params.push_back(c);
  }
  RenderChoices choices;
  choices.march = scene.render_settings.march;
  choices.cull = scene.render_settings.cull;
  if (previous) {
    if (same_march(previous->file_render().march, scene.render_settings.march)) choices.march = previous->choices_.march;
    choices.mode = previous->choices_.mode;
    choices.shadows = previous->choices_.shadows;
    choices.ambient_occlusion = previous->choices_.ambient_occlusion;
    choices.fog = previous->choices_.fog;
    if (previous->file_render().cull == scene.render_settings.cull) choices.cull = previous->choices_.cull;
  }
  path_ = path;
  doc_ = std::move(doc);
  scene_ = std::move(scene);
  params_ = std::move(params);
  choices_ = choices;
  warnings = sink.all().empty() ? "" : sink.format_all();
  return true;
}

const ParamControl* SceneState::find(const std::string& name) const {
  for (const auto& p : params_)
    if (p.name == name) return &p;
  return nullptr;
}

bool SceneState::compile(CompiledScene& out, std::string* diagnostics) const {
  auto start = std::chrono::steady_clock::now();
  Scene scene;
  bool any_moved = std::any_of(params_.begin(), params_.end(), [](const ParamControl& c) { return c.is_static && moved(c); });
  if (any_moved) {
    nlohmann::json doc = doc_;
    for (const auto& c : params_) {
      if (!c.is_static || !moved(c)) continue;
      nlohmann::json& slot = doc["params"][c.name]["default"];
      if (c.whole) slot = static_cast<long long>(std::llround(c.value[0]));
      else if (c.components == 1) slot = static_value(c, 0);
      else slot = nlohmann::json::array({static_value(c, 0), static_value(c, 1), static_value(c, 2)});
    }
    DiagnosticSink sink(path_);
    if (!validate_scene(doc, sink, scene)) {
      *diagnostics = "with the panel's static values:\n" + sink.format_all();
      return false;
    }
  } else {
    scene = scene_;
  }
  RenderSettings& r = scene.render_settings;
  r.march = choices_.march;
  if (!choices_.shadows) r.shadows = Shadows::None;
  if (!choices_.ambient_occlusion) r.ambient_occlusion = false;
  if (!choices_.fog) r.fog = false;
  r.cull = choices_.cull;
  CompileOptions options;
  options.target = Target::Glsl410;
  options.full_shader = true;
  options.mode = choices_.mode;
  try {
    CompileOutput compiled = compile_scene(scene, options, base_name(path_));
    out.glsl = std::move(compiled.glsl);
    out.uniforms = std::move(compiled.uniforms);
  } catch (const InternalError& e) {
    *diagnostics = e.what();
    return false;
  }
  out.compile_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return true;
}

FileWatcher::FileWatcher(std::filesystem::path path, std::chrono::milliseconds interval)
    : path_(std::move(path)), interval_(interval) {
  std::error_code ec;
  seen_ = std::filesystem::last_write_time(path_, ec);
  known_ = !ec;
}

bool FileWatcher::poll(std::chrono::steady_clock::time_point now) {
  if (now < next_) return false;
  next_ = now + interval_;
  std::error_code ec;
  auto t = std::filesystem::last_write_time(path_, ec);
  if (ec || (known_ && t == seen_)) return false;
  seen_ = t;
  known_ = true;
  return true;
}

}  // namespace sdfc::viewer
