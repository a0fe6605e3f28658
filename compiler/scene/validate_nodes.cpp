// The node graph as the document spells it: the "nodes" object, references by name, inline nodes,
// each node's "op" and keys, and its child fields. Apart from the value fields (validate_fields.cpp)
// because this part is the coroutines that walk the document's nesting (support/task.h).
#include <utility>

#include "scene/validate_internal.h"
#include "support/task.h"

namespace sdfc::validation {

namespace {

// Names users bring from other SDF tools (Inigo Quilez's articles, Shadertoy, libfive, hg_sdf) for
// kinds sdfc spells otherwise: an unknown op that is one of them is answered with sdfc's name.
std::string op_synonym(const std::string& op) {
  static const std::pair<const char*, const char*> synonyms[] = {
      {"cube", "box"}, {"cuboid", "box"}, {"ball", "sphere"}, {"cylinder", "capped_cylinder"},
      {"cone", "capped_cone"}, {"colour", "color"}, {"difference", "subtraction"}, {"subtract", "subtraction"},
      {"intersect", "intersection"}, {"smooth_min", "smooth_union"}, {"smin", "smooth_union"},
      {"smooth_difference", "smooth_subtraction"}, {"blend", "smooth_union"}, {"move", "translate"},
      {"translation", "translate"}, {"rotation", "rotate"}, {"symmetry", "mirror"}, {"repetition", "repeat"},
      {"array", "instances"}, {"capped_torus_arc", "capped_torus"}, {"hexagonal_prism", "hex_prism"},
      {"triangular_prism", "tri_prism"}, {"octagonal_prism", "octagon_prism"}, {"chain_link", "link"}};
  for (const auto& [from, to] : synonyms)
    if (op == from && find_kind(to)) return to;
  return "";
}

}  // namespace

void Validator::read_named_nodes(const json& j) {
  if (!is_name_map(j, "nodes", "nodes")) return;
  // Reserve every name first, so nodes may refer to ones defined later in the file.
  for (auto it = j.begin(); it != j.end(); ++it) {
    std::string ptr = pointer_join("/nodes", it.key());
    if (!check_name(it.key(), ptr, "node")) continue;
    named_[it.key()] = static_cast<int>(scene_.nodes.size());
    SceneNode placeholder;
    placeholder.name = it.key();
    placeholder.pointer = ptr;
    scene_.nodes.push_back(std::move(placeholder));
  }
  for (auto it = j.begin(); it != j.end(); ++it) {
    auto slot = named_.find(it.key());
    if (slot == named_.end()) continue;
    if (!it.value().is_object()) {
      sink_.error(pointer_join("/nodes", it.key()), "named node is " + json_kind(it.value()),
                  "a node object with an \"op\"");
      continue;
    }
    run_task(parse_node(it.value(), pointer_join("/nodes", it.key()), slot->second));
  }
}

// Inline nodes nest as deep as the JSON does (512 levels): node_ref, parse_node and read_children
// are coroutines (support/task.h), so that nesting costs heap rather than the native stack.
// A child: an inline node object, or the name of a named node.
Task<int> Validator::node_ref(const json& j, std::string ptr) {
  if (j.is_string()) {
    std::string name = j.get<std::string>();
    auto it = named_.find(name);
    if (it != named_.end()) co_return it->second;
    std::vector<std::string> names;
    for (const auto& [n, _] : named_) names.push_back(n);
    std::string hint = did_you_mean(name, names);
    sink_.error(ptr, "no node named " + in_quotes(name) + (hint.empty() ? "" : "; did you mean " + in_quotes(hint) + "?"),
                names.empty() ? "define it under \"nodes\"" : "a name defined under \"nodes\", or an inline node");
    co_return -1;
  }
  if (j.is_object()) co_return co_await parse_node(j, ptr, -1);
  sink_.error(ptr, "a child is " + json_kind(j), "an inline node object or the name of a named node");
  co_return -1;
}

Task<int> Validator::parse_node(const json& j, std::string ptr, int slot) {
  if (scene_.nodes.size() >= kMaxSceneNodes && slot < 0) {
    sink_.error(ptr, "the scene has more than " + std::to_string(kMaxSceneNodes) + " nodes",
                "at most " + std::to_string(kMaxSceneNodes) + " nodes; use repeat, instances or iterate");
    throw InputRejected{};
  }
  if (sink_.full()) {
    sink_.error(ptr, "too many errors");  // dropped, but marks the report as cut short
    throw InputRejected{};
  }
  SceneNode node;
  node.pointer = ptr;
  if (slot >= 0) node.name = scene_.nodes[slot].name;
  int index = slot;
  if (index < 0) {
    index = static_cast<int>(scene_.nodes.size());
    scene_.nodes.emplace_back();
  }
  if (!j.contains("op")) {
    sink_.error(ptr, "node has no \"op\"", "\"op\" names the node kind, e.g. \"sphere\"");
    scene_.nodes[index] = std::move(node);
    co_return index;
  }
  if (!j["op"].is_string()) {
    sink_.error(pointer_join(ptr, "op"), "\"op\" is " + json_kind(j["op"]), "a string naming a node kind");
    scene_.nodes[index] = std::move(node);
    co_return index;
  }
  std::string op = j["op"].get<std::string>();
  const NodeKind* kind = find_kind(op);
  if (!kind) {
    std::string hint = op_synonym(op);
    if (hint.empty()) hint = did_you_mean(op, kind_names());
    sink_.error(pointer_join(ptr, "op"),
                "unknown op " + in_quotes(op) + (hint.empty() ? "" : "; did you mean " + in_quotes(hint) + "?"),
                "see spec/nodes.md for the node kinds");
    scene_.nodes[index] = std::move(node);
    // Its children are still read, so that one pass reports their errors too (a misspelt union
    // over a misspelt primitive); the node itself stays invalid.
    for (const char* field : {"child", "children"}) {
      if (!j.contains(field)) continue;
      const json& c = j[field];
      if (c.is_array())
        for (std::size_t i = 0; i < c.size(); ++i) co_await node_ref(c[i], pointer_join(pointer_join(ptr, field), i));
      else if (c.is_object() || c.is_string())
        co_await node_ref(c, pointer_join(ptr, field));
    }
    co_return index;
  }
  node.kind = kind;
  std::vector<std::string> allowed = {"op", "description"};
  for (const auto& f : kind->fields) allowed.push_back(f.name);
  // Any node may carry a colour: the "color" member is a color node around it (spec/nodes.md).
  const bool own_color = kind->field("color") != nullptr;
  if (!own_color) allowed.push_back("color");
  check_keys(j, ptr, allowed, kind->op);
  if (j.contains("description") && !j["description"].is_string())
    sink_.error(pointer_join(ptr, "description"), "\"description\" is " + json_kind(j["description"]), "a string");
  if (!own_color && j.contains("color")) {
    node.color.present = true;
    read_field(j["color"], pointer_join(ptr, "color"), *kind_info(KindId::Color).field("color"), node.color);
  }
  node.fields.resize(kind->fields.size());
  for (std::size_t i = 0; i < kind->fields.size(); ++i) {
    const FieldSpec& spec = kind->fields[i];
    FieldValue& fv = node.fields[i];
    std::string fptr = pointer_join(ptr, spec.name);
    if (!j.contains(spec.name)) {
      if (spec.required) {
        sink_.error(ptr, kind->op + " needs " + in_quotes(spec.name), spec.doc);
      } else {
        fill_default(spec, fv);
      }
      continue;
    }
    fv.present = true;
    if (spec.type == FieldType::Node || spec.type == FieldType::NodeList) co_await read_children(j[spec.name], fptr, spec, fv);
    else read_field(j[spec.name], fptr, spec, fv);
  }
  check_node(node);
  scene_.nodes[index] = std::move(node);
  co_return index;
}

void Validator::fill_default(const FieldSpec& spec, FieldValue& fv) {
  for (double v : spec.default_value) fv.scalars.push_back({v, -1, -1});
  if (spec.type == FieldType::Enum)
    fv.choice = static_cast<int>(std::find(spec.choices.begin(), spec.choices.end(), spec.default_choice) - spec.choices.begin());
}

// A node or node list field: its children.
Task<> Validator::read_children(const json& j, std::string ptr, const FieldSpec& spec, FieldValue& fv) {
  if (spec.type == FieldType::Node) {
    int c = co_await node_ref(j, ptr);
    if (c >= 0) fv.children = {c};
    co_return;
  }
  if (!j.is_array()) {
    sink_.error(ptr, spec.name + " is " + json_kind(j), "an array of nodes");
    co_return;
  }
  if (j.size() < spec.min_children) {
    sink_.error(ptr, spec.name + " has " + std::to_string(j.size()) + " entries",
                "at least " + std::to_string(spec.min_children));
    co_return;
  }
  for (std::size_t i = 0; i < j.size(); ++i) {
    int c = co_await node_ref(j[i], pointer_join(ptr, i));
    if (c >= 0) fv.children.push_back(c);
  }
}

}  // namespace sdfc::validation
