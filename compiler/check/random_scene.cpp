#include "check/random_scene.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "catalogue/catalogue.h"
#include "driver.h"

namespace sdfc {

using nlohmann::json;

namespace {

// Drawing again is cheap (one small validation), and 50 misses in a row means the rule is one the
// random choices rarely meet, so the canonical fallback takes over.
constexpr int kAttempts = 50;

bool is_child_field(FieldType t) { return t == FieldType::Node || t == FieldType::NodeList; }

bool is_leaf(const NodeKind& k) {
  return std::none_of(k.fields.begin(), k.fields.end(), [](const FieldSpec& f) { return is_child_field(f.type); });
}

bool scene_is_valid(const json& scene, std::string* diagnostics = nullptr) {
  DiagnosticSink sink("x.json");
  Scene parsed;
  bool ok = load_scene_text(scene.dump(), sink, parsed);
  if (!ok && diagnostics) *diagnostics = sink.format_all();
  return ok;
}

struct Interval {
  double lo, hi;
};

double width_of(const Range& r) {
  return std::isfinite(r.min) && std::isfinite(r.max) ? r.max - r.min : std::numeric_limits<double>::infinity();
}

// The smallest value above a closed minimum that the range accepts, when values just above the
// minimum are excluded ("0, or at least 1e-3" for periods); the minimum itself when there is no such
// gap. Found by bisection on Range::contains, so any such rule in the catalogue is met unnamed.
double gap_end(const Range& r) {
  if (!std::isfinite(r.min) || !r.contains(r.min)) return r.min;
  double step = std::min(std::max(std::fabs(r.min), 1.0), width_of(r));
  double a = r.min, b = r.min + step;  // a: the minimum or rejected; b: accepted
  if (!r.contains(b)) return r.min;
  for (int i = 0; i < 200; ++i) {
    double m = a + (b - a) / 2;
    if (m == a || m == b) break;
    (r.contains(m) ? b : a) = m;
  }
  // Bisection with no gap ends a rounding step above the minimum.
  return b - r.min > 1e-20 * std::max(std::fabs(r.min), 1.0) ? b : r.min;
}

// Where a literal usually falls: close to the range's lower end, so sizes stay near the unit and
// scenes stay cheap to evaluate. Ranges of strictly positive values (factors, heights) take
// [0.3, 2.5] where they allow it. `vec_component`: vec3 fields with a closed minimum (half sizes,
// periods) take [min + 0.5, min + 3], since a component at the minimum is drawn separately.
Interval usual_interval(const Range& r, bool vec_component) {
  double w = width_of(r);
  if (std::isfinite(r.min)) {
    double lo = r.min, span = 2.0;
    if (r.min >= 0 && !r.contains(0)) {
      lo = std::max(r.min, 0.3);
      if (!r.contains(lo)) lo = r.min + std::min(0.3, w / 2);
      span = 2.2;
    } else if (vec_component) {
      lo = r.min + std::min(0.5, w / 2);
      span = 2.5;
    }
    return {std::max(lo, gap_end(r)), std::min(lo + span, r.max)};
  }
  if (std::isfinite(r.max)) return {r.max - 3, r.max};
  return {-3, 3};
}

// The bounds of a param feeding a field with this range: inside the range, past any gap above its
// minimum, and containing every value usual_interval draws, so a slider over [min, max] never
// leaves what the field accepts.
Interval param_bounds(const Range& r) {
  if (std::isfinite(r.min)) {
    double lo = r.contains(r.min) ? gap_end(r) : r.min + std::min(0.1, width_of(r) / 2);
    return {lo, std::min(r.min + 3, r.max)};
  }
  if (std::isfinite(r.max)) return {r.max - 3, r.max};
  return {-3, 3};
}

bool unbounded(const Range& r) { return !std::isfinite(r.min) && !std::isfinite(r.max); }

// Values at the boundaries of what the validator and the float arithmetic accept.
std::vector<double> edge_values(const Range& r) {
  const double flt_min = double(std::numeric_limits<float>::min());
  std::vector<double> c = {0.0, 1e-30, -1e-30, flt_min, -flt_min};
  if (std::isfinite(r.min)) {
    c.push_back(r.min);
    c.push_back(gap_end(r));
    if (r.min_open && r.min != 0.0) c.push_back(r.min + std::fabs(r.min) * 1e-6);
  }
  if (std::isfinite(r.max)) c.push_back(r.max);
  std::vector<double> out;
  for (double v : c)
    if (r.contains(v) && std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
  return out;
}

// The smallest whole number in the range (counts are whole numbers).
double count_base(const Range& r) {
  if (std::isfinite(r.min)) {
    double b = std::ceil(r.min);
    if (r.min_open && b == r.min) b += 1;
    return b;
  }
  if (r.contains(0)) return 0;
  return std::floor(r.max) - 3;
}

double canonical_real(const Range& r) {
  if (r.contains(1)) return 1;
  if (std::isfinite(r.min)) return r.min_open ? r.min + std::min(1.0, width_of(r) / 2) : r.min;
  return r.max;
}

std::vector<const NodeKind*> kinds_where(bool leaves) {
  std::vector<const NodeKind*> out;
  for (const auto& k : catalogue())
    if (is_leaf(k) == leaves) out.push_back(&k);
  return out;
}

class Generator {
 public:
  Generator(std::uint64_t seed, const RandomSceneOptions& options)
      : rng_(seed), edge_rng_(seed ^ 0x9E3779B97F4A7C15ull), far_rng_(seed ^ 0xD1B54A32D192ED03ull), options_(options), inner_(kinds_where(false)),
        leaves_(kinds_where(true)) {
    if (leaves_.empty()) throw InternalError("random_scene: the catalogue has no leaf kind");
    placeholder_ = make_placeholder();
  }

  json run() {
    // Now and then the whole graph placed far from the origin, a translate of up to 1e4 per axis at
    // the root (one level less below it): float's spacing there is 1e-3 while the objects keep
    // their unit sizes (issue 26: a union translated by (1e4, -1e4, 1e4) was 15 times its budget).
    // Drawn from a stream of its own, so that every graph not placed far stays what it was.
    const bool far = max_levels() > 1 && far_unit() < options_.far_probability;
    json root = child(far ? max_levels() - 1 : max_levels()).first;
    if (far) {
      json offset = json::array();
      for (int c = 0; c < 3; ++c) offset.push_back(std::round((far_unit() * 2 - 1) * 1e7) / 1000);
      root = json{{"op", "translate"}, {"offset", std::move(offset)}, {"child", std::move(root)}};
    }
    json scene = {{"version", 1}};
    if (!params_.empty()) scene["params"] = params_;
    if (!nodes_.empty()) scene["nodes"] = nodes_;
    scene["root"] = std::move(root);
    return scene;
  }

 private:
  std::mt19937_64 rng_;
  // The draws of edge values for params come from a stream of their own, so the rest of a seed's
  // scene is what it was before params could take them.
  std::mt19937_64 edge_rng_;
  std::mt19937_64 far_rng_;
  const RandomSceneOptions& options_;
  std::vector<const NodeKind*> inner_, leaves_;  // kinds with children, and without
  json placeholder_;
  json params_ = json::object();
  json pending_ = json::object();  // params made for the node being drawn; kept only if it validates
  json nodes_ = json::object();
  std::vector<std::size_t> named_heights_;  // named node "n<i>": levels it spans
  std::size_t next_param_ = 0;

  std::size_t max_levels() const { return std::max<std::size_t>(options_.max_depth, 1); }

  // Our own mappings from the 64-bit stream: the standard distributions' outputs differ by library.
  double unit() { return double(rng_() >> 11) * 0x1.0p-53; }
  std::size_t below(std::size_t n) { return n <= 1 ? 0 : static_cast<std::size_t>(rng_() % n); }
  bool chance(double p) { return unit() < p; }
  double between(double lo, double hi) { return lo + (hi - lo) * unit(); }

  // Most literals get three decimals, which reads well in a shrunk scene; the rest keep every bit,
  // which exercises the emitter's shortest round-trip float formatting.
  double nice(double v, const Range& r, Interval iv) {
    if (!chance(0.7)) return v;
    double rounded = std::round(v * 1000) / 1000;
    return rounded >= iv.lo && rounded <= iv.hi && r.contains(rounded) ? rounded : v;
  }

  double usual_value(const Range& r, bool vec_component) {
    if (vec_component && std::isfinite(r.min) && !r.min_open && chance(0.2)) return r.min;
    Interval iv = usual_interval(r, vec_component);
    return nice(between(iv.lo, iv.hi), r, iv);
  }

  double real_literal(const Range& r, bool vec_component) {
    if (chance(options_.edge_probability)) {
      auto e = edge_values(r);
      if (!e.empty()) return e[below(e.size())];
    }
    return usual_value(r, vec_component);
  }

  long long count_literal(const Range& r) {
    double base = count_base(r);
    double top = std::isfinite(r.max) ? std::min(base + 3, std::floor(r.max)) : base + 3;
    if (top < base || chance(options_.edge_probability)) return static_cast<long long>(base);
    return static_cast<long long>(base) + static_cast<long long>(below(static_cast<std::size_t>(top - base) + 1));
  }

  std::string add_param(json def) {
    std::string name = "p" + std::to_string(next_param_++);
    pending_[name] = std::move(def);
    return name;
  }
  static json ref(const std::string& name) { return json{{"param", name}}; }

  // A float or vec3 param for a field with range r. Static ones are folded at compile time and
  // exercise the other path through lowering. With the edge probability a component takes an edge
  // value of the range (0, the minimum, the maximum, 1e-30, FLT_MIN...), its bounds widened to hold
  // it, or pinned to it where no wider interval is allowed: a uniform period of exactly 0 has bounds
  // [0, 0], since every interval from 0 to more would hold periods below 1e-3 (issue 11: the
  // generator never gave a uniform period a zero component, so a wrong period-0 guard survived).
  json value_param(const Range& r, bool vec_component, std::size_t components) {
    Interval b = param_bounds(r);
    json def = json::array();
    std::vector<Interval> bounds_of(components, b);
    const std::vector<double> edges = edge_values(r);
    for (std::size_t c = 0; c < components; ++c) {
      double v = std::clamp(usual_value(r, vec_component), b.lo, b.hi);
      if (!edges.empty() && edge_unit() < options_.edge_probability) {
        v = edges[static_cast<std::size_t>(edge_rng_() % edges.size())];
        Interval wide{std::min(v, b.lo), std::max(v, b.hi)};
        bounds_of[c] = r.contains_all(wide.lo, wide.hi) ? wide : Interval{v, v};
      }
      def.push_back(v);
    }
    bool same_bounds = std::all_of(bounds_of.begin(), bounds_of.end(),
                                   [&](const Interval& i) { return i.lo == bounds_of[0].lo && i.hi == bounds_of[0].hi; });
    json p = {{"type", components == 1 ? "float" : "vec3"}, {"default", components == 1 ? def[0] : def}};
    bool is_static = chance(0.2);
    if (is_static) p["static"] = true;
    // Unbounded params are only accepted by fields that take any float, and static ones are checked
    // by their default alone: both may go without bounds.
    bool bounds = !(unbounded(r) || is_static) || chance(0.5);
    if (bounds) {
      bool as_arrays = components == 3 && (chance(0.5) || !same_bounds);
      json lo = json::array(), hi = json::array();
      for (const Interval& i : bounds_of) {
        lo.push_back(i.lo);
        hi.push_back(i.hi);
      }
      p["min"] = as_arrays ? lo : json(bounds_of[0].lo);
      p["max"] = as_arrays ? hi : json(bounds_of[0].hi);
    }
    return ref(add_param(std::move(p)));
  }

  double edge_unit() { return double(edge_rng_() >> 11) * 0x1.0p-53; }
  double far_unit() { return double(far_rng_() >> 11) * 0x1.0p-53; }

  // Count fields accept a static float param with a whole default.
  json count_scalar(const Range& r) {
    long long n = count_literal(r);
    if (chance(options_.param_probability))
      return ref(add_param({{"type", "float"}, {"default", n}, {"static", true}}));
    return n;
  }

  // Colours for instances (a field whose values have a finite range), each component in the range:
  // as many as the positions or fewer (a palette that repeats).
  json colour_array_param(const Range& r) {
    const std::size_t n = 1 + below(8);
    json colours = json::array();
    for (std::size_t i = 0; i < n; ++i) {
      json c = json::array();
      for (int k = 0; k < 3; ++k) c.push_back(nice(between(r.min, r.max), r, {r.min, r.max}));
      colours.push_back(std::move(c));
    }
    json p = {{"type", "vec3_array"}, {"default", std::move(colours)}};
    if (chance(0.5)) p["static"] = true;
    else p["min"] = r.min, p["max"] = r.max;
    return add_param(std::move(p));
  }

  json array_param() {
    std::size_t n = 1 + below(4);
    if (options_.long_array_probability > 0 && chance(options_.long_array_probability)) n = 16 + below(49);
    json positions = json::array();
    const Range any;
    for (std::size_t i = 0; i < n; ++i) {
      json pos = json::array();
      for (int c = 0; c < 3; ++c) pos.push_back(nice(between(-2, 2), any, {-2, 2}));
      positions.push_back(std::move(pos));
    }
    json p = {{"type", "vec3_array"}, {"default", std::move(positions)}};
    if (chance(0.5)) p["static"] = true;
    if (chance(0.5)) p["max_count"] = n + below(3);
    return add_param(std::move(p));
  }

  json axes() {
    std::string letters = "xyz";
    for (std::size_t i = 2; i > 0; --i) std::swap(letters[i], letters[below(i + 1)]);
    std::size_t mask = 1 + below(7);
    std::string out;
    for (std::size_t i = 0; i < 3; ++i)
      if (mask & (std::size_t(1) << i)) out += letters[i];
    return out;
  }

  json field_value(const FieldSpec& f) {
    const double pp = options_.param_probability;
    switch (f.type) {
      case FieldType::Float:
        return chance(pp) ? value_param(f.range, false, 1) : json(real_literal(f.range, false));
      case FieldType::Vec3: {
        if (chance(pp)) {
          double u = unit();
          if (u < 0.6) return value_param(f.range, true, 3);
          if (u < 0.8) return value_param(f.range, true, 1);  // one float param for all three
          json a = json::array();
          for (int c = 0; c < 3; ++c)
            a.push_back(chance(0.5) ? value_param(f.range, true, 1) : json(real_literal(f.range, true)));
          return a;
        }
        if (chance(0.15)) return real_literal(f.range, true);  // one number for all three
        json a = json::array();
        for (int c = 0; c < 3; ++c) a.push_back(real_literal(f.range, true));
        return a;
      }
      case FieldType::Count: return count_scalar(f.range);
      case FieldType::CountVec3: {
        if (chance(0.15)) return count_scalar(f.range);
        json a = json::array();
        for (int c = 0; c < 3; ++c) a.push_back(count_scalar(f.range));
        return a;
      }
      case FieldType::Axes: return axes();
      case FieldType::Enum: return f.choices.empty() ? json(f.default_choice) : json(f.choices[below(f.choices.size())]);
      case FieldType::ArrayParam: return std::isfinite(f.range.max) ? colour_array_param(f.range) : array_param();
      case FieldType::Node: return placeholder_;
      case FieldType::NodeList: {
        std::size_t top = std::max(f.min_children, options_.max_children);
        std::size_t lo = std::max<std::size_t>(f.min_children, 1);
        std::size_t n = top <= lo ? lo : lo + below(top - lo + 1);
        if (options_.long_list_probability > 0 && chance(options_.long_list_probability)) n = std::max(n, 8 + below(17));
        return json(std::vector<json>(n, placeholder_));
      }
    }
    throw InternalError("random_scene: unhandled field type");
  }

  json canonical_value(const FieldSpec& f) {
    switch (f.type) {
      case FieldType::Float: return canonical_real(f.range);
      case FieldType::Vec3: {
        double v = canonical_real(f.range);
        return json::array({v, v, v});
      }
      case FieldType::Count: return static_cast<long long>(count_base(f.range));
      case FieldType::CountVec3: {
        auto n = static_cast<long long>(count_base(f.range));
        return json::array({n, n, n});
      }
      case FieldType::Axes: return "x";
      case FieldType::Enum: return f.default_choice.empty() && !f.choices.empty() ? f.choices[0] : f.default_choice;
      case FieldType::ArrayParam:
        return add_param({{"type", "vec3_array"}, {"default", json::array({json::array({0.0, 0.0, 0.0})})}});
      case FieldType::Node: return placeholder_;
      case FieldType::NodeList: return json(std::vector<json>(std::max<std::size_t>(f.min_children, 1), placeholder_));
    }
    throw InternalError("random_scene: unhandled field type");
  }

  bool node_is_valid(const json& node) const {
    json scene = {{"version", 1}, {"root", node}};
    if (!pending_.empty()) scene["params"] = pending_;
    return scene_is_valid(scene);
  }

  // Required fields with canonical values, then optional ones added in catalogue order until the
  // node validates: this meets "needs one of these optional fields" rules the catalogue cannot say.
  json canonical_node(const NodeKind& k) {
    json node = {{"op", k.op}};
    for (const auto& f : k.fields)
      if (f.required) node[f.name] = canonical_value(f);
    if (node_is_valid(node)) return node;
    for (const auto& f : k.fields) {
      if (f.required) continue;
      node[f.name] = canonical_value(f);
      if (node_is_valid(node)) return node;
    }
    throw InternalError("random_scene: no valid " + k.op + " node from its catalogue fields");
  }

  // The stand-in child while a node's own fields are validated: no cross-field rule involves a
  // child, and validating with the real subtrees would cost their size on every draw.
  json make_placeholder() {
    for (const NodeKind* k : leaves_) {
      pending_ = json::object();
      try {
        json node = canonical_node(*k);
        if (pending_.empty()) return node;
      } catch (const InternalError&) {
      }
    }
    throw InternalError("random_scene: no leaf kind validates without params");
  }

  // A node's own fields (children as placeholders), valid on its own; its params are in pending_.
  json draw_fields(const NodeKind& k) {
    const std::size_t first_param = next_param_;
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      pending_ = json::object();
      next_param_ = first_param;
      json node = {{"op", k.op}};
      for (const auto& f : k.fields)
        if (f.required || chance(0.5)) node[f.name] = field_value(f);
      // Now and then the color member any node may carry (spec/nodes.md, "Colour").
      if (!k.field("color") && chance(options_.colour_probability))
        node["color"] = field_value(*kind_info(KindId::Color).field("color"));
      if (node_is_valid(node)) return node;
    }
    pending_ = json::object();
    next_param_ = first_param;
    return canonical_node(k);
  }

  // A fresh node spanning at most `levels` levels, and the levels it spans. Leaves grow likelier
  // with depth (5% at the root, always at the last level): drawing from all kinds alike made 40% of
  // scenes a lone primitive.
  std::pair<json, std::size_t> fresh(std::size_t levels) {
    const std::size_t top = max_levels();
    double t = top > 1 ? double(top - levels) / double(top - 1) : 1.0;
    bool leaf = levels <= 1 || inner_.empty() || chance(0.05 + 0.95 * t * t);
    const auto& pool = leaf ? leaves_ : inner_;
    const NodeKind& k = *pool[below(pool.size())];
    json node = draw_fields(k);
    for (auto& [name, p] : pending_.items()) params_[name] = p;
    pending_ = json::object();
    std::size_t height = 1;
    for (const auto& f : k.fields) {
      if (!is_child_field(f.type) || !node.contains(f.name)) continue;
      json& slot = node[f.name];
      if (f.type == FieldType::Node) {
        auto [c, h] = child(levels - 1);
        slot = std::move(c);
        height = std::max(height, h + 1);
      } else {
        for (auto& element : slot) {
          auto [c, h] = child(levels - 1);
          element = std::move(c);
          height = std::max(height, h + 1);
        }
      }
    }
    return {std::move(node), height};
  }

  // A child: a reference to an earlier named node (finished before this one began, so no cycle can
  // form), or a fresh node that may itself be named for later references.
  std::pair<json, std::size_t> child(std::size_t levels) {
    if (!named_heights_.empty() && chance(options_.share_probability)) {
      std::vector<std::size_t> fits;
      for (std::size_t i = 0; i < named_heights_.size(); ++i)
        if (named_heights_[i] <= levels) fits.push_back(i);
      if (!fits.empty()) {
        std::size_t i = fits[below(fits.size())];
        return {json("n" + std::to_string(i)), named_heights_[i]};
      }
    }
    auto [node, height] = fresh(levels);
    if (chance(options_.share_probability)) {
      std::string name = "n" + std::to_string(named_heights_.size());
      nodes_[name] = std::move(node);
      named_heights_.push_back(height);
      return {json(name), height};
    }
    return {std::move(node), height};
  }
};

}  // namespace

json random_scene(std::uint64_t seed, const RandomSceneOptions& options) {
  json scene = Generator(seed, options).run();
  std::string diagnostics;
  if (!scene_is_valid(scene, &diagnostics))
    throw InternalError("random_scene(" + std::to_string(seed) + ") made an invalid scene: " + diagnostics);
  return scene;
}

}  // namespace sdfc
