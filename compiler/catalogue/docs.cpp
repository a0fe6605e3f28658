#include "catalogue/docs.h"

#include "catalogue/catalogue.h"
#include "support/float_format.h"

namespace sdfc {

namespace {

std::string field_summary(const FieldSpec& f) {
  std::string s = "`" + f.name + "` " + field_type_name(f.type);
  if (f.type == FieldType::Enum) {
    std::string list;
    for (const auto& c : f.choices) list += (list.empty() ? "" : "\\|") + c;
    s += " (" + list + ")";
  }
  if ((f.type == FieldType::Float || f.type == FieldType::Vec3 || f.type == FieldType::Count ||
       f.type == FieldType::CountVec3) &&
      f.range.describe() != "any finite float") {
    std::string r = f.range.describe();
    s += ", " + r.substr(std::string("must be ").size());
  }
  if (f.type == FieldType::NodeList) s += ", at least " + std::to_string(f.min_children);
  if (!f.required) {
    if (!f.default_value.empty()) {
      s += ", default ";
      if (f.default_value.size() == 1) s += shortest_double(f.default_value[0]);
      else {
        s += "[";
        for (std::size_t i = 0; i < f.default_value.size(); ++i) s += (i ? ", " : "") + shortest_double(f.default_value[i]);
        s += "]";
      }
    } else if (!f.default_choice.empty()) {
      s += ", default " + f.default_choice;
    } else {
      s += ", optional";
    }
  }
  return s;
}

std::string escape_cell(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else out += c;
  }
  return out;
}

}  // namespace

std::string catalogue_markdown() {
  std::string out = "| op | category | fields | distance | exactness | Lipschitz | bounds |\n|---|---|---|---|---|---|---|\n";
  for (const auto& k : catalogue()) {
    std::string fields;
    for (const auto& f : k.fields) fields += (fields.empty() ? "" : "<br>") + field_summary(f);
    std::string exact = exactness_name(k.exactness);
    if (!k.exactness_note.empty()) exact += ": " + k.exactness_note;
    bool has_children = false;
    for (const auto& f : k.fields) has_children |= f.type == FieldType::Node || f.type == FieldType::NodeList;
    std::string lipschitz = shortest_double(k.lipschitz_factor) + (has_children ? " × children's" : "");
    out += "| `" + k.op + "` | " + category_name(k.category) + " | " + fields + " | " + escape_cell(k.summary) +
           ": `" + escape_cell(k.formula) + "` | " + escape_cell(exact) + " | " + lipschitz + " | " +
           escape_cell(k.bounds_doc.empty() ? "expanded before bounds are computed" : k.bounds_doc) + " |\n";
  }
  return out;
}

std::string catalogue_text() {
  std::string out;
  for (const auto& k : catalogue()) {
    out += k.op + " (" + category_name(k.category) + "): " + k.summary + "\n";
    for (const auto& f : k.fields) {
      std::string s = field_summary(f);
      std::string plain;
      for (char c : s)
        if (c != '`' && c != '\\') plain += c;
      out += "    " + plain + "\n";
    }
  }
  return out;
}

namespace {

nlohmann::json number_in(double lo, double hi, const char* doc) {
  return {{"type", "number"}, {"minimum", lo}, {"maximum", hi}, {"description", doc}};
}
// A number in (lo, hi]: the render and physics readers' lo_open bounds (scene/render_settings.cpp).
nlohmann::json number_above(double lo, double hi, const char* doc) {
  return {{"type", "number"}, {"exclusiveMinimum", lo}, {"maximum", hi}, {"description", doc}};
}
nlohmann::json triple(const char* doc) {
  return {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 3}, {"maxItems", 3}, {"description", doc}};
}
nlohmann::json object_of(nlohmann::json props, const char* doc) {
  return {{"type", "object"}, {"additionalProperties", false}, {"properties", std::move(props)}, {"description", doc}};
}

