#include "scene/render_settings.h"

#include <cfloat>
#include <cmath>

#include "scene/json_checks.h"
#include "support/float_format.h"

namespace sdfc {

namespace {

class Reader {
 public:
  Reader(DiagnosticSink& sink) : sink_(sink) {}

  void keys(const nlohmann::json& obj, const std::string& ptr, const std::vector<std::string>& allowed) {
    report_unknown_keys(sink_, obj, ptr, allowed, "");
  }

  void number(const nlohmann::json& obj, const std::string& ptr, const char* key, double& out, double lo, double hi,
              bool lo_open = false) {
    read_number(sink_, obj, ptr, key, out, lo, hi, lo_open);
  }

  void integer(const nlohmann::json& obj, const std::string& ptr, const char* key, int& out, int lo, int hi) {
    if (!obj.contains(key)) return;
    const auto& j = obj[key];
    if (!j.is_number_integer() || j.get<long long>() < lo || j.get<long long>() > hi) {
      sink_.error(pointer_join(ptr, key), std::string(key) + " " + j.dump() + " is not allowed",
                  "a whole number from " + std::to_string(lo) + " to " + std::to_string(hi));
      return;
    }
    out = static_cast<int>(j.get<long long>());
  }

  void triple(const nlohmann::json& obj, const std::string& ptr, const char* key, std::array<double, 3>& out, double lo,
              double hi) {
    read_triple(sink_, obj, ptr, key, out, lo, hi);
  }

  template <typename E>
  void choice(const nlohmann::json& obj, const std::string& ptr, const char* key, E& out,
              const std::vector<std::pair<std::string, E>>& options) {
    if (!obj.contains(key)) return;
    std::vector<std::string> names;
    for (const auto& [n, _] : options) names.push_back(n);
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    const auto& j = obj[key];
    if (j.is_string()) {
      for (const auto& [n, e] : options)
        if (n == j.get<std::string>()) {
          out = e;
          return;
        }
      std::string hint = did_you_mean(j.get<std::string>(), names);
      sink_.error(pointer_join(ptr, key), "unknown " + std::string(key) + " " + j.dump() + (hint.empty() ? "" : "; did you mean \"" + hint + "\"?"),
                  "one of " + list);
      return;
    }
    sink_.error(pointer_join(ptr, key), std::string(key) + " is not a string", "one of " + list);
  }

  bool object(const nlohmann::json& obj, const std::string& ptr, const char* key) { return read_object(sink_, obj, ptr, key); }

