// A complete fragment shader around sceneSDF: camera uniforms, the sphere-tracing loop with the
// scene's march settings, and only the effects the scene's render block enables — a scene without
// shadows has no shadow function, one with normal shading has no lighting code. The CPU renderer
// (runtime/render/cpu_renderer.cpp) is this file's twin, operation for operation.
#include <cmath>
#include <limits>

#include "glsl/emit.h"
#include "support/float_format.h"

namespace sdfc {

namespace {

std::string f(double v) { return glsl_float(static_cast<float>(v)); }
std::string v3(const std::array<double, 3>& v) { return "vec3(" + f(v[0]) + ", " + f(v[1]) + ", " + f(v[2]) + ")"; }

std::array<double, 3> normalized(const std::array<double, 3>& v) {
  double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] / l, v[1] / l, v[2] / l};
}

void add_lines(GlslCode& c, const std::string& text) {
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    c.add(text.substr(start, end - start));
    start = end + 1;
  }
}

}  // namespace

std::array<double, 3> decode_octahedral_normal(double ex, double ey) {
  double z = 1.0 - std::abs(ex) - std::abs(ey);
  double x = ex, y = ey;
  if (z < 0.0) {
    x = (1.0 - std::abs(ey)) * (ex >= 0.0 ? 1.0 : -1.0);
    y = (1.0 - std::abs(ex)) * (ey >= 0.0 ? 1.0 : -1.0);
  }
  double l = std::sqrt(x * x + y * y + z * z);
  return {x / l, y / l, z / l};
}

std::vector<ClipSide> ray_clip_sides(const SceneGlsl& s, const RenderSettings& r) {
  return ray_clip_sides(s.bounds, s.cull && r.cull, r);
}

std::vector<ClipSide> ray_clip_sides(const Bounds& b, bool cull, const RenderSettings& r) {
  std::vector<ClipSide> sides;
  if (!cull || b.empty || !b.any_side()) return sides;
  // A hit is registered where the distance is below epsilon (times t when relative, and t stays
  // below max_distance), which lies within epsilon / growth of the box; plus a margin for rounding.
  double eps = r.march.epsilon * (r.march.epsilon_mode == EpsilonMode::Relative ? std::max(1.0, r.march.max_distance) : 1.0);
  double size = 1;
  for (int a = 0; a < 3; ++a) {
    if (std::isfinite(b.lo[a])) size = std::max(size, std::abs(b.lo[a]));
    if (std::isfinite(b.hi[a])) size = std::max(size, std::abs(b.hi[a]));
  }
  double pad = 2 * eps / b.growth + 1e-4 * size;
  auto up = [](double v) {
    float f = static_cast<float>(v);
    return f < v ? std::nextafter(f, std::numeric_limits<float>::max()) : f;
  };
  // A side beyond 1e30 clips nothing a ray reaches (max_distance is far below it), and a tiny growth
  // (an ellipsoid of radii 1e-38 and 2.4: 4e-39) pads a side past float's range, where its constant
  // would be inf: such a side is left out.
  auto reachable = [](double v) { return std::fabs(v) <= 1e30; };
  for (int a = 0; a < 3; ++a) {
    if (std::isfinite(b.lo[a]) && reachable(b.lo[a] - pad)) sides.push_back({a, -1.0f, up(-(b.lo[a] - pad))});
    if (std::isfinite(b.hi[a]) && reachable(b.hi[a] + pad)) sides.push_back({a, 1.0f, up(b.hi[a] + pad)});
  }
  return sides;
}

namespace {
// The clipping function both marchers call: [t0, t1] narrowed to the part of the ray inside the
// box; false when the ray misses it. The CPU renderer's clip_ray is its twin.
std::string clip_function(const std::vector<ClipSide>& sides) {
  std::string c = "// The ray's part inside the scene's box: t0 and t1 narrowed to it; false when it misses.\n"
                  "bool sdfc_clip(vec3 ro, vec3 rd, inout float t0, inout float t1) {\n"
                  "  float u;\n"
                  "  float w;\n";
  for (const auto& s : sides) {
    std::string axis(1, "xyz"[s.axis]);
    c += s.sign > 0 ? "  u = rd." + axis + ";\n  w = " + f(s.limit) + " - ro." + axis + ";\n"
                    : "  u = -rd." + axis + ";\n  w = " + f(s.limit) + " + ro." + axis + ";\n";
    c += "  if (u > 1e-20) t1 = min(t1, w / u);\n"
         "  else if (u < -1e-20) t0 = max(t0, w / u);\n"
         "  else if (w < 0.0) return false;\n";
  }
  return c + "  return t0 <= t1;\n}\n";
}
}  // namespace

