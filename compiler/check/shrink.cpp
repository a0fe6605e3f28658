#include "check/shrink.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "catalogue/catalogue.h"
#include "driver.h"

namespace sdfc {

using nlohmann::json;

namespace {

using Ptr = json::json_pointer;
using Edit = std::function<bool(json&)>;  // false: does not apply to this scene

bool valid_text(const std::string& text, std::string* diagnostics = nullptr) {
  DiagnosticSink sink("x.json");
  Scene scene;
  bool ok = load_scene_text(text, sink, scene);
  if (!ok && diagnostics) *diagnostics = sink.format_all();
  return ok;
}

struct NodeSite {
  Ptr ptr;
  const NodeKind* kind;
  bool named_body;  // the value of a "nodes" entry: must stay a node object, not a name
};
struct Slot {
  Ptr ptr;  // holds an inline node or the name of a named node
  bool named_body;
};
struct ListSite {
  Ptr ptr;
  std::size_t min_children, size;
};
struct FieldSite {
  Ptr node;
  std::string field;
};

// Where the nodes, children, numbers and references of a scene are, read through the catalogue.
struct Survey {
  std::vector<Slot> slots;  // pre-order from the root, then the named nodes
  std::vector<NodeSite> nodes;
  std::vector<ListSite> lists;
  std::vector<Ptr> scalars;            // numbers and {"param": NAME} in numeric fields
  std::vector<FieldSite> optionals;    // fields that may be removed
  std::map<std::string, std::size_t> name_uses;
  std::set<std::string> params_used;
};

void survey_scalar(const json& v, const Ptr& ptr, Survey& s) {
  s.scalars.push_back(ptr);
  if (v.is_object() && v.contains("param") && v["param"].is_string()) s.params_used.insert(v["param"].get<std::string>());
}

// A slot still to survey: the value there, where it is, and whether it is a named node's body.
struct PendingSlot {
  const json* value;
  Ptr ptr;
  bool named_body;
};

// The node's own sites; its child slots go to `children`, in field order.
void survey_node(const json& node, const Ptr& ptr, bool named_body, Survey& s, std::vector<PendingSlot>& children) {
  if (!node.is_object() || !node.contains("op") || !node["op"].is_string()) return;
  const NodeKind* k = find_kind(node["op"].get<std::string>());
  if (!k) return;
  s.nodes.push_back({ptr, k, named_body});
  if (node.contains("description")) s.optionals.push_back({ptr, "description"});
  if (node.contains("color") && !k->field("color")) {  // the color member (spec/nodes.md, "Colour")
    s.optionals.push_back({ptr, "color"});
    const json& v = node["color"];
    if (v.is_array())
      for (std::size_t i = 0; i < v.size(); ++i) survey_scalar(v[i], ptr / "color" / i, s);
    else
      survey_scalar(v, ptr / "color", s);
  }
  for (const auto& f : k->fields) {
    if (!node.contains(f.name)) continue;
    const json& v = node[f.name];
    Ptr fp = ptr / f.name;
    if (!f.required) s.optionals.push_back({ptr, f.name});
    switch (f.type) {
      case FieldType::Node: children.push_back({&v, fp, false}); break;
      case FieldType::NodeList:
        if (!v.is_array()) break;
        s.lists.push_back({fp, f.min_children, v.size()});
        for (std::size_t i = 0; i < v.size(); ++i) children.push_back({&v[i], fp / i, false});
        break;
      case FieldType::Float:
      case FieldType::Count: survey_scalar(v, fp, s); break;
      case FieldType::Vec3:
      case FieldType::CountVec3:
        if (v.is_array())
          for (std::size_t i = 0; i < v.size(); ++i) survey_scalar(v[i], fp / i, s);
        else
          survey_scalar(v, fp, s);
        break;
      case FieldType::ArrayParam:
        if (v.is_string()) s.params_used.insert(v.get<std::string>());
        break;
      case FieldType::Axes:
      case FieldType::Enum: break;
    }
  }
}

// Pre-order from the slot, with a stack of its own rather than the native one: a scene nests as deep
// as its JSON (512 levels), and the shrinker surveys every candidate.
void survey_slot(const json& v, const Ptr& ptr, bool named_body, Survey& s) {
  std::vector<PendingSlot> stack = {{&v, ptr, named_body}}, children;
  while (!stack.empty()) {
    PendingSlot slot = std::move(stack.back());
    stack.pop_back();
    s.slots.push_back({slot.ptr, slot.named_body});
    if (slot.value->is_string()) {
      ++s.name_uses[slot.value->get<std::string>()];
      continue;
    }
    children.clear();
    survey_node(*slot.value, slot.ptr, slot.named_body, s, children);
    // Reversed onto the stack, so that the first child is surveyed next (pre-order as before).
    for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(std::move(*it));
  }
}

Survey survey(const json& scene) {
  Survey s;
  if (scene.contains("root")) survey_slot(scene["root"], Ptr("/root"), false, s);
  if (scene.contains("nodes") && scene["nodes"].is_object())
    for (const auto& [name, body] : scene["nodes"].items()) survey_slot(body, Ptr("/nodes") / name, true, s);
  return s;
}

// Named nodes the root reaches, directly or through other named nodes.
std::set<std::string> reachable_names(const json& scene) {
  std::set<std::string> seen;
  std::vector<const json*> pending;
  if (scene.contains("root")) pending.push_back(&scene["root"]);
  const bool has_nodes = scene.contains("nodes") && scene["nodes"].is_object();
  while (!pending.empty()) {
    json wrapper = {{"root", *pending.back()}};
    pending.pop_back();
    Survey s = survey(wrapper);
    for (const auto& [name, uses] : s.name_uses) {
      if (!seen.insert(name).second) continue;
      if (has_nodes && scene["nodes"].contains(name)) pending.push_back(&scene["nodes"][name]);
    }
  }
  return seen;
}

void drop_if_empty(json& scene, const char* key) {
  if (scene.contains(key) && scene[key].is_object() && scene[key].empty()) scene.erase(key);
}

// Removes the named nodes the root does not reach, then the params nothing left refers to.
bool collect_garbage(json& scene) {
  bool changed = false;
  if (scene.contains("nodes") && scene["nodes"].is_object()) {
    std::set<std::string> live = reachable_names(scene);
    std::vector<std::string> dead;
    for (const auto& [name, body] : scene["nodes"].items())
      if (!live.count(name)) dead.push_back(name);
    for (const auto& name : dead) scene["nodes"].erase(name);
    changed |= !dead.empty();
  }
  if (scene.contains("params") && scene["params"].is_object()) {
    std::set<std::string> used = survey(scene).params_used;
    std::vector<std::string> dead;
    for (const auto& [name, p] : scene["params"].items())
      if (!used.count(name)) dead.push_back(name);
    for (const auto& name : dead) scene["params"].erase(name);
    changed |= !dead.empty();
  }
  drop_if_empty(scene, "nodes");
  drop_if_empty(scene, "params");
  return changed;
}

std::string number_text(double v) { return json(v).dump(); }

double round_significant(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return std::strtod(buf, nullptr);
}

// Simpler numbers than v: shorter to write, or as short and closer to zero. The order is strict,
// so numeric edits cannot undo each other.
std::vector<json> simpler_numbers(const json& v) {
  std::vector<json> out;
  if (!v.is_number()) return out;
  const bool whole = v.is_number_integer();
  const double x = v.get<double>();
  const std::string text = whole ? v.dump() : number_text(x);
  for (double c : {0.0, 1.0, round_significant(x, 1), round_significant(x, 2), std::trunc(x)}) {
    if (c == x || (whole && c != std::trunc(c))) continue;
    json cj = whole ? json(static_cast<long long>(c)) : json(c);
    std::string ct = cj.dump();
    bool simpler = ct.size() < text.size() || (ct.size() == text.size() && std::fabs(c) < std::fabs(x));
    if (!simpler) continue;
    bool duplicate = false;
    for (const auto& o : out) duplicate |= o == cj;
    if (!duplicate) out.push_back(std::move(cj));
  }
  return out;
}

// Pointers to every number in a param's default, min and max.
void param_numbers(const json& p, const Ptr& ptr, std::vector<Ptr>& out) {
  for (const char* key : {"default", "min", "max"}) {
    if (!p.contains(key)) continue;
    const json& v = p[key];
    Ptr kp = ptr / key;
    if (v.is_number()) {
      out.push_back(kp);
    } else if (v.is_array()) {
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (v[i].is_number()) out.push_back(kp / i);
        else if (v[i].is_array())
          for (std::size_t c = 0; c < v[i].size(); ++c)
            if (v[i][c].is_number()) out.push_back(kp / i / c);
      }
    }
  }
}

const json& unit_sphere() {
  static const json sphere = {{"op", "sphere"}, {"radius", 1}};
  return sphere;
}

// The candidate edits for a scene, biggest expected reduction first.
std::vector<Edit> candidate_edits(const json& cur) {
  std::vector<Edit> edits;
  const Survey s = survey(cur);
  const bool has_nodes = cur.contains("nodes") && cur["nodes"].is_object();
  const bool has_params = cur.contains("params") && cur["params"].is_object();

  edits.push_back(collect_garbage);
  if (has_nodes) {
    std::set<std::string> live = reachable_names(cur);
    for (const auto& [name, body] : cur["nodes"].items()) {
      if (!live.count(name))
        edits.push_back([name = name](json& c) {
          c["nodes"].erase(name);
          drop_if_empty(c, "nodes");
          return true;
        });
    }
    for (const auto& [name, body] : cur["nodes"].items())
      edits.push_back([body = body](json& c) {
        c["root"] = body;
        return true;
      });
  }
  if (has_params) {
    for (const auto& [name, p] : cur["params"].items())
      if (!s.params_used.count(name))
        edits.push_back([name = name](json& c) {
          c["params"].erase(name);
          drop_if_empty(c, "params");
          return true;
        });
  }

  // A node replaced by one of its children.
  for (const auto& n : s.nodes) {
    const json& node = cur[n.ptr];
    for (const auto& f : n.kind->fields) {
      if (!node.contains(f.name)) continue;
      std::vector<json> kids;
      if (f.type == FieldType::Node) kids.push_back(node[f.name]);
      if (f.type == FieldType::NodeList && node[f.name].is_array())
        for (const auto& k : node[f.name]) kids.push_back(k);
      for (auto& kid : kids) {
        if (n.named_body && kid.is_string()) {
          if (!has_nodes || !cur["nodes"].contains(kid.get<std::string>())) continue;
          kid = cur["nodes"][kid.get<std::string>()];
        }
        edits.push_back([ptr = n.ptr, kid = std::move(kid)](json& c) {
          c[ptr] = kid;
          return true;
        });
      }
    }
  }
  for (const auto& slot : s.slots)
    edits.push_back([ptr = slot.ptr](json& c) {
      if (c[ptr] == unit_sphere()) return false;
      c[ptr] = unit_sphere();
      return true;
    });
  for (const auto& l : s.lists) {
    if (l.size <= l.min_children) continue;
    for (std::size_t i = 0; i < l.size; ++i)
      edits.push_back([ptr = l.ptr, i](json& c) {
        c[ptr].erase(i);
        return true;
      });
  }

  // Named nodes inlined: those used once first, deleted with it, since that shrinks the scene.
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& slot : s.slots) {
      const json& v = cur[slot.ptr];
      if (!v.is_string() || !has_nodes || !cur["nodes"].contains(v.get<std::string>())) continue;
      std::string name = v.get<std::string>();
      bool once = s.name_uses.at(name) == 1;
      if (once != (pass == 0)) continue;
      edits.push_back([ptr = slot.ptr, name, once](json& c) {
        c[ptr] = c["nodes"][name];
        if (once) {
          c["nodes"].erase(name);
          drop_if_empty(c, "nodes");
        }
        return true;
      });
    }
  }

  // Param references replaced by the param's default.
  for (const auto& ptr : s.scalars) {
    const json& v = cur[ptr];
    if (!v.is_object() || !v.contains("param") || !v["param"].is_string() || !has_params) continue;
    std::string name = v["param"].get<std::string>();
    if (!cur["params"].contains(name) || !cur["params"][name].contains("default")) continue;
    edits.push_back([ptr, def = cur["params"][name]["default"]](json& c) {
      c[ptr] = def;
      return true;
    });
  }

  for (const auto& o : s.optionals)
    edits.push_back([ptr = o.node, field = o.field](json& c) {
      c[ptr].erase(field);
      return true;
    });

  std::vector<Ptr> numbers;
  for (const auto& ptr : s.scalars)
    if (cur[ptr].is_number()) numbers.push_back(ptr);
  if (has_params)
    for (const auto& [name, p] : cur["params"].items()) param_numbers(p, Ptr("/params") / name, numbers);
  for (const auto& ptr : numbers)
    for (auto& v : simpler_numbers(cur[ptr]))
      edits.push_back([ptr, v = std::move(v)](json& c) {
        c[ptr] = v;
        return true;
      });

  if (has_params) {
    for (const auto& [name, p] : cur["params"].items()) {
      Ptr pp = Ptr("/params") / name;
      if (p.contains("default") && p["default"].is_array() && !p["default"].empty() && p["default"][0].is_array())
        for (std::size_t i = 0; i < p["default"].size(); ++i)
          edits.push_back([pp, i](json& c) {
            c[pp / "default"].erase(i);
            return true;
          });
      for (const char* key : {"static", "min", "max", "max_count", "description"})
        if (p.contains(key))
          edits.push_back([pp, key = std::string(key)](json& c) {
            c[pp].erase(key);
            return true;
          });
    }
  }
  return edits;
}