// The render and physics blocks (spec/scene-format.md); their readers in compiler/scene/ are the
// authority on ranges, this is for editor completion.
nlohmann::json render_schema() {
  using nlohmann::json;
  json colour = triple("red, green, blue in [0, 1]");
  return object_of(
      {{"camera", object_of({{"position", triple("camera position")}, {"target", triple("point looked at")},
                             {"fov", number_in(1, 179, "vertical field of view, degrees")}},
                            "the camera")},
       {"shading", {{"enum", {"normals", "lit"}}}},
       {"lights", {{"type", "array"}, {"maxItems", 4},
                   {"items", object_of({{"direction", triple("towards the light")}, {"color", colour},
                                        {"intensity", number_in(0, 100, "light intensity")}},
                                       "a directional light")}}},
       {"ambient", number_in(0, 1, "ambient light")},
       {"shadows", {{"enum", {"none", "hard", "soft"}}}},
       {"shadow_softness", {{"type", "number"}, {"exclusiveMinimum", 0}, {"description", "soft shadows: larger is sharper"}}},
       {"ambient_occlusion", {{"type", "boolean"}}},
       {"cull", {{"type", "boolean"}, {"description", "bounds culling and ray clipping (default true)"}}},
       {"fog", object_of({{"density", number_above(0, 10, "fog density")}, {"color", colour}}, "exponential fog")},
       {"background", {{"anyOf", {colour, object_of({{"top", colour}, {"bottom", colour}}, "a vertical gradient")}}}},
       {"march", object_of({{"max_steps", {{"type", "integer"}, {"minimum", 1}, {"maximum", 100000}}},
                            {"epsilon", number_above(0, 1, "surface epsilon")},
                            {"epsilon_mode", {{"enum", {"absolute", "relative"}}}},
                            {"max_distance", number_above(0, 1e5, "rays stop past it")},
                            {"normals", {{"enum", {"forward", "central", "tetrahedral"}}}},
                            {"normal_step", number_above(0, 1, "normal difference step")},
                            {"step_scale", number_above(0, 2, "multiplies the safe step d / L")},
                            {"method", {{"enum", {"sphere", "relaxed"}}}},
                            {"relaxation", number_above(1, 2, "relaxed method: the over-relaxation factor")},
                            {"shadow_max_step", number_in(0.01, 1e5, "soft shadows: the largest shadow-ray step")},
                            {"shadow_steps", {{"type", "integer"}, {"minimum", 1}, {"maximum", 100000}}},
                            {"shadow_epsilon", number_above(0, 1, "hard shadows: blocked below this distance (default: epsilon)")}},
                           "march settings")}},
      "how to draw the scene: camera, shading, lights, effects, march settings");
}

nlohmann::json physics_schema() {
  using nlohmann::json;
  return object_of(
      {{"gravity", triple("m/s^2")},
       {"time_step", number_above(0, 0.1, "fixed step, seconds")},
       {"max_steps_per_advance", {{"type", "integer"}, {"minimum", 1}}},
       {"box", object_of({{"min", triple("lower corner")}, {"max", triple("upper corner")}}, "the invisible walls")},
       {"collide_with_scene", {{"type", "boolean"}, {"description", "bodies also collide with the scene's static geometry (default false)"}}},
       {"balls", object_of({{"positions", {{"type", "string"}, {"description", "the vec3_array param the centres drive"}}},
                            {"count", {{"type", "integer"}, {"minimum", 0}}},
                            {"radius", {{"type", "number"}, {"exclusiveMinimum", 0}, {"description", "collision radius"}}},
                            {"restitution", number_in(0, 1, "bounciness")},
                            {"friction", number_in(0, 10, "friction")},
                            {"mass", {{"type", "number"}, {"exclusiveMinimum", 0}}}},
                           "balls simulated by Bullet")},
       {"bodies", {{"type", "array"}, {"maxItems", 64},
                   {"items", object_of({{"drives", {{"type", "string"}, {"description", "the vec3 param the centre drives"}}},
                                        {"radius", {{"type", "number"}, {"exclusiveMinimum", 0}}},
                                        {"restitution", number_in(0, 1, "bounciness")},
                                        {"friction", number_in(0, 10, "friction")},
                                        {"mass", {{"type", "number"}, {"exclusiveMinimum", 0}}}},
                                       "a sphere body driving a vec3 param")}}}},
      "rigid bodies simulated by Bullet and the params they drive");
}

}  // namespace