std::vector<UniformInfo> full_shader_uniforms(const RenderSettings& r) {
  auto vec = [](const std::array<double, 3>& a) { return std::vector<double>(a.begin(), a.end()); };
  return {
      {kResolutionUniform, "vec2", 0, "", "viewport", {900, 900}, {1, 1}, {16384, 16384}},
      {kCameraPositionUniform, "vec3", 0, "", "camera", vec(r.camera_position), {}, {}},
      {kCameraTargetUniform, "vec3", 0, "", "camera", vec(r.camera_target), {}, {}},
      {kCameraFovUniform, "float", 0, "", "camera", {r.fov}, {1}, {179}},
  };
}

std::string march_function(const RenderSettings& r, double lipschitz, bool clip) {
  const MarchSettings& m = r.march;
  std::string eps = m.epsilon_mode == EpsilonMode::Relative ? "SDFC_EPSILON * max(t, 1.0)" : "SDFC_EPSILON";
  // The safe step is d / L for a scene whose Lipschitz bound L exceeds 1, times the user's step
  // scale; when the factor is exactly 1 (the common case) the loop pays nothing for it.
  std::string step = march_step_factor(m, lipschitz) != 1.0 ? "d * " + f(march_step_factor(m, lipschitz)) : "d";
  const std::string end = clip ? "t_end" : "SDFC_MAX_DISTANCE";
  std::string head = "const int SDFC_MAX_STEPS = " + std::to_string(m.max_steps) + ";\n" +
                     "const float SDFC_EPSILON = " + f(m.epsilon) + ";\n" +
                     "const float SDFC_MAX_DISTANCE = " + f(m.max_distance) + ";\n";
  const std::string start = "  float t = 0.0;\n"
                            "  steps = 0;\n" +
                            std::string(clip ? "  float t_end = SDFC_MAX_DISTANCE;\n"
                                               "  if (!sdfc_clip(ro, rd, t, t_end)) return -1.0;  // starts where the ray enters the box\n"
                                             : "");
  if (m.method == MarchMethod::Relaxed) {
    // The CPU renderer's march (runtime/render/cpu_renderer.cpp, RelaxedStep) is this loop's twin.
    return head + "const float SDFC_RELAXATION = " + f(m.relaxation) + ";\n" +
           "// Over-relaxed sphere tracing (Keinert et al. 2014), for primary and hard shadow rays alike: each\n"
           "// step is SDFC_RELAXATION times the safe radius r while the unbounding spheres of successive\n"
           "// points overlap (r + r_prev >= the step between them: the segment is covered, no surface can lie\n"
           "// on it). Where they do not, the ray goes back to the previous point's safe step and goes on\n"
           "// unrelaxed. sdfc_relax_back: true when it went back (the new point is evaluated next).\n"
           "bool sdfc_relax_back(float r, inout float t, inout float omega, inout float r_prev, inout float taken) {\n"
           "  if (!(omega > 1.0 && r + r_prev < taken)) return false;\n"
           "  t = t - taken + r_prev;\n"
           "  taken = r_prev;\n"
           "  omega = 1.0;\n"
           "  return true;\n"
           "}\n"
           "// One relaxed step from t; false once the ray is past t_end. A relaxed step past the end may\n"
           "// have skipped a surface before it: the safe step is taken instead where that stays inside.\n"
           "bool sdfc_relax_advance(float r, inout float t, inout float omega, inout float r_prev, inout float taken,\n"
           "                        float t_end) {\n"
           "  r_prev = r;\n"
           "  taken = omega * r;\n"
           "  t += taken;\n"
           "  if (t <= t_end) return true;\n"
           "  if (!(omega > 1.0 && t - taken + r_prev <= t_end)) return false;\n"
           "  t = t - taken + r_prev;\n"
           "  taken = r_prev;\n"
           "  omega = 1.0;\n"
           "  return true;\n"
           "}\n"
           "// Returns the distance along the ray (negative: no hit) and the steps taken (evaluations, the\n"
           "// failed ones included).\n"
           "float sdfc_march(vec3 ro, vec3 rd, out int steps) {\n" + start +
           (clip ? "" : "  float t_end = SDFC_MAX_DISTANCE;\n") +
           "  float omega = SDFC_RELAXATION;\n"
           "  float r_prev = 0.0;\n"
           "  float taken = 0.0;  // the step that reached t\n"
           "  for (int i = 0; i < SDFC_MAX_STEPS; ++i) {\n"
           "    float d = sceneSDF(ro + rd * t);\n"
           "    steps = i + 1;\n"
           "    float r = " + step + ";\n"
           "    if (sdfc_relax_back(r, t, omega, r_prev, taken)) continue;\n"
           "    if (d < " + eps + ") return t;\n"
           "    if (!sdfc_relax_advance(r, t, omega, r_prev, taken, t_end)) break;\n"
           "  }\n"
           "  return -1.0;\n"
           "}\n";
  }
  return head +
         "// Sphere tracing: returns the distance along the ray (negative: no hit) and the steps taken.\n"
         "float sdfc_march(vec3 ro, vec3 rd, out int steps) {\n" + start +
         "  for (int i = 0; i < SDFC_MAX_STEPS; ++i) {\n"
         "    float d = sceneSDF(ro + rd * t);\n"
         "    steps = i + 1;\n"
         "    if (d < " + eps + ") return t;\n"
         "    t += " + step + ";\n"
         "    if (t > " + end + ") break;\n"
         "  }\n"
         "  return -1.0;\n"
         "}\n";
}