// Smaller: fewer nodes, then shorter text.
std::pair<std::size_t, std::size_t> size_of(const json& scene) { return {survey(scene).nodes.size(), scene.dump().size()}; }

}  // namespace

json shrink_scene(const json& failing, const FailurePredicate& still_fails, std::size_t max_attempts) {
  std::string diagnostics;
  if (!valid_text(failing.dump(), &diagnostics))
    throw std::invalid_argument("shrink_scene: the failing scene is not valid: " + diagnostics);
  json cur = failing, best = failing;
  auto best_size = size_of(best);
  std::unordered_set<std::string> tried{failing.dump()};
  std::size_t attempts = 0;
  // After a success the scan resumes at the same position in the new scene's list, so one accepted
  // number does not send every structural candidate through the predicate again; it stops when a
  // full round over the list finds nothing. Garbage collection (edit 0) goes first in every round:
  // left for later, an edit that strands the failing part in an unreachable named node (the root
  // replaced by a sphere) could be kept and leave the scene stuck around that node.
  std::size_t pos = 1;
  while (attempts < max_attempts) {
    std::vector<Edit> edits = candidate_edits(cur);
    const std::size_t n = edits.size();
    bool accepted = false;
    for (std::size_t step = 0; step < n && attempts < max_attempts; ++step) {
      std::size_t i = step == 0 ? 0 : 1 + (pos - 1 + step - 1) % (n - 1);
      json candidate = cur;
      if (!edits[i](candidate)) continue;
      std::string text = candidate.dump();
      if (!tried.insert(text).second || !valid_text(text)) continue;
      ++attempts;
      if (!still_fails(candidate)) continue;
      cur = std::move(candidate);
      auto size = size_of(cur);
      if (size < best_size) {
        best = cur;
        best_size = size;
      }
      if (i > 0) pos = i;
      accepted = true;
      break;
    }
    if (!accepted) break;
  }
  return best;
}

}  // namespace sdfc
