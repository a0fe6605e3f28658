#include "scene/physics_settings.h"

#include <algorithm>

#include <cmath>

#include "scene/json_checks.h"
#include "scene/scene.h"
#include "support/float_format.h"

namespace sdfc {

namespace {

using json = nlohmann::json;

// What a ball and a body share: how they collide and how heavy they are.
template <typename Body>
void read_contact(DiagnosticSink& sink, const json& obj, const std::string& ptr, Body& body) {
  read_number(sink, obj, ptr, "radius", body.radius, 0, 100, true);
  read_number(sink, obj, ptr, "restitution", body.restitution, 0, 1);
  read_number(sink, obj, ptr, "friction", body.friction, 0, 10);
  read_number(sink, obj, ptr, "mass", body.mass, 0, 1e6, true);
}

// The physics block's fields, at `ptr`: an object.
void read_physics_fields(const json& block, const std::string& ptr, const std::vector<Param>& params,
                         DiagnosticSink& sink, PhysicsSettings& out, const std::set<std::string>& invalid_params) {
  report_unknown_keys(sink, block, ptr, {"gravity", "time_step", "max_steps_per_advance", "box", "collide_with_scene", "balls", "bodies"});
  // A block simulates something: balls, or at least one body.
  if (!block.contains("balls") && !(block.contains("bodies") && !(block["bodies"].is_array() && block["bodies"].empty())))
    sink.error(ptr, "the physics block has no balls and no bodies", "\"balls\", or \"bodies\" with at least one body");
  read_triple(sink, block, ptr, "gravity", out.gravity, -1000, 1000);
  read_number(sink, block, ptr, "time_step", out.time_step, 0, 0.1, true);
  read_integer(sink, block, ptr, "max_steps_per_advance", out.max_steps_per_advance, 1, 1000, QuoteValue::Shortest);
  read_boolean(sink, block, ptr, "collide_with_scene", out.collide_with_scene, QuoteValue::Shortest,
               "true (bodies collide with the scene's static geometry) or false (the default: the box's walls only)");
  bool box_ok = true;
  if (read_object(sink, block, ptr, "box")) {
    const std::string bp = ptr + "/box";
    report_unknown_keys(sink, block["box"], bp, {"min", "max"});
    box_ok &= read_triple(sink, block["box"], bp, "min", out.box.min, -1e4, 1e4);
    box_ok &= read_triple(sink, block["box"], bp, "max", out.box.max, -1e4, 1e4);
    if (box_ok)
      for (int i = 0; i < 3; ++i)
        if (!(out.box.min[i] < out.box.max[i])) {
          sink.error(bp, "the box's min is not below its max on the " + std::string(1, "xyz"[i]) + " axis",
                     "min < max on every axis");
          box_ok = false;
          break;
        }
  } else if (block.contains("box")) {
    box_ok = false;
  }
  if (read_object(sink, block, ptr, "balls")) {
    const auto& b = block["balls"];
    const std::string bp = ptr + "/balls";
    auto& balls = out.balls;
    report_unknown_keys(sink, b, bp, {"positions", "count", "radius", "restitution", "friction", "mass"});
    if (!b.contains("positions")) {
      sink.error(bp, "balls have no \"positions\"", "\"positions\": the name of a vec3_array param");
    } else if (!b["positions"].is_string()) {
      sink.error(bp + "/positions", "positions is not a string", "the name of a vec3_array param");
    } else {
      balls.positions = b["positions"].get<std::string>();
      std::vector<std::string> arrays;
      for (std::size_t i = 0; i < params.size(); ++i) {
        if (params[i].type == ParamType::Vec3Array) arrays.push_back(params[i].name);
        if (params[i].name == balls.positions) balls.param = static_cast<int>(i);
      }
      if (balls.param < 0 && invalid_params.count(balls.positions)) {
        // The param's own error says what is wrong with it.
      } else if (balls.param < 0) {
        std::string hint = did_you_mean(balls.positions, arrays);
        sink.error(bp + "/positions", "no param named \"" + balls.positions + "\"" + (hint.empty() ? "" : "; did you mean \"" + hint + "\"?"),
                   "the name of a vec3_array param");
      } else {
        const Param& p = params[static_cast<std::size_t>(balls.param)];
        if (p.type != ParamType::Vec3Array) {
          sink.error(bp + "/positions", "param \"" + balls.positions + "\" is a " + param_type_name(p.type) + ", not a vec3_array",
                     "the name of a vec3_array param");
          balls.param = -1;
        } else if (p.is_static) {
          sink.error(bp + "/positions", "param \"" + balls.positions + "\" is static, so nothing can drive it",
                     "a vec3_array param that is not static");
          balls.param = -1;
        } else {
          balls.max_count = static_cast<int>(p.max_count);
          balls.count = std::min(balls.max_count, static_cast<int>(p.default_value.size() / 3));
        }
      }
    }
    read_integer(sink, b, bp, "count", balls.count, 0, balls.param >= 0 ? balls.max_count : 1000000, QuoteValue::Shortest,
                 balls.param >= 0 ? " (the max_count of \"" + balls.positions + "\")" : "");
    read_contact(sink, b, bp, balls);
    if (box_ok)
      for (int i = 0; i < 3; ++i)
        if (2 * balls.radius >= out.box.max[i] - out.box.min[i]) {
          sink.error(bp + "/radius", "a ball of radius " + shortest_double(balls.radius) + " does not fit in the box on the " +
                                         std::string(1, "xyz"[i]) + " axis",
                     "a radius below half the box's smallest side");
          break;
        }
  }
  if (block.contains("bodies")) {
    const auto& list = block["bodies"];
    const std::string lp = ptr + "/bodies";
    if (!list.is_array() || list.size() > 64) {
      sink.error(lp, "bodies is not an array of at most 64 bodies", "[{\"drives\": NAME, \"radius\": 0.5}]");
    } else {
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string bp = pointer_join(lp, i);
        const auto& b = list[i];
        if (!b.is_object()) {
          sink.error(bp, "a body is not an object", "{\"drives\": NAME, \"radius\": 0.5}");
          continue;
        }
        report_unknown_keys(sink, b, bp, {"drives", "radius", "restitution", "friction", "mass"});
        BodySettings body;
        if (!b.contains("drives") || !b["drives"].is_string()) {
          sink.error(bp, "a body needs \"drives\": the name of a vec3 param", "the name of a vec3 param that is not static");
          continue;
        }
        body.drives = b["drives"].get<std::string>();
        std::vector<std::string> vec3s;
        for (std::size_t k = 0; k < params.size(); ++k) {
          if (params[k].type == ParamType::Vec3) vec3s.push_back(params[k].name);
          if (params[k].name == body.drives) body.param = static_cast<int>(k);
        }
        if (body.param < 0 && invalid_params.count(body.drives)) continue;  // reported with the param
        if (body.param < 0 || params[static_cast<std::size_t>(body.param)].type != ParamType::Vec3 ||
            params[static_cast<std::size_t>(body.param)].is_static) {
          std::string hint = did_you_mean(body.drives, vec3s);
          sink.error(bp + "/drives", "\"" + body.drives + "\" is not a vec3 param that can be driven" +
                                         (hint.empty() ? "" : "; did you mean \"" + hint + "\"?"),
                     "the name of a vec3 param that is not static");
          continue;
        }
        read_contact(sink, b, bp, body);
        const auto& def = params[static_cast<std::size_t>(body.param)].default_value;
        bool fits = true;
        for (int a = 0; a < 3; ++a) {
          if (2 * body.radius >= out.box.max[a] - out.box.min[a]) fits = false;
          body.start[a] = std::clamp(def[static_cast<std::size_t>(a)], out.box.min[a] + body.radius, out.box.max[a] - body.radius);
        }
        if (!fits) {
          sink.error(bp + "/radius", "a body of radius " + shortest_double(body.radius) + " does not fit in the box",
                     "a radius below half the box's smallest side");
          continue;
        }
        // The body can go anywhere in the box, so the param must accept every such position: its
        // range was what the validator checked its uses against.
        const Param& driven = params[static_cast<std::size_t>(body.param)];
        bool covered = true;
        for (int a = 0; a < 3; ++a)
          covered &= driven.min[static_cast<std::size_t>(a)] <= out.box.min[a] + body.radius &&
                     driven.max[static_cast<std::size_t>(a)] >= out.box.max[a] - body.radius;
        if (!covered) {
          sink.error(bp + "/drives", "param \"" + body.drives + "\"'s range does not cover the box the body moves in",
                     "a min and max that include the box (less the body's radius) on every axis");
          continue;
        }
        out.bodies.push_back(body);
      }
    }
  }
  out.enabled = out.balls.param >= 0 || !out.bodies.empty();
}

}  // namespace

bool read_physics_settings(const json& block, const std::vector<Param>& params, DiagnosticSink& sink,
                           PhysicsSettings& out, const std::set<std::string>& invalid_params) {
  return read_settings_block(block, sink, "physics", "an object with gravity, time_step, box and balls",
                             [&](const std::string& ptr) { read_physics_fields(block, ptr, params, sink, out, invalid_params); });
}

}  // namespace sdfc