// The factor between the normal's difference vector g and the field's gradient: g = scale * grad
// to first order (forward: h; central: 2 h; tetrahedral: the four corners' k k^T sum to 4 I, 4 h).
double gradient_scale(const MarchSettings& m) {
  switch (m.normals) {
    case NormalMethod::Forward: return m.normal_step;
    case NormalMethod::Central: return 2.0 * m.normal_step;
    case NormalMethod::Tetrahedral: return 4.0 * m.normal_step;
  }
  return 1.0;
}

// With `slope`, the field's gradient norm too (sdfc_normal_and_slope's w): where the field has
// divided parts, ambient occlusion reads value / slope, the distance to first order.
std::string normal_function(const MarchSettings& m, bool slope) {
  std::string h = f(m.normal_step);
  std::string body;
  switch (m.normals) {
    case NormalMethod::Forward:
      body = "  float d = sceneSDF(p);\n"
             "  vec3 g = vec3(sceneSDF(p + vec3(" + h + ", 0.0, 0.0)) - d, sceneSDF(p + vec3(0.0, " + h + ", 0.0)) - d,\n"
             "                sceneSDF(p + vec3(0.0, 0.0, " + h + ")) - d);\n";
      break;
    case NormalMethod::Central:
      body = "  vec3 g = vec3(sceneSDF(p + vec3(" + h + ", 0.0, 0.0)) - sceneSDF(p - vec3(" + h + ", 0.0, 0.0)),\n"
             "                sceneSDF(p + vec3(0.0, " + h + ", 0.0)) - sceneSDF(p - vec3(0.0, " + h + ", 0.0)),\n"
             "                sceneSDF(p + vec3(0.0, 0.0, " + h + ")) - sceneSDF(p - vec3(0.0, 0.0, " + h + ")));\n";
      break;
    case NormalMethod::Tetrahedral:
      body = "  const vec2 k = vec2(1.0, -1.0);\n"
             "  vec3 g = k.xyy * sceneSDF(p + k.xyy * " + h + ") + k.yyx * sceneSDF(p + k.yyx * " + h + ") +\n"
             "           k.yxy * sceneSDF(p + k.yxy * " + h + ") + k.xxx * sceneSDF(p + k.xxx * " + h + ");\n";
      break;
  }
  if (slope)
    return "vec4 sdfc_normal_and_slope(vec3 p) {\n" + body +
           "  float l = length(g);\n"
           "  return l > 0.0 ? vec4(g / l, l / " + f(gradient_scale(m)) + ") : vec4(0.0, 1.0, 0.0, 1.0);\n"
           "}\n"
           "vec3 sdfc_normal(vec3 p) { return sdfc_normal_and_slope(p).xyz; }\n";
  return "vec3 sdfc_normal(vec3 p) {\n" + body +
         "  float l = length(g);\n"
         "  return l > 0.0 ? g / l : vec3(0.0, 1.0, 0.0);\n"
         "}\n";
}