 private:
  DiagnosticSink& sink_;
};

bool is_zero(const Xyz& v) { return v[0] == 0 && v[1] == 0 && v[2] == 0; }

}  // namespace

bool read_render_settings(const nlohmann::json& block, DiagnosticSink& sink, RenderSettings& out) {
  std::size_t errors_before = sink.error_count();
  if (block.is_null()) return true;
  const std::string ptr = "/render";
  if (!block.is_object()) {
    sink.error(ptr, "\"render\" is not an object", "an object with camera, shading, lights, effects and march settings");
    return false;
  }
  Reader r(sink);
  r.keys(block, ptr, {"camera", "shading", "lights", "ambient", "shadows", "shadow_softness", "ambient_occlusion", "fog",
                      "background", "march", "cull"});
  const double big = 1e6;
  if (r.object(block, ptr, "camera")) {
    const auto& c = block["camera"];
    std::string cp = ptr + "/camera";
    r.keys(c, cp, {"position", "target", "fov"});
    r.triple(c, cp, "position", out.camera_position, -big, big);
    r.triple(c, cp, "target", out.camera_target, -big, big);
    r.number(c, cp, "fov", out.fov, 1, 179);
    if (out.camera_position == out.camera_target)
      sink.error(cp, "the camera position and target are the same point", "a target away from the position");
  }
  r.choice(block, ptr, "shading", out.shading, {{"normals", Shading::Normals}, {"lit", Shading::Lit}});
  if (block.contains("lights")) {
    const auto& l = block["lights"];
    if (!l.is_array() || l.size() > 4) {
      sink.error(ptr + "/lights", "lights is not an array of at most 4 lights", "[{\"direction\": [x, y, z], \"color\": [r, g, b], \"intensity\": 1}]");
    } else {
      if (out.shading != Shading::Lit && !l.empty())
        sink.error(ptr + "/lights", "lights are given but shading is not \"lit\"", "set \"shading\": \"lit\", or remove the lights");
      for (std::size_t i = 0; i < l.size(); ++i) {
        std::string lp = pointer_join(ptr + "/lights", i);
        if (!l[i].is_object()) {
          sink.error(lp, "a light is not an object", "{\"direction\": [x, y, z], \"color\": [r, g, b], \"intensity\": 1}");
          continue;
        }
        Light light;
        r.keys(l[i], lp, {"direction", "color", "intensity"});
        r.triple(l[i], lp, "direction", light.direction, -big, big);
        r.triple(l[i], lp, "color", light.color, 0, 1);
        r.number(l[i], lp, "intensity", light.intensity, 0, 100);
        if (is_zero(light.direction)) sink.error(pointer_join(lp, "direction"), "light direction is zero", "a non-zero vector towards the light");
        out.lights.push_back(light);
      }
    }
  }
  r.number(block, ptr, "ambient", out.ambient, 0, 1);
  r.choice(block, ptr, "shadows", out.shadows, {{"none", Shadows::None}, {"hard", Shadows::Hard}, {"soft", Shadows::Soft}});
  r.number(block, ptr, "shadow_softness", out.shadow_softness, 0, 1000, true);
  if (block.contains("ambient_occlusion")) {
    if (!block["ambient_occlusion"].is_boolean()) sink.error(ptr + "/ambient_occlusion", "ambient_occlusion is not a boolean", "true or false");
    else out.ambient_occlusion = block["ambient_occlusion"].get<bool>();
  }
  if (block.contains("cull")) {
    if (!block["cull"].is_boolean()) sink.error(ptr + "/cull", "cull is not a boolean", "true (the default) or false");
    else out.cull = block["cull"].get<bool>();
  }
  if ((out.shadows != Shadows::None || out.ambient_occlusion) && out.shading != Shading::Lit)
    sink.error(ptr, "shadows and ambient occlusion need \"shading\": \"lit\"", "lit shading, or no shadows and no ambient occlusion");
  if (r.object(block, ptr, "fog")) {
    out.fog = true;
    std::string fp = ptr + "/fog";
    r.keys(block["fog"], fp, {"density", "color"});
    r.number(block["fog"], fp, "density", out.fog_density, 0, 10, true);
    r.triple(block["fog"], fp, "color", out.fog_color, 0, 1);
  }
  if (block.contains("background")) {
    const auto& b = block["background"];
    if (b.is_array()) {
      r.triple(block, ptr, "background", out.background_top, 0, 1);
      out.background_bottom = out.background_top;
    } else if (b.is_object()) {
      r.keys(b, ptr + "/background", {"top", "bottom"});
      r.triple(b, ptr + "/background", "top", out.background_top, 0, 1);
      r.triple(b, ptr + "/background", "bottom", out.background_bottom, 0, 1);
    } else {
      sink.error(ptr + "/background", "background is neither a colour nor a gradient", "[r, g, b] or {\"top\": [r, g, b], \"bottom\": [r, g, b]}");
    }
  }
  if (r.object(block, ptr, "march")) {
    const auto& m = block["march"];
    std::string mp = ptr + "/march";
    r.keys(m, mp, {"max_steps", "epsilon", "epsilon_mode", "max_distance", "normals", "normal_step", "step_scale", "method", "relaxation",
                   "shadow_max_step", "shadow_steps", "shadow_epsilon"});
    r.integer(m, mp, "max_steps", out.march.max_steps, 1, 100000);
    r.number(m, mp, "epsilon", out.march.epsilon, 0, 1, true);
    r.choice(m, mp, "epsilon_mode", out.march.epsilon_mode, {{"absolute", EpsilonMode::Absolute}, {"relative", EpsilonMode::Relative}});
    r.number(m, mp, "max_distance", out.march.max_distance, 0, 1e5, true);
    r.choice(m, mp, "normals", out.march.normals,
             {{"forward", NormalMethod::Forward}, {"central", NormalMethod::Central}, {"tetrahedral", NormalMethod::Tetrahedral}});
    r.number(m, mp, "normal_step", out.march.normal_step, 0, 1, true);
    r.number(m, mp, "step_scale", out.march.step_scale, 0, 2, true);
    r.choice(m, mp, "method", out.march.method, {{"sphere", MarchMethod::Sphere}, {"relaxed", MarchMethod::Relaxed}});
    r.number(m, mp, "relaxation", out.march.relaxation, 1, 2, true);
    r.number(m, mp, "shadow_max_step", out.march.shadow_max_step, 0.01, 1e5);
    r.integer(m, mp, "shadow_steps", out.march.shadow_steps, 1, 100000);
    r.number(m, mp, "shadow_epsilon", out.march.shadow_epsilon, 0, 1, true);
    if (m.contains("shadow_epsilon") && out.shadows != Shadows::Hard)
      sink.warning(mp + "/shadow_epsilon", "shadow_epsilon has an effect only with \"shadows\": \"hard\"", "\"shadows\": \"hard\"");
    if (m.contains("relaxation") && out.march.method != MarchMethod::Relaxed)
      sink.warning(mp + "/relaxation", "relaxation has no effect with \"method\": \"sphere\"", "\"method\": \"relaxed\"");
  }
  if (out.shading == Shading::Lit && out.lights.empty()) out.lights.push_back(Light{});
  return sink.error_count() == errors_before;
}

}  // namespace sdfc
