#include "scene/render_settings.h"

#include <cfloat>
#include <cmath>

#include "scene/json_checks.h"
#include "support/float_format.h"

namespace sdfc {

namespace {

// An optional string field naming one of `options`.
template <typename E>
void read_choice(DiagnosticSink& sink, const nlohmann::json& obj, const std::string& ptr, const char* key, E& out,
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
    sink.error(pointer_join(ptr, key), "unknown " + std::string(key) + " " + j.dump() + (hint.empty() ? "" : "; did you mean \"" + hint + "\"?"),
               "one of " + list);
    return;
  }
  sink.error(pointer_join(ptr, key), std::string(key) + " is not a string", "one of " + list);
}

bool is_zero(const Xyz& v) { return v[0] == 0 && v[1] == 0 && v[2] == 0; }

// The render block's fields, at `ptr`: an object.
void read_render_fields(const nlohmann::json& block, const std::string& ptr, DiagnosticSink& sink, RenderSettings& out) {
  report_unknown_keys(sink, block, ptr, {"camera", "shading", "lights", "ambient", "shadows", "shadow_softness",
                                         "ambient_occlusion", "fog", "background", "march", "cull"});
  const double big = 1e6;
  if (read_object(sink, block, ptr, "camera")) {
    const auto& c = block["camera"];
    std::string cp = ptr + "/camera";
    report_unknown_keys(sink, c, cp, {"position", "target", "fov"});
    read_triple(sink, c, cp, "position", out.camera_position, -big, big);
    read_triple(sink, c, cp, "target", out.camera_target, -big, big);
    read_number(sink, c, cp, "fov", out.fov, 1, 179);
    if (out.camera_position == out.camera_target)
      sink.error(cp, "the camera position and target are the same point", "a target away from the position");
  }
  read_choice(sink, block, ptr, "shading", out.shading, {{"normals", Shading::Normals}, {"lit", Shading::Lit}});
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
        report_unknown_keys(sink, l[i], lp, {"direction", "color", "intensity"});
        read_triple(sink, l[i], lp, "direction", light.direction, -big, big);
        read_triple(sink, l[i], lp, "color", light.color, 0, 1);
        read_number(sink, l[i], lp, "intensity", light.intensity, 0, 100);
        if (is_zero(light.direction)) sink.error(pointer_join(lp, "direction"), "light direction is zero", "a non-zero vector towards the light");
        out.lights.push_back(light);
      }
    }
  }
  read_number(sink, block, ptr, "ambient", out.ambient, 0, 1);
  read_choice(sink, block, ptr, "shadows", out.shadows, {{"none", Shadows::None}, {"hard", Shadows::Hard}, {"soft", Shadows::Soft}});
  read_number(sink, block, ptr, "shadow_softness", out.shadow_softness, 0, 1000, true);
  read_boolean(sink, block, ptr, "ambient_occlusion", out.ambient_occlusion, QuoteValue::None, "true or false");
  read_boolean(sink, block, ptr, "cull", out.cull, QuoteValue::None, "true (the default) or false");
  if ((out.shadows != Shadows::None || out.ambient_occlusion) && out.shading != Shading::Lit)
    sink.error(ptr, "shadows and ambient occlusion need \"shading\": \"lit\"", "lit shading, or no shadows and no ambient occlusion");
  if (read_object(sink, block, ptr, "fog")) {
    out.fog = true;
    std::string fp = ptr + "/fog";
    report_unknown_keys(sink, block["fog"], fp, {"density", "color"});
    read_number(sink, block["fog"], fp, "density", out.fog_density, 0, 10, true);
    read_triple(sink, block["fog"], fp, "color", out.fog_color, 0, 1);
  }
  if (block.contains("background")) {
    const auto& b = block["background"];
    if (b.is_array()) {
      read_triple(sink, block, ptr, "background", out.background_top, 0, 1);
      out.background_bottom = out.background_top;
    } else if (b.is_object()) {
      report_unknown_keys(sink, b, ptr + "/background", {"top", "bottom"});
      read_triple(sink, b, ptr + "/background", "top", out.background_top, 0, 1);
      read_triple(sink, b, ptr + "/background", "bottom", out.background_bottom, 0, 1);
    } else {
      sink.error(ptr + "/background", "background is neither a colour nor a gradient", "[r, g, b] or {\"top\": [r, g, b], \"bottom\": [r, g, b]}");
    }
  }
  if (read_object(sink, block, ptr, "march")) {
    const auto& m = block["march"];
    std::string mp = ptr + "/march";
    report_unknown_keys(sink, m, mp, {"max_steps", "epsilon", "epsilon_mode", "max_distance", "normals", "normal_step",
                                      "step_scale", "method", "relaxation", "shadow_max_step", "shadow_steps", "shadow_epsilon"});
    read_integer(sink, m, mp, "max_steps", out.march.max_steps, 1, 100000, QuoteValue::Json);
    read_number(sink, m, mp, "epsilon", out.march.epsilon, 0, 1, true);
    read_choice(sink, m, mp, "epsilon_mode", out.march.epsilon_mode, {{"absolute", EpsilonMode::Absolute}, {"relative", EpsilonMode::Relative}});
    read_number(sink, m, mp, "max_distance", out.march.max_distance, 0, 1e5, true);
    read_choice(sink, m, mp, "normals", out.march.normals,
             {{"forward", NormalMethod::Forward}, {"central", NormalMethod::Central}, {"tetrahedral", NormalMethod::Tetrahedral}});
    read_number(sink, m, mp, "normal_step", out.march.normal_step, 0, 1, true);
    read_number(sink, m, mp, "step_scale", out.march.step_scale, 0, 2, true);
    read_choice(sink, m, mp, "method", out.march.method, {{"sphere", MarchMethod::Sphere}, {"relaxed", MarchMethod::Relaxed}});
    read_number(sink, m, mp, "relaxation", out.march.relaxation, 1, 2, true);
    read_number(sink, m, mp, "shadow_max_step", out.march.shadow_max_step, 0.01, 1e5);
    read_integer(sink, m, mp, "shadow_steps", out.march.shadow_steps, 1, 100000, QuoteValue::Json);
    read_number(sink, m, mp, "shadow_epsilon", out.march.shadow_epsilon, 0, 1, true);
    if (m.contains("shadow_epsilon") && out.shadows != Shadows::Hard)
      sink.warning(mp + "/shadow_epsilon", "shadow_epsilon has an effect only with \"shadows\": \"hard\"", "\"shadows\": \"hard\"");
    if (m.contains("relaxation") && out.march.method != MarchMethod::Relaxed)
      sink.warning(mp + "/relaxation", "relaxation has no effect with \"method\": \"sphere\"", "\"method\": \"relaxed\"");
  }
  if (out.shading == Shading::Lit && out.lights.empty()) out.lights.push_back(Light{});
}

}  // namespace

bool read_render_settings(const nlohmann::json& block, DiagnosticSink& sink, RenderSettings& out) {
  return read_settings_block(block, sink, "render", "an object with camera, shading, lights, effects and march settings",
                             [&](const std::string& ptr) { read_render_fields(block, ptr, sink, out); });
}

}  // namespace sdfc
