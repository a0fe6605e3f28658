#include "kinds/docs.h"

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
    for (const auto& l : k.limits) fields += "<br>" + escape_cell(k.limit_text(l));
    std::string exact = exactness_name(k.exactness);
    if (!k.exactness_note.empty()) exact += ": " + k.exactness_note;
    bool has_children = false;
    for (const auto& f : k.fields) has_children |= f.type == FieldType::Node || f.type == FieldType::NodeList;
    std::string lipschitz = k.lipschitz_rule ? k.lipschitz_doc : std::string("1") + (has_children ? " × children's" : "");
    // Where a child's factor above 1 is divided out (spec/nodes.md, "Local Lipschitz factors").
    if (has_children)
      lipschitz += std::string("; ") + (k.placement_of ? std::string(factor_placement_name(k.placement_of({0, 0}))) + " (union), " +
                                                             factor_placement_name(k.placement_of({1, 0})) + " (smooth_union)"
                                                       : factor_placement_name(k.placement));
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
    for (const auto& l : k.limits) out += "    " + k.limit_text(l) + "\n";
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
nlohmann::json triple_in(double lo, double hi, const char* doc) {
  return {{"type", "array"}, {"items", {{"type", "number"}, {"minimum", lo}, {"maximum", hi}}}, {"minItems", 3}, {"maxItems", 3},
          {"description", doc}};
}
nlohmann::json object_of(nlohmann::json props, const char* doc) {
  return {{"type", "object"}, {"additionalProperties", false}, {"properties", std::move(props)}, {"description", doc}};
}

// The render and physics blocks (spec/scene-format.md); their readers in compiler/scene/ are the
// authority on ranges, this is for editor completion.
nlohmann::json render_schema() {
  using nlohmann::json;
  json colour = triple_in(0, 1, "red, green, blue in [0, 1]");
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
  // scene/physics_settings.cpp is the authority; these are its ranges. A ball count above the
  // param's max_count, a radius above half the box and a param of the wrong type are cross-field
  // rules a schema cannot state (tests/schema/beyond-schema/).
  json body_fields = {{"radius", number_above(0, 100, "collision radius")},
                      {"restitution", number_in(0, 1, "bounciness")},
                      {"friction", number_in(0, 10, "friction")},
                      {"mass", number_above(0, 1e6, "kg")}};
  json balls = body_fields;
  balls["positions"] = {{"$ref", "#/$defs/name"}, {"description", "the vec3_array param the centres drive"}};
  balls["count"] = {{"type", "integer"}, {"minimum", 0}, {"maximum", kMaxArrayLength}};
  json body = body_fields;
  body["drives"] = {{"$ref", "#/$defs/name"}, {"description", "the vec3 param the centre drives"}};
  json block = object_of(
      {{"gravity", triple_in(-1000, 1000, "m/s^2")},
       {"time_step", number_above(0, 0.1, "fixed step, seconds")},
       {"max_steps_per_advance", {{"type", "integer"}, {"minimum", 1}, {"maximum", 1000}}},
       {"box", object_of({{"min", triple_in(-1e4, 1e4, "lower corner")}, {"max", triple_in(-1e4, 1e4, "upper corner")}},
                         "the invisible walls")},
       {"collide_with_scene", {{"type", "boolean"}, {"description", "bodies also collide with the scene's static geometry (default false)"}}},
       {"balls", object_of(balls, "balls simulated by Bullet")},
       {"bodies", {{"type", "array"}, {"maxItems", 64}, {"items", object_of(body, "a sphere body driving a vec3 param")}}}},
      "rigid bodies simulated by Bullet and the params they drive");
  block["properties"]["balls"]["required"] = {"positions"};
  block["properties"]["bodies"]["items"]["required"] = {"drives"};
  // A block simulates something: balls, or at least one body.
  block["anyOf"] = {{{"required", {"balls"}}}, {{"required", {"bodies"}}, {"properties", {{"bodies", {{"minItems", 1}}}}}}};
  return block;
}

}  // namespace

