#include "glsl/emit.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "eval/eval.h"
#include "passes/pass.h"
#include "support/float_format.h"

namespace sdfc {

void GlslCode::append(const GlslCode& other) {
  lines.insert(lines.end(), other.lines.begin(), other.lines.end());
  owners.insert(owners.end(), other.owners.begin(), other.owners.end());
}

std::string GlslCode::text() const {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

std::string uniform_name(const Param& p) { return param_uniform_name(p.name); }
std::string uniform_count_name(const Param& p) { return param_count_uniform_name(p.name); }

std::string glsl_literal(double v) {
  std::string s = glsl_float(static_cast<float>(v));
  return s[0] == '-' ? "(" + s + ")" : s;
}
std::string glsl_vec3_literal(const double* v) {
  if (v[0] == v[1] && v[1] == v[2]) return "vec3(" + glsl_float(static_cast<float>(v[0])) + ")";
  return "vec3(" + glsl_float(static_cast<float>(v[0])) + ", " + glsl_float(static_cast<float>(v[1])) + ", " +
         glsl_float(static_cast<float>(v[2])) + ")";
}
std::string glsl_vec3_literal(const std::array<float, 3>& v) {
  const double d[3] = {v[0], v[1], v[2]};
  return glsl_vec3_literal(d);
}

GlslWriter::GlslWriter(const Module& m, Target t, const CullPlan* cull, TableData table_data)
    : module_(&m), target_(t), cull_(cull), table_data_(t == Target::Shadertoy ? TableData::Constants : table_data) {
  memo_.emplace_back();
}

std::function<std::string(const std::string&)> GlslWriter::table_array(const std::string& name, const std::vector<float>& vec4s,
                                                                        NodeId owner) {
  if (vec4s.size() % 4 != 0) throw InternalError("table data that is not whole vec4s");
  const std::size_t count = vec4s.size() / 4;
  if (table_data_ == TableData::Texture) {
    const std::size_t base = table_texels_.size() / 4;
    table_texels_.insert(table_texels_.end(), vec4s.begin(), vec4s.end());
    // 1024 rows of 1024 texels (4 M floats): a million vec4 of tables, far past what the node
    // limits let a scene reach in practice, and within every target's least texture size.
    if (table_texels_.size() / 4 > std::size_t{kTableTextureWidth} * kTableTextureWidth)
      throw InternalError("the union tables need more than 1024x1024 texels; compile with --table-data const or --no-tables");
    use_helper("sdfc_table_texel");
    return [base](const std::string& index) { return "sdfc_table_texel(" + std::to_string(base) + " + " + index + ")"; };
  }
  const std::string size = std::to_string(count);
  globals_.add("const vec4 " + name + "[" + size + "] = vec4[" + size + "](", owner);
  for (std::size_t i = 0; i < count; ++i) {
    std::string line = "  vec4(";
    for (std::size_t c = 0; c < 4; ++c) {
      const float v = vec4s[4 * i + c];
      // Whole numbers (row and box indices, -1) as such: "20.0" rather than the shortest "2e+01"
      // (-0.0 keeps its sign through glsl_float).
      const bool index = v == std::floor(v) && std::fabs(v) < 1e7f && !std::signbit(v);
      line += (c ? ", " : "") + (index ? std::to_string(static_cast<long long>(v)) + ".0" : glsl_float(v));
    }
    globals_.add(line + (i + 1 < count ? ")," : "));"), owner);
  }
  return [name](const std::string& index) { return name + "[" + index + "]"; };
}

std::string GlslWriter::fresh(const std::string& prefix) { return prefix + std::to_string(counters_[prefix]++); }

void GlslWriter::statement(const std::string& text, NodeId owner) {
  body_.add(std::string(static_cast<std::size_t>(indent_) * 2, ' ') + text, owner);
}

std::string GlslWriter::point(const std::string& expr, NodeId owner) {
  std::string name = fresh("p");
  statement("vec3 " + name + " = " + expr + ";", owner);
  return name;
}

std::string GlslWriter::dist(const std::string& expr, NodeId owner) {
  std::string name = fresh("d");
  statement("float " + name + " = " + expr + ";", owner);
  return name;
}

void GlslWriter::open_block(const std::string& header, NodeId owner) {
  statement(header + " {", owner);
  ++indent_;
  memo_.emplace_back();  // what is computed inside the block is not visible after it
}

void GlslWriter::close_block(NodeId owner) {
  memo_.pop_back();
  --indent_;
  statement("}", owner);
}

void GlslWriter::use_helper(const std::string& name) {
  if (helpers_.count(name)) return;
  const auto& all = helper_sources();
  auto it = std::find_if(all.begin(), all.end(), [&](const HelperSource& h) { return h.name == name; });
  if (it == all.end()) throw InternalError("no GLSL helper named " + name);
  for (const auto& d : it->deps) use_helper(d);
  helpers_.insert(name);
}

std::string GlslWriter::array_global(NodeId id, const std::string& prefix) {
  const auto& data = node(id).data;
  auto it = arrays_.find(data);
  if (it != arrays_.end()) return it->second;
  std::size_t n = data.size() / 3;
  std::string name = prefix + std::to_string(arrays_.size());
  std::string init;
  for (std::size_t i = 0; i < n; ++i) init += (i ? ", " : "") + glsl_vec3_literal(&data[3 * i]);
  globals_.add("const vec3 " + name + "[" + std::to_string(n) + "] = vec3[" + std::to_string(n) + "](" + init + ");", id);
  arrays_[data] = name;
  return name;
}

void GlslWriter::global(const std::string& line, NodeId owner) { globals_.add(line, owner); }

std::string GlslWriter::instance_groups(NodeId positions, const InstancesCulling& plan) {
  const Node& n = node(positions);
  if (!n.is_const()) {
    int param = n.attrs[attr::kParam];
    group_params_[param] = {plan.group_size, plan.group_count};
    return param_groups_uniform_name(module_->params[static_cast<std::size_t>(param)].name);
  }
  auto it = group_arrays_.find(positions);
  if (it != group_arrays_.end()) return it->second;
  std::vector<float> boxes = instance_group_boxes(n.data.data(), n.data.size() / 3, plan.group_size, plan.group_count);
  std::string name = "sdfc_groups" + std::to_string(group_arrays_.size());
  std::string init;
  for (std::size_t i = 0; i < boxes.size(); i += 3) {
    double v[3] = {boxes[i], boxes[i + 1], boxes[i + 2]};
    init += (i ? ", " : "") + glsl_vec3_literal(v);
  }
  std::string size = std::to_string(boxes.size() / 3);
  globals_.add("const vec3 " + name + "[" + size + "] = vec3[" + size + "](" + init + ");", positions);
  group_arrays_[positions] = name;
  return name;
}

std::string GlslWriter::value(NodeId v) {
  const Node& n = node(v);
  if (n.is_shape) throw InternalError("a shape used as a value");
  if (auto o = overrides_.find(v); o != overrides_.end()) return o->second;
  auto known = value_names_.find(v);
  if (known != value_names_.end()) return known->second;
  if (!n.is_const() && n.value_op() != ValueOp::Uniform) {
    // Value chains can be as long as the graph is deep (simplify merges 1,000 nested translates into
    // one of 999 additions): the operands are named first, without recursion, by an explicit
    // post-order walk, so that the expression below only reads names. Operands are visited last
    // first, the order in which the recursive form (`value(a) + " + " + value(b)`) was evaluated by
    // g++, which the golden outputs keep.
    std::vector<std::pair<NodeId, bool>> pending{{v, false}};  // (node, operands done)
    while (!pending.empty()) {
      auto [id, ready] = pending.back();
      const Node& x = node(id);
      if (x.is_const() || x.value_op() == ValueOp::Uniform || overrides_.count(id) || value_names_.count(id)) {
        pending.pop_back();
        continue;
      }
      if (ready) {
        pending.pop_back();
        if (id != v) value(id);  // its operands are named: no deeper than one level
        continue;
      }
      pending.back().second = true;
      for (NodeId a : x.args) pending.push_back({a, false});  // the last operand on top: visited first
    }
  }
  std::string expr;
  switch (n.value_op()) {
    case ValueOp::Const:
      switch (n.type) {
        case ValueType::Float: return glsl_literal(n.data[0]);
        case ValueType::Vec3: return glsl_vec3_literal(n.data.data());
        case ValueType::Mat3: {
          std::string s = "mat3(";
          for (std::size_t i = 0; i < 9; ++i) s += (i ? ", " : "") + glsl_float(static_cast<float>(n.data[i]));
          return s + ")";
        }
        case ValueType::Vec3Array: return array_global(v);
        case ValueType::Shape: break;
      }
      throw InternalError("constant of no GLSL type");
    case ValueOp::Uniform: {
      int param = n.attrs[attr::kParam];
      uniform_params_.insert(param);
      return uniform_name(module_->params[static_cast<std::size_t>(param)]);
    }
    case ValueOp::MakeVec3: expr = "vec3(" + value(n.args[0]) + ", " + value(n.args[1]) + ", " + value(n.args[2]) + ")"; break;
    case ValueOp::Add: expr = value(n.args[0]) + " + " + value(n.args[1]); break;
    case ValueOp::Mul: expr = value(n.args[0]) + " * " + value(n.args[1]); break;
    case ValueOp::MatMul: expr = value(n.args[0]) + " * " + value(n.args[1]); break;
    case ValueOp::Normalize:
      use_helper("sdfc_safe_normalize");
      expr = "sdfc_safe_normalize(" + value(n.args[0]) + ")";
      break;
    case ValueOp::RotAxisAngle:
      use_helper("sdfc_rotation_axis_angle");
      expr = "sdfc_rotation_axis_angle(" + value(n.args[0]) + ", " + value(n.args[1]) + ")";
      break;
    case ValueOp::RotEuler:
      use_helper("sdfc_rotation_euler");
      expr = "sdfc_rotation_euler(" + value(n.args[0]) + ")";
      break;
    case ValueOp::SinCosDegrees:
      use_helper("sdfc_sincos_degrees");
      expr = "sdfc_sincos_degrees(" + value(n.args[0]) + ")";
      break;
  }
  // Point-independent values are computed once, at the top of sceneSDF.
  std::string type = value_type_name(n.type);
  std::string name = fresh("v");
  prelude_.add("  " + type + " " + name + " = " + expr + ";", v);
  value_names_[v] = name;
  return name;
}

std::string GlslWriter::colour_var(const std::string& expr, NodeId owner) {
  std::string name = fresh("c");
  statement("vec3 " + name + " = " + expr + ";", owner);
  return name;
}

Task<std::string> GlslWriter::shape(NodeId id, std::string p) {
  for (auto it = memo_.rbegin(); it != memo_.rend(); ++it) {
    auto found = it->find({id, p});
    if (found != it->end()) {
      colour_ = found->second.second;
      co_return found->second.first;
    }
  }
  const Node& n = node(id);
  std::string d;
  if (n.kind() == KindId::Color && !colour_mode_) {
    d = co_await shape(n.kids[0], p);  // a colour alone writes no distance code
  } else {
    d = co_await emit_shape_kind(*this, id, p);
    // A leaf's colour is the default; a kind with children leaves the colour its code set, or the
    // colour of the child it reached last (the one child of a transform, fold or offset).
    if (n.kids.empty()) colour_ = glsl_vec3_literal(kDefaultColour);
  }
  memo_.back()[{id, p}] = {d, colour_};
  co_return d;
}

GlslCode GlslWriter::function_body(NodeId root, std::string& result) {
  prelude_ = {};
  body_ = {};
  memo_.assign(1, {});
  value_names_.clear();
  overrides_.clear();
  indent_ = 1;
  result = run_task(shape(root, "p"));
  GlslCode code = prelude_;
  code.append(body_);
  return code;
}

namespace {
GlslCode function_text(const std::string& signature, const GlslCode& body, const std::string& result) {
  GlslCode f;
  f.add(signature + " {");
  f.append(body);
  f.add("  return " + result + ";");
  f.add("}");
  return f;
}
}  // namespace

SceneGlsl GlslWriter::finish(NodeId root) {
  std::string d;
  GlslCode distance = function_body(root, d);
  SceneGlsl out = declarations();
  out.function = function_text("float sceneSDF(vec3 p)", distance, d);
  return out;
}

SceneGlsl GlslWriter::finish(NodeId root, const Module& coloured) {
  std::string d;
  GlslCode distance = function_body(root, d);
  // The colour function: the coloured module, every child evaluated (no culling: it runs once per
  // pixel, at the hit), colours written beside the distances. Names continue from sceneSDF's.
  const Module* distance_module = module_;
  const CullPlan* cull = cull_;
  module_ = &coloured;
  cull_ = nullptr;
  colour_mode_ = true;
  std::string unused;
  GlslCode colour = function_body(coloured.root, unused);
  const std::string c = colour_;
  colour_mode_ = false;
  module_ = distance_module;
  cull_ = cull;
  SceneGlsl out = declarations();
  out.function = function_text("float sceneSDF(vec3 p)", distance, d);
  out.colour_function = function_text("vec3 sceneColor(vec3 p)", colour, c);
  return out;
}

SceneGlsl GlslWriter::declarations() const {
  SceneGlsl out;
  for (int param : uniform_params_) {
    const Param& p = module_->params[static_cast<std::size_t>(param)];
    UniformInfo u{uniform_name(p), p.type == ParamType::Float ? "float" : "vec3",
                  p.type == ParamType::Vec3Array ? p.max_count : 0, p.name, "param", p.default_value, p.min, p.max};
    u.animate_rate = p.animate_rate;
    u.animate_bounce = p.animate_bounce;
    out.uniforms.push_back(u);
    if (p.type == ParamType::Vec3Array) {
      double n = static_cast<double>(p.default_value.size() / 3);
      out.uniforms.push_back({uniform_count_name(p), "int", 0, p.name, "count", {n}, {0.0}, {double(p.max_count)}});
      auto groups = group_params_.find(param);
      if (groups != group_params_.end()) {
        auto [size, count] = groups->second;
        std::vector<float> boxes = instance_group_boxes(p.default_value.data(), p.default_value.size() / 3, size, count);
        out.uniforms.push_back({param_groups_uniform_name(p.name), "vec3", 2 * count, p.name, "groups",
                                std::vector<double>(boxes.begin(), boxes.end()), {}, {}});
      }
    }
  }
  if (!table_texels_.empty()) {
    // Whole rows of the texture, the last one padded with zeros (spec/nodes.md, "Union tables").
    const std::size_t row = 4 * kTableTextureWidth;
    std::vector<double> texels(table_texels_.begin(), table_texels_.end());
    texels.resize((texels.size() + row - 1) / row * row, 0.0);
    out.uniforms.push_back({kTableTextureUniform, "sampler2D", 0, "", "tables", std::move(texels), {}, {}});
  }
  out.globals = globals_;
  for (const auto& h : helper_sources()) {
    if (!helpers_.count(h.name)) continue;
    std::size_t start = 0;
    while (start < h.code.size()) {
      std::size_t end = h.code.find('\n', start);
      if (end == std::string::npos) end = h.code.size();
      out.helpers.add(h.code.substr(start, end - start));
      start = end + 1;
    }
  }
  return out;
}

const Module& distance_module(const Module& coloured, const Module* distance, Module& stripped) {
  if (!uses_colour(coloured)) return coloured;
  if (distance) return *distance;
  stripped = without_colour(coloured);
  return stripped;
}

SceneGlsl emit_scene(const Module& coloured, Target target, bool cull, bool tables, TableData table_data,
                     const Module* distance) {
  Module stripped;
  const CullPlan plan = cull ? plan_culling(distance_module(coloured, distance, stripped), tables) : CullPlan{};
  return emit_scene(coloured, target, cull ? &plan : nullptr, table_data, distance);
}

SceneGlsl emit_scene(const Module& coloured, Target target, const CullPlan* cull_plan, TableData table_data,
                     const Module* distance) {
  // sceneSDF from the field without colours (`distance`, or the module with its colours stripped),
  // so that it is the code the same scene without colour gets; sceneColor, when the scene has
  // colour, from the module itself.
  const bool colour = uses_colour(coloured);
  Module stripped;
  const Module& m = distance_module(coloured, distance, stripped);
  const bool cull = cull_plan != nullptr;
  const CullPlan& plan = cull ? *cull_plan : CullPlan{};
  GlslWriter w(m, target, cull_plan, table_data);
  SceneGlsl out = colour ? w.finish(m.root, coloured) : w.finish(m.root);
  // Every line's owner names a node of the module sceneSDF was written from (driver.h,
  // validate_generated): the colour function's, of the other module, name none.
  for (NodeId& owner : out.colour_function.owners) owner = kNoNode;
  out.lipschitz = scene_lipschitz(m);
  out.divided = has_divide(m);
  out.bounds = scene_bounds(m);
  out.cull = cull;
  // sceneColor is written from the coloured module without culling, where copies that sceneSDF's
  // module merged may stay apart: the larger of the two.
  out.loop_iterations = loop_iterations(m, cull ? &plan : nullptr);
  if (colour) out.loop_iterations = std::max(out.loop_iterations, loop_iterations(coloured, nullptr));
  return out;
}

std::vector<Std140Member> std140_layout(const std::vector<UniformInfo>& uniforms) {
  std::vector<Std140Member> out;
  std::size_t at = 0;
  for (const auto& u : uniforms) {
    if (u.type == "sampler2D") continue;
    // Base alignment and size of one element (GLSL 4.50, 7.6.2.2): scalars 4, vec2 8, vec3 16 with
    // size 12, vec4 16; an array's elements are padded to a multiple of 16, its alignment 16.
    std::size_t align = 4, size = 4;
    if (u.type == "vec2") align = size = 8;
    else if (u.type == "vec3") align = 16, size = 12;
    else if (u.type == "vec4") align = size = 16;
    else if (u.type != "float" && u.type != "int") throw InternalError("std140_layout: no rule for uniform type " + u.type);
    Std140Member m;
    m.name = u.name;
    if (u.array_size) {
      m.array_stride = (size + 15) / 16 * 16;
      align = 16;
      size = m.array_stride * u.array_size;
    }
    at = (at + align - 1) / align * align;
    m.offset = at;
    m.size = size;
    at += size;
    out.push_back(m);
  }
  return out;
}

std::size_t std140_block_size(const std::vector<Std140Member>& members) {
  std::size_t end = 0;
  for (const auto& m : members) end = std::max(end, m.offset + m.size);
  return (end + 15) / 16 * 16;
}

namespace {
// " = VALUE" for a scalar or vector's default; "" for arrays and samplers, which take none.
std::string value_initializer(const UniformInfo& u) {
  if (u.array_size) return "";
  if (u.type == "int") return " = " + std::to_string(static_cast<long long>(u.default_value[0]));
  if (u.type == "float") return " = " + glsl_float(static_cast<float>(u.default_value[0]));
  if (u.type == "vec3") return " = " + glsl_vec3_literal(u.default_value.data());
  if (u.type == "vec2")
    return " = vec2(" + glsl_float(static_cast<float>(u.default_value[0])) + ", " +
           glsl_float(static_cast<float>(u.default_value[1])) + ")";
  return "";
}
}  // namespace

std::string uniform_initializer(const UniformInfo& u, Target target) {
  // Only desktop GLSL takes initializers on uniforms: GLSL ES 3.00 has none, Vulkan's block
  // members none (and Shadertoy's constants are not uniforms).
  return target == Target::Glsl410 ? value_initializer(u) : "";
}

bool uniform_must_be_set(const UniformInfo& u, Target target) {
  return target != Target::Shadertoy && uniform_initializer(u, target).empty();
}

GlslCode declare_uniforms(const std::vector<UniformInfo>& uniforms, Target target, const VulkanBlock& vulkan) {
  GlslCode c;
  if (uniforms.empty()) return c;
  auto decl = [&](const UniformInfo& u) {
    std::string s = u.type + " " + u.name;
    if (u.array_size) s += "[" + std::to_string(u.array_size) + "]";
    return s;
  };
  if (target == Target::Shadertoy) {
    // Shadertoy has no custom uniforms: each param is a constant with its default (edit the value
    // there), and the viewport is Shadertoy's own iResolution.
    if (std::any_of(uniforms.begin(), uniforms.end(), [](const UniformInfo& u) { return u.animate_rate != 0; })) {
      // Param::value_at in float without forming max - min, 2 (max - min) or default - min, which
      // overflow for a range of +-2e38 (issue 26): the cycle's phase is computed from constants in
      // [0, 1] and the rate per cycle, and the ends are mixed by it term by term (finite for any
      // float ends; GLSL's mix() may be lowered as lo + f (hi - lo), which is not).
      c.add("// An animated param's value: its cycle's phase (wrap: min to max; bounce: min, max, min) mixes its ends.");
      c.add("float sdfc_animated(float lo, float hi, float phase, bool bounce) {");
      c.add("  float f = fract(phase);");
      c.add("  if (bounce) f = 1.0 - abs(2.0 * f - 1.0);");
      c.add("  return lo * (1.0 - f) + hi * f;");
      c.add("}");
    }
    for (const auto& u : uniforms) {
      if (u.role == "viewport") {
        c.add("#define " + u.name + " iResolution.xy");
      } else if (u.animate_rate != 0) {
        // Param::value_at with Shadertoy's iTime for t: x / period = (default - min) / period +
        // (rate / period) t, the period max - min (wrap) or twice it (bounce), both in double here.
        auto f = [](double v) { return glsl_float(static_cast<float>(v)); };
        const double lo = u.min[0], hi = u.max[0], period = (u.animate_bounce ? 2.0 : 1.0) * (hi - lo);
        const double start = (u.default_value[0] - lo) / period, per_second = u.animate_rate / period;
        c.add("#define " + u.name + " sdfc_animated(" + f(lo) + ", " + f(hi) + ", " + f(start) + " + " + f(per_second) + " * iTime, " +
              (u.animate_bounce ? "true" : "false") + ")  // animated: " + (u.animate_bounce ? "bounces" : "wraps") + " through [" +
              f(lo) + ", " + f(hi) + "]");
      } else if (u.array_size) {
        std::string list;
        for (std::size_t i = 0; i < u.array_size; ++i) {
          double zero[3] = {0, 0, 0};
          const double* v = 3 * i + 2 < u.default_value.size() ? u.default_value.data() + 3 * i : zero;
          list += (i ? ", " : "") + glsl_vec3_literal(v);
        }
        c.add("const " + decl(u) + " = " + u.type + "[" + std::to_string(u.array_size) + "](" + list + ");");
      } else {
        c.add("const " + decl(u) + value_initializer(u) + ";");
      }
    }
    return c;
  }
  auto is_texture = [](const UniformInfo& u) { return u.type == "sampler2D"; };
  if (target == Target::Vulkan450) {
    // Vulkan GLSL has no loose uniforms: one std140 block, members read by their plain names; the
    // tables' texture is a combined image sampler of its own.
    if (!std::all_of(uniforms.begin(), uniforms.end(), is_texture)) {
      c.add("layout(std140, set = " + std::to_string(vulkan.set) + ", binding = " + std::to_string(vulkan.binding) +
            ") uniform " + vulkan.name + " {");
      for (const auto& u : uniforms)
        if (!is_texture(u)) c.add("  " + decl(u) + ";");
      c.add("};");
    }
    for (const auto& u : uniforms)
      if (is_texture(u))
        c.add("layout(set = " + std::to_string(vulkan.set) + ", binding = " + std::to_string(vulkan.texture_binding()) +
              ") uniform " + decl(u) + ";");
    return c;
  }
  for (const auto& u : uniforms) {
    // GLSL ES gives samplers lowp by default, which would round the tables' floats.
    if (is_texture(u)) c.add(std::string("uniform ") + (target == Target::Glsl300es ? "highp " : "") + decl(u) + ";");
    else c.add("uniform " + decl(u) + uniform_initializer(u, target) + ";");
  }
  return c;
}

GlslCode assemble_snippet(const SceneGlsl& s, Target target, const std::string& source_name) {
  GlslCode c;
  c.add("// Generated by sdfc " SDFC_VERSION " from " + comment_safe_name(source_name) + " for " + target_name(target) + ". Do not edit.");
  c.add("// float sceneSDF(vec3 p): signed distance to the scene at p.");
  if (!s.colour_function.lines.empty()) c.add("// vec3 sceneColor(vec3 p): the albedo of the surface nearest p (linear RGB, each in [0, 1]).");
  c.append(declare_uniforms(s.uniforms, target, s.vulkan));
  c.append(s.globals);
  c.append(s.helpers);
  c.append(s.function);
  c.append(s.colour_function);
  return c;
}

}  // namespace sdfc