nlohmann::json scene_json_schema() {
  using nlohmann::json;
  json defs;
  defs["param_ref"] = {{"type", "object"},
                       {"description", "a reference to a param: its value (a uniform) or its default (static)"},
                       {"required", {"param"}},
                       {"additionalProperties", false},
                       {"properties", {{"param", {{"type", "string"}}}}}};
  defs["float"] = {{"anyOf", {{{"type", "number"}}, {{"$ref", "#/$defs/param_ref"}}}}};
  defs["vec3"] = {{"anyOf",
                   {{{"type", "array"}, {"items", {{"$ref", "#/$defs/float"}}}, {"minItems", 3}, {"maxItems", 3}},
                    {{"$ref", "#/$defs/float"}}}}};
  defs["child"] = {{"anyOf", {{{"type", "string"}, {"description", "the name of a node under \"nodes\""}},
                              {{"$ref", "#/$defs/node"}}}}};
  json node_kinds = json::array();
  for (const auto& k : catalogue()) {
    json props = {{"op", {{"const", k.op}}}, {"description", {{"type", "string"}}}};
    json required = json::array({"op"});
    for (const auto& f : k.fields) {
      json s;
      switch (f.type) {
        case FieldType::Float: s = {{"$ref", "#/$defs/float"}}; break;
        case FieldType::Vec3: s = {{"$ref", "#/$defs/vec3"}}; break;
        case FieldType::Count: s = {{"anyOf", {{{"type", "integer"}}, {{"$ref", "#/$defs/param_ref"}}}}}; break;
        case FieldType::CountVec3:
          s = {{"anyOf", {{{"type", "array"}, {"items", {{"type", "integer"}}}, {"minItems", 3}, {"maxItems", 3}},
                          {{"type", "integer"}}}}};
          break;
        case FieldType::Axes: s = {{"type", "string"}, {"pattern", "^(?!.*(.).*\\1)[xyz]{1,3}$"}}; break;
        case FieldType::Enum: s = {{"enum", f.choices}}; break;
        case FieldType::Node: s = {{"$ref", "#/$defs/child"}}; break;
        case FieldType::NodeList:
          s = {{"type", "array"}, {"items", {{"$ref", "#/$defs/child"}}}, {"minItems", f.min_children}};
          break;
        case FieldType::ArrayParam: s = {{"type", "string"}}; break;
      }
      if (std::isfinite(f.range.min) && (f.type == FieldType::Float || f.type == FieldType::Count))
        s[f.range.min_open ? "exclusiveMinimum" : "minimum"] = f.range.min;
      if (std::isfinite(f.range.max) && (f.type == FieldType::Float || f.type == FieldType::Count)) s["maximum"] = f.range.max;
      s["description"] = f.doc;
      props[f.name] = s;
      if (f.required) required.push_back(f.name);
    }
    node_kinds.push_back({{"type", "object"},
                          {"title", k.op},
                          {"description", k.summary},
                          {"properties", props},
                          {"required", required},
                          {"additionalProperties", false}});
  }
  defs["node"] = {{"type", "object"}, {"required", {"op"}}, {"oneOf", node_kinds}};
  json bound = {{"anyOf", {{{"type", "number"}}, {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 3}, {"maxItems", 3}}}}};
  defs["param"] = {{"type", "object"},
                   {"required", {"type", "default"}},
                   {"additionalProperties", false},
                   {"properties",
                    {{"type", {{"enum", {"float", "vec3", "vec3_array"}}}},
                     {"default", {{"description", "a number, [x, y, z], or an array of [x, y, z] for vec3_array"}}},
                     {"min", bound},
                     {"max", bound},
                     {"static", {{"type", "boolean"}, {"description", "fold into the code as a constant"}}},
                     {"max_count", {{"type", "integer"}, {"minimum", 1}, {"maximum", kMaxArrayLength}}},
                     {"description", {{"type", "string"}}}}}};
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"title", "sdfc scene, version 1"},
          {"type", "object"},
          {"required", {"version", "root"}},
          {"additionalProperties", false},
          {"properties",
           {{"$schema", {{"type", "string"}}},
            {"description", {{"type", "string"}}},
            {"version", {{"const", 1}}},
            {"root", {{"$ref", "#/$defs/child"}}},
            {"nodes", {{"type", "object"}, {"additionalProperties", {{"$ref", "#/$defs/node"}}}}},
            {"params", {{"type", "object"}, {"additionalProperties", {{"$ref", "#/$defs/param"}}}}},
            {"render", render_schema()},
            {"physics", physics_schema()}}},
          {"$defs", defs}};
}

}  // namespace sdfc