namespace {

// A float as the compiler reads it (scene/json_checks.h): finite and within float's range (below
// 0x1.ffffffp127, which rounds to infinity), and not so small that it rounds to a subnormal or zero
// (below 2^-126 - 2^-150; 0 itself is fine).
nlohmann::json float_number() {
  const double overflow = 0x1.ffffffp127, underflow = 0x1p-126 - 0x1p-150;
  return {{"type", "number"},
          {"exclusiveMinimum", -overflow},
          {"exclusiveMaximum", overflow},
          {"not", {{"allOf", {{{"exclusiveMinimum", -underflow}}, {{"exclusiveMaximum", underflow}}, {{"not", {{"const", 0}}}}}}}}};
}

// One component's range (catalogue.h Range), exclusive where the compiler's is; "0 or at least z"
// excludes (-z, z) but 0. Nothing when the range is everything.
nlohmann::json range_schema(const Range& r) {
  nlohmann::json s = nlohmann::json::object();
  if (std::isfinite(r.min)) s[r.min_open ? "exclusiveMinimum" : "minimum"] = r.min;
  if (std::isfinite(r.max)) s["maximum"] = r.max;
  if (r.zero_or_at_least > 0)
    s["not"] = {{"allOf", {{{"exclusiveMinimum", -r.zero_or_at_least}}, {{"exclusiveMaximum", r.zero_or_at_least}},
                          {{"not", {{"const", 0}}}}}}};
  return s;
}

// A literal number of the field, or a param reference (whose values the validator checks against
// the range: a param's own min and max, which the schema cannot see).
nlohmann::json number_or_param(const Range& r, bool integer) {
  nlohmann::json n = integer ? nlohmann::json{{"type", "integer"}} : nlohmann::json{{"$ref", "#/$defs/float_number"}};
  nlohmann::json range = range_schema(r);
  if (!range.empty()) n = {{"allOf", {n, range}}};
  return {{"anyOf", {n, {{"$ref", "#/$defs/param_ref"}}}}};
}

// A vec3 field: [x, y, z] of numbers or param references, one number for all three, or a vec3 param.
nlohmann::json vec3_of(const Range& r, bool integer) {
  nlohmann::json component = number_or_param(r, integer);
  return {{"anyOf", {{{"type", "array"}, {"items", component}, {"minItems", 3}, {"maxItems", 3}}, component}}};
}

}  // namespace