namespace {
// The shadow ray towards a light from the hit `pos`, started 0.002 along the normal (outside the
// hit's epsilon shell): one spelling for the shading and for Geometry's shadow target, which the
// march tests hold to the CPU twin's (cpu_renderer.cpp, shadows).
std::string shadow_ray(const std::string& normal, const std::string& light_direction) {
  return "sdfc_shadow(pos + " + normal + " * 0.002, " + light_direction + ")";
}

// Shadertoy's main body reads the orbiting eye (above) where the others read the camera uniform.
std::string with_eye(std::string text, std::size_t main_at, Target target) {
  if (target != Target::Shadertoy) return text;
  const std::string from = "sdfc_camera_position", to = "sdfc_eye";
  std::size_t at = text.find("}\n", text.find("sdfc_eye = sdfc_camera_target", main_at));  // past the orbit block
  for (at = text.find(from, at); at != std::string::npos; at = text.find(from, at + to.size())) text.replace(at, from.size(), to);
  return text;
}
}  // namespace

GlslCode assemble_full_shader(const SceneGlsl& s, Target target, const std::string& source_name, const RenderSettings& r,
                              RenderMode mode) {
  GlslCode c;
  for (const auto& line : target_preamble(target)) c.add(line);
  c.add("// Generated by sdfc " SDFC_VERSION " from " + comment_safe_name(source_name) + " for " + target_name(target) + ". Do not edit.");
  c.add(target == Target::Shadertoy
            ? "// A complete Shadertoy image shader: paste it into a new shader's Image tab. Params are constants below."
            : "// A complete fragment shader: draw one full-screen triangle or quad; set the uniforms below.");
  std::vector<UniformInfo> uniforms = s.uniforms;
  for (const auto& u : full_shader_uniforms(r)) uniforms.push_back(u);
  c.append(declare_uniforms(uniforms, target, s.vulkan));
  // Geometry writes a second float target, the shadow rays' counts (below); two outputs need
  // explicit locations. Shadertoy has one output only: no shadow target there.
  const bool shadow_target = mode == RenderMode::Geometry && target != Target::Shadertoy;
  if (shadow_target) {
    c.add("layout(location = 0) out vec4 sdfc_frag_color;");
    c.add("layout(location = 1) out vec4 sdfc_frag_shadows;");
  } else if (target != Target::Shadertoy) {
    c.add(target_frag_output(target, "sdfc_frag_color"));
  }
  c.append(s.globals);
  c.append(s.helpers);
  c.append(s.function);
  c.append(s.colour_function);
  std::vector<ClipSide> sides = ray_clip_sides(s, r);
  const bool clip = !sides.empty();
  std::string text = clip ? clip_function(sides) : "";
  text += march_function(r, s.lipschitz, clip);
  // Shadow rays end where they leave the box (or at max_distance).
  const std::string shadow_end = clip ? "t_end" : "SDFC_MAX_DISTANCE";
  const std::string shadow_clip = clip ? "  float t_start = 0.0;\n"
                                         "  float t_end = SDFC_MAX_DISTANCE;\n"
                                         "  if (!sdfc_clip(ro, rd, t_start, t_end)) return 1.0;\n"
                                       : "";
  bool shaded = mode == RenderMode::Shaded;
  bool lit = shaded && r.shading == Shading::Lit;
  // The shadow functions: for the lit shading, and for Geometry's shadow target, which traces the
  // same rays from the same points (and counts their steps) so that the tests can hold them to the
  // CPU twin ray by ray.
  const bool shadow_rays = (lit || (shadow_target && r.shading == Shading::Lit)) && r.shadows != Shadows::None;
  // Geometry counts every shadow-ray evaluation; the other modes pay nothing for it.
  const std::string count = shadow_target ? "    sdfc_shadow_steps += 1;\n" : "";
  if (shadow_target && shadow_rays) text += "int sdfc_shadow_steps = 0;  // evaluations on this pixel's shadow rays\n";
  // Occlusion by value / |gradient| only where the field has divided parts: elsewhere the gradient
  // is 1 and the scene pays nothing for it.
  const bool occlusion_slope = lit && r.ambient_occlusion && s.divided;
  if (shaded || mode == RenderMode::Geometry) text += normal_function(r.march, occlusion_slope);
  if (mode == RenderMode::Geometry)
    text += "vec2 sdfc_octahedral(vec3 n) {\n"
            "  n /= abs(n.x) + abs(n.y) + abs(n.z);\n"
            "  vec2 s = vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);\n"
            "  return n.z >= 0.0 ? n.xy : (1.0 - abs(n.yx)) * s;\n"
            "}\n";
  // Shadow rays step as the march does: the safe step h / L (times step_scale), relaxed when the
  // march is; at most march.shadow_steps steps.
  const double factor = march_step_factor(r.march, s.lipschitz);
  const std::string safe_h = factor != 1.0 ? "h * " + f(factor) : "h";
  const std::string shadow_steps = std::to_string(r.march.shadow_steps);
  const std::string shadow_eps = r.march.shadow_epsilon > 0.0 ? f(r.march.shadow_epsilon) : "SDFC_EPSILON";
  if (shadow_rays && r.shadows == Shadows::Hard && r.march.method == MarchMethod::Relaxed)
    text += "// Hard shadows, relaxed as sdfc_march is.\n"
            "float sdfc_shadow(vec3 ro, vec3 rd) {\n" + shadow_clip +
            (clip ? "" : "  float t_end = SDFC_MAX_DISTANCE;\n") +
            "  float t = 0.01;\n"
            "  float omega = SDFC_RELAXATION;\n"
            "  float r_prev = 0.0;\n"
            "  float taken = 0.0;\n"
            "  for (int i = 0; i < " + shadow_steps + "; ++i) {\n"
            "    float h = sceneSDF(ro + rd * t);\n" + count +
            "    float r = " + safe_h + ";\n"
            "    if (sdfc_relax_back(r, t, omega, r_prev, taken)) continue;\n"
            "    if (h < " + shadow_eps + ") return 0.0;\n"
            "    if (!sdfc_relax_advance(r, t, omega, r_prev, taken, t_end)) break;\n"
            "  }\n"
            "  return 1.0;\n"
            "}\n";
  else if (shadow_rays && r.shadows == Shadows::Hard)
    text += "float sdfc_shadow(vec3 ro, vec3 rd) {\n" + shadow_clip +
            "  float t = 0.01;\n"
            "  for (int i = 0; i < " + shadow_steps + "; ++i) {\n"
            "    float h = sceneSDF(ro + rd * t);\n" + count +
            "    if (h < " + shadow_eps + ") return 0.0;\n"
            "    t += " + safe_h + ";\n"
            "    if (t > " + shadow_end + ") break;\n"
            "  }\n"
            "  return 1.0;\n"
            "}\n";
  if (shadow_rays && r.shadows == Shadows::Soft)
    text += "// Penumbra from the closest miss along the shadow ray (Quilez's soft shadows).\n"
            "float sdfc_shadow(vec3 ro, vec3 rd) {\n" + shadow_clip +
            "  float res = 1.0;\n"
            "  float t = 0.01;\n"
            "  for (int i = 0; i < " + shadow_steps + "; ++i) {\n"
            "    float h = sceneSDF(ro + rd * t);\n" + count +
            "    res = min(res, " + f(r.shadow_softness) + " * h / t);\n"
            "    t += clamp(" + safe_h + ", 0.01, " + f(r.march.shadow_max_step) + ");\n"
            "    if (res < 0.001 || t > " + shadow_end + ") break;\n"
            "  }\n"
            "  return clamp(res, 0.0, 1.0);\n"
            "}\n";
  if (lit && r.ambient_occlusion)
    text += std::string(occlusion_slope ? "float sdfc_ambient_occlusion(vec3 p, vec3 n, float slope) {\n"
                                        : "float sdfc_ambient_occlusion(vec3 p, vec3 n) {\n") +
            "  float occ = 0.0;\n"
            "  float sca = 1.0;\n"
            "  for (int i = 0; i < 5; ++i) {\n"
            "    float h = 0.01 + 0.03 * float(i);\n" +
            (occlusion_slope ? "    occ += (h - sceneSDF(p + h * n) / slope) * sca;\n" : "    occ += (h - sceneSDF(p + h * n)) * sca;\n") +
            "    sca *= 0.95;\n"
            "  }\n"
            "  return clamp(1.0 - 3.0 * occ, 0.0, 1.0);\n"
            "}\n";
  // The camera's normalize, spelled as the CPU twin computes it: llvmpipe's normalize() multiplies
  // by an approximate inversesqrt, which left ray directions an ulp off the twin's v / length(v) and
  // moved a grazing ray's step count (issue 28: tests/march_test.cpp holds the two ray by ray).
  text += "vec3 sdfc_unit(vec3 v) {\n"
          "  return v / length(v);\n"
          "}\n";
  const std::size_t main_at = text.size();
  if (target == Target::Shadertoy)
    // Shadertoy's iMouse orbits the camera about its target: x turns it (a full turn across the
    // view), y tilts it; before any click iMouse is zero and the render block's camera stands.
    text += "void mainImage(out vec4 sdfc_frag_color, in vec2 frag) {\n"
            "  vec3 sdfc_eye = sdfc_camera_position;\n"
            "  if (iMouse.x > 0.0 || iMouse.y > 0.0) {\n"
            "    vec3 o = sdfc_camera_position - sdfc_camera_target;\n"
            "    float r = length(o);\n"
            "    float yaw = atan(o.x, o.z) - 6.2831853 * (iMouse.x / iResolution.x - 0.5);\n"
            "    float pitch = clamp(asin(clamp(o.y / max(r, 1e-6), -1.0, 1.0)) + 3.0 * (iMouse.y / iResolution.y - 0.5), -1.5, 1.5);\n"
            "    sdfc_eye = sdfc_camera_target + r * vec3(cos(pitch) * sin(yaw), sin(pitch), cos(pitch) * cos(yaw));\n"
            "  }\n";
  else
    text += "void main() {\n  vec2 frag = gl_FragCoord.xy;\n";
  if (target == Target::Vulkan450) text += "  frag.y = sdfc_resolution.y - frag.y;  // Vulkan's window origin is the top left\n";
  text += "  vec2 uv = (2.0 * frag - sdfc_resolution) / sdfc_resolution.y;\n"
          "  vec3 forward = sdfc_unit(sdfc_camera_target - sdfc_camera_position);\n"
          "  vec3 side = cross(forward, vec3(0.0, 1.0, 0.0));\n"
          "  vec3 right = length(side) > 0.0 ? sdfc_unit(side) : vec3(1.0, 0.0, 0.0);\n"
          "  vec3 up = cross(right, forward);\n"
          "  float focal = 1.0 / tan(radians(sdfc_camera_fov) * 0.5);\n"
          "  vec3 rd = sdfc_unit(uv.x * right + uv.y * up + focal * forward);\n"
          "  int steps;\n"
          "  float t = sdfc_march(sdfc_camera_position, rd, steps);\n";
  if (mode == RenderMode::Geometry) {
    text += "  vec2 n = vec2(0.0);\n";
    if (shadow_target) text += "  vec4 shadows = vec4(0.0);  // steps, rays, the sum of their results, 0\n";
    text += "  if (t >= 0.0) {\n"
            "    vec3 pos = sdfc_camera_position + rd * t;\n"
            "    vec3 normal = sdfc_normal(pos);\n"
            "    n = sdfc_octahedral(normal);\n";
    // The lit shading's shadow rays, light by light, from the same point as in Shaded.
    if (shadow_target && shadow_rays)
      for (const auto& l : r.lights)
        text += "    {\n"
                "      float facing = dot(normal, " + v3(normalized(l.direction)) + ");\n"
                "      if (facing > 0.0) shadows.yz += vec2(1.0, " + shadow_ray("normal", v3(normalized(l.direction))) + ");\n"
                "    }\n";
    text += "  }\n"
            "  sdfc_frag_color = vec4(n, t, float(steps));\n";
    if (shadow_target) {
      if (shadow_rays) text += "  shadows.x = float(sdfc_shadow_steps);\n";
      text += "  sdfc_frag_shadows = shadows;\n";
    }
    text += "}\n";
    add_lines(c, with_eye(text, main_at, target));
    return c;
  }
  if (mode == RenderMode::HitMask) {
    text += "  sdfc_frag_color = vec4(vec3(t >= 0.0 ? 1.0 : 0.0), 1.0);\n}\n";
    add_lines(c, with_eye(text, main_at, target));
    return c;
  }
  if (!shaded) {
    // Steps per pixel, black (none) through red to yellow (the maximum), as in the seed report.
    text += "  float s = float(steps) / float(SDFC_MAX_STEPS);\n"
            "  sdfc_frag_color = vec4(min(1.0, 2.0 * s), max(0.0, 2.0 * s - 1.0), 0.0, 1.0);\n"
            "}\n";
    add_lines(c, with_eye(text, main_at, target));
    return c;
  }
  text += "  vec3 color = mix(" + v3(r.background_bottom) + ", " + v3(r.background_top) + ", 0.5 + 0.5 * rd.y);\n"
          "  if (t >= 0.0) {\n"
          "    vec3 pos = sdfc_camera_position + rd * t;\n" +
          std::string(occlusion_slope ? "    vec4 normal_and_slope = sdfc_normal_and_slope(pos);\n"
                                        "    vec3 n = normal_and_slope.xyz;\n"
                                      : "    vec3 n = sdfc_normal(pos);\n");
  if (!lit) {
    text += "    color = 0.5 + 0.5 * n;  // normal colours, as in the seed report's balls\n";
  } else {
    std::string ambient = f(r.ambient);
    if (r.ambient_occlusion) ambient += occlusion_slope ? " * sdfc_ambient_occlusion(pos, n, normal_and_slope.w)" : " * sdfc_ambient_occlusion(pos, n)";
    // The scene's colour where it has one (spec/nodes.md, "Colour"), else the default grey.
    const std::string albedo = s.colour_function.lines.empty() ? glsl_vec3_literal(kDefaultColour) : "sceneColor(pos)";
    text += "    vec3 albedo = " + albedo + ";\n"
            "    vec3 light = albedo * " + ambient + ";\n";
    for (const auto& l : r.lights) {
      std::string dir = v3(normalized(l.direction));
      std::string color = v3({l.color[0] * l.intensity, l.color[1] * l.intensity, l.color[2] * l.intensity});
      if (r.shadows == Shadows::None) {
        text += "    light += albedo * " + color + " * max(dot(n, " + dir + "), 0.0);\n";
        continue;
      }
      // A surface facing away from the light gets none of it, shadowed or not: no shadow ray there.
      text += "    {\n"
              "      float facing = dot(n, " + dir + ");\n"
              "      if (facing > 0.0) light += albedo * " + color + " * facing * " + shadow_ray("n", dir) + ";\n"
              "    }\n";
    }
    text += "    color = light;\n";
  }
  if (r.fog) text += "    color = mix(color, " + v3(r.fog_color) + ", 1.0 - exp(-" + f(r.fog_density) + " * t));\n";
  text += "  }\n"
          "  sdfc_frag_color = vec4(pow(clamp(color, 0.0, 1.0), vec3(0.4545)), 1.0);\n"
          "}\n";
  add_lines(c, with_eye(text, main_at, target));
  return c;
}

}  // namespace sdfc