nlohmann::json scene_json_schema() {
  using nlohmann::json;
  json defs;
  defs["param_ref"] = {{"type", "object"},
                       {"description", "a reference to a param: its value (a uniform) or its default (static)"},
                       {"required", {"param"}},
                       {"additionalProperties", false},
                       {"properties", {{"param", {{"$ref", "#/$defs/name"}}}}}};
  // Param and node names (scene/validate.cpp is_identifier): a letter, then letters, digits and
  // single underscores, at most 64 in all.
  defs["name"] = {{"type", "string"}, {"pattern", "^(?!.*__)[A-Za-z][A-Za-z0-9_]{0,63}$"}};
  defs["float_number"] = float_number();
  defs["child"] = {{"anyOf", {{{"$ref", "#/$defs/name"}, {"description", "the name of a node under \"nodes\""}},
                              {{"$ref", "#/$defs/node"}}}}};
  // Nodes dispatch on "op" with if/then, one branch per kind: a validator checks each node against
  // its own kind only, so validation is linear in the scene (oneOf tried every kind at every level,
  // exponential in nesting).
  json ops = json::array(), branches = json::array();
  for (const auto& k : catalogue()) {
    ops.push_back(k.op);
    json props = {{"op", {{"const", k.op}}}, {"description", {{"type", "string"}}}};
    json required = json::array({"op"});
    for (const auto& f : k.fields) {
      json s;
      switch (f.type) {
        case FieldType::Float: s = number_or_param(f.range, false); break;
        case FieldType::Vec3: s = vec3_of(f.range, false); break;
        case FieldType::Count: s = number_or_param(f.range, true); break;
        case FieldType::CountVec3: s = vec3_of(f.range, true); break;
        case FieldType::Axes: s = {{"type", "string"}, {"pattern", "^(?!.*(.).*\\1)[xyz]{1,3}$"}}; break;
        case FieldType::Enum: s = {{"enum", f.choices}}; break;
        case FieldType::Node: s = {{"$ref", "#/$defs/child"}}; break;
        case FieldType::NodeList:
          s = {{"type", "array"}, {"items", {{"$ref", "#/$defs/child"}}}, {"minItems", f.min_children}};
          break;
        case FieldType::ArrayParam: s = {{"$ref", "#/$defs/name"}}; break;
      }
      s["description"] = f.doc;
      props[f.name] = s;
      if (f.required) required.push_back(f.name);
    }
    // Any node's "color" member: a color node around it (validate_nodes.cpp).
    if (!props.contains("color")) {
      const FieldSpec& colour = *kind_info(KindId::Color).field("color");
      props["color"] = vec3_of(colour.range, false);
      props["color"]["description"] = "paints the node: as a color node around it; " + colour.doc;
    }
    json kind = {{"title", k.op},
                 {"description", k.summary},
                 {"properties", props},
                 {"required", required},
                 {"additionalProperties", false}};
    if (!k.forms.empty()) {
      // Exactly one form, whole: each branch requires its fields and forbids the others' fields.
      json forms = json::array();
      for (const auto& form : k.forms) {
        json others = json::array();
        for (const auto& other : k.forms)
          if (&other != &form)
            for (const auto& f : other) others.push_back({{"required", {f}}});
        json branch = {{"required", form}};
        if (!others.empty()) branch["not"] = {{"anyOf", others}};
        forms.push_back(branch);
      }
      kind["oneOf"] = forms;
    }
    branches.push_back({{"if", {{"properties", {{"op", {{"const", k.op}}}}}}}, {"then", kind}});
  }
  defs["node"] = {{"type", "object"}, {"required", {"op"}}, {"properties", {{"op", {{"enum", ops}}}}}, {"allOf", branches}};
  json number = {{"$ref", "#/$defs/float_number"}};
  json triple_of_numbers = {{"type", "array"}, {"items", number}, {"minItems", 3}, {"maxItems", 3}};
  json bound = {{"anyOf", {number, triple_of_numbers}}};
  // The default's shape follows the type; a vec3_array's max_count must also be at least its
  // default's length, which a schema cannot compare (tests/schema/beyond-schema/).
  auto param_of = [&](const char* type, json def, bool array) {
    json props = {{"type", {{"const", type}}},
                  {"default", def},
                  {"static", {{"type", "boolean"}, {"description", "fold into the code as a constant"}}},
                  {"description", {{"type", "string"}}}};
    if (array) props["max_count"] = {{"type", "integer"}, {"minimum", 1}, {"maximum", kMaxArrayLength}};
    else props["min"] = bound, props["max"] = bound;
    // Only a float param animates, and only with a finite range (a cross-field rule: beyond-schema/).
    if (std::string(type) == "float")
      props["animate"] = {{"type", "object"},
                          {"additionalProperties", false},
                          {"required", {"rate"}},
                          {"description", "driven by time: rate units per second through [min, max]"},
                          {"properties",
                           {{"rate", {{"allOf", {number, {{"not", {{"const", 0}}}}}}}},
                            {"mode", {{"enum", {"wrap", "bounce"}}}}}}};
    return json{{"if", {{"properties", {{"type", {{"const", type}}}}}}},
                {"then", {{"properties", props}, {"additionalProperties", false}}}};
  };
  defs["param"] = {{"type", "object"},
                   {"required", {"type", "default"}},
                   {"properties", {{"type", {{"enum", {"float", "vec3", "vec3_array"}}}}}},
                   {"allOf",
                    {param_of("float", number, false), param_of("vec3", triple_of_numbers, false),
                     param_of("vec3_array", {{"type", "array"}, {"items", triple_of_numbers}, {"maxItems", kMaxArrayLength}}, true)}}};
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
            {"nodes", {{"type", "object"}, {"propertyNames", {{"$ref", "#/$defs/name"}}}, {"additionalProperties", {{"$ref", "#/$defs/node"}}}}},
            {"params", {{"type", "object"}, {"propertyNames", {{"$ref", "#/$defs/name"}}}, {"additionalProperties", {{"$ref", "#/$defs/param"}}}}},
            {"render", render_schema()},
            {"physics", physics_schema()}}},
          {"$defs", defs}};
}

}  // namespace sdfc
