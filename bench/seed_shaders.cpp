#include "seed_shaders.h"

#include "support/float_format.h"

namespace sdfc::bench {

namespace {

std::string f(double v) { return glsl_float(static_cast<float>(v)); }

// The camera, ray and march of the generated shader written the seed report's way (its Listing 1,
// with the scene's epsilon rule and constants instead of its own, so both do the same steps).
std::string common_head(const RenderSettings& r, double step_factor) {
  const MarchSettings& m = r.march;
  std::string eps = m.epsilon_mode == EpsilonMode::Relative ? "SURFACE_DIST * max(dist, 1.0)" : "SURFACE_DIST";
  return "#version 410 core\n"
         "uniform vec2 sdfc_resolution;\n"
         "uniform vec3 sdfc_camera_position;\n"
         "uniform vec3 sdfc_camera_target;\n"
         "uniform float sdfc_camera_fov;\n"
         "out vec4 fragColor;\n"
         "#define MAX_MARCHING_STEPS " + std::to_string(m.max_steps) + "\n"
         "#define SURFACE_DIST " + f(m.epsilon) + "\n"
         "#define MAX_DIST " + f(m.max_distance) + "\n"
         "#define NORMAL_STEP " + f(m.normal_step) + "\n"
         "float sceneSDF(vec3 p);\n"
         "float RayMarch(vec3 origin, vec3 direction) {\n"
         "  float dist = 0.0;\n"
         "  for (int i = 0; i < MAX_MARCHING_STEPS; i++) {\n"
         "    vec3 point = origin + direction * dist;\n"
         "    float distanceToClosest = sceneSDF(point);\n"
         "    if (distanceToClosest < " + eps + ") return dist;\n"
         "    dist += distanceToClosest" + (step_factor != 1.0 ? " * " + f(step_factor) : std::string()) + ";\n"
         "    if (dist > MAX_DIST) break;\n"
         "  }\n"
         "  return -1.0;\n"
         "}\n"
         // The report's Listing 6: forward differences (four evaluations, as many as the
         // generated shader's tetrahedral normal).
         "vec3 GetNormal(vec3 p) {\n"
         "  float d = sceneSDF(p);\n"
         "  vec2 e = vec2(NORMAL_STEP, 0);\n"
         "  vec3 n = vec3(sceneSDF(p + e.xyy), sceneSDF(p + e.yxy), sceneSDF(p + e.yyx)) - vec3(d);\n"
         "  return normalize(n);\n"
         "}\n"
         "vec3 CameraRay() {\n"
         "  vec2 uv = (2.0 * gl_FragCoord.xy - sdfc_resolution) / sdfc_resolution.y;\n"
         "  vec3 forward = normalize(sdfc_camera_target - sdfc_camera_position);\n"
         "  vec3 right = normalize(cross(forward, vec3(0, 1, 0)));\n"
         "  vec3 up = cross(right, forward);\n"
         "  return normalize(uv.x * right + uv.y * up + forward / tan(radians(sdfc_camera_fov) * 0.5));\n"
         "}\n";
}

std::string background(const RenderSettings& r) {
  auto v3 = [](const Rgb& c) { return "vec3(" + f(c[0]) + ", " + f(c[1]) + ", " + f(c[2]) + ")"; };
  return "mix(" + v3(r.background_bottom) + ", " + v3(r.background_top) + ", 0.5 + 0.5 * rd.y)";
}

std::vector<UniformInfo> camera_uniforms(const RenderSettings& r) { return full_shader_uniforms(r); }

}  // namespace

BaselineShader seed_balls_shader(const RenderSettings& r, int max_balls, double step_factor) {
  BaselineShader s;
  s.fragment = common_head(r, step_factor) +
               "uniform vec3 ballPos[" + std::to_string(max_balls) + "];\n"
               "uniform int ballCount;\n"
               "uniform float visibleSize;\n"
               "uniform float blending;\n"
               "float sphereSDF(vec3 p, vec3 position, float size) { return length(p - position) - size; }\n"
               // The report's Listing 4 (Quilez's polynomial smooth minimum).
               "float opSmoothUnion(float d1, float d2, float k) {\n"
               "  float h = clamp(0.5 + 0.5 * (d2 - d1) / k, 0.0, 1.0);\n"
               "  return mix(d2, d1, h) - k * h * (1.0 - h);\n"
               "}\n"
               // Seeded with the first ball: mix(1e30, d1, 1.0) may be evaluated as 1e30 + (d1 - 1e30) = 0,
               // which is what a GPU (llvmpipe here) does, so a huge start value draws nothing.
               "float sceneSDF(vec3 p) {\n"
               "  if (ballCount < 1) return MAX_DIST;\n"
               "  float d = sphereSDF(p, ballPos[0], visibleSize);\n"
               "  for (int i = 1; i < ballCount; i++) d = opSmoothUnion(sphereSDF(p, ballPos[i], visibleSize), d, blending);\n"
               "  return d;\n"
               "}\n"
               "void main() {\n"
               "  vec3 rd = CameraRay();\n"
               "  float dist = RayMarch(sdfc_camera_position, rd);\n"
               "  vec3 color = " + background(r) + ";\n"
               "  if (dist >= 0.0) color = 0.5 + 0.5 * GetNormal(sdfc_camera_position + rd * dist);\n"
               "  fragColor = vec4(pow(clamp(color, 0.0, 1.0), vec3(0.4545)), 1.0);\n"
               "}\n";
  s.uniforms = camera_uniforms(r);
  std::vector<double> zeros(static_cast<std::size_t>(max_balls) * 3, 0.0);
  s.uniforms.push_back({"ballPos", "vec3", static_cast<std::size_t>(max_balls), "", "param", zeros, {}, {}});
  s.uniforms.push_back({"ballCount", "int", 0, "", "count", {0}, {}, {}});
  s.uniforms.push_back({"visibleSize", "float", 0, "", "param", {0.5}, {}, {}});
  s.uniforms.push_back({"blending", "float", 0, "", "param", {0.6}, {}, {}});
  return s;
}

BaselineShader seed_fractal_shader(const RenderSettings& r, double step_factor) {
  // The report's Listing 8, with its light, soft shadow and fog written out as the example scene
  // sets them (one light, soft shadows, fog).
  std::string light = "vec3(0.0)";
  std::string light_color = "vec3(0.0)";
  if (!r.lights.empty()) {
    const Light& l = r.lights.front();
    light = "normalize(vec3(" + f(l.direction[0]) + ", " + f(l.direction[1]) + ", " + f(l.direction[2]) + "))";
    light_color = "vec3(" + f(l.color[0] * l.intensity) + ", " + f(l.color[1] * l.intensity) + ", " + f(l.color[2] * l.intensity) + ")";
  }
  BaselineShader s;
  s.fragment = common_head(r, step_factor) +
               "uniform int fractalIteration;\n"
               "float sdBox(vec3 p, vec3 b, vec3 position) {\n"
               "  vec3 q = abs(p - position) - b;\n"
               "  return length(max(q, 0.0)) + min(max(q.x, max(q.y, q.z)), 0.0);\n"
               "}\n"
               "float sceneSDF(vec3 p) {\n"
               "  float d = sdBox(p, vec3(4), vec3(0, 4, 0));\n"
               "  float scale = 1.0;\n"
               "  float x = 4.0;\n"
               "  for (int i = 0; i < fractalIteration; i++) {\n"
               "    vec3 q = mod(p + 0.5 * x * scale, x * scale) - 0.5 * x * scale;\n"
               "    float c = sdBox(q, vec3(1.0 * scale), vec3(0));\n"
               "    d = max(d, -c);\n"
               "    scale /= 2.0;\n"
               "  }\n"
               "  float f = p.y + 1.1;\n"
               "  return min(f, d);\n"
               "}\n"
               "float SoftShadow(vec3 ro, vec3 rd) {\n"
               "  float res = 1.0;\n"
               "  float t = 0.01;\n"
               "  for (int i = 0; i < 128; i++) {\n"
               "    float h = sceneSDF(ro + rd * t);\n"
               "    res = min(res, " + f(r.shadow_softness) + " * h / t);\n"
               // The scene's cap (the seed's code had 0.5, the default before march.shadow_max_step), so
               // that both shaders do the same work.
               "    t += clamp(h, 0.01, " + f(r.march.shadow_max_step) + ");\n"
               "    if (res < 0.001 || t > MAX_DIST) break;\n"
               "  }\n"
               "  return clamp(res, 0.0, 1.0);\n"
               "}\n"
               "void main() {\n"
               "  vec3 rd = CameraRay();\n"
               "  float dist = RayMarch(sdfc_camera_position, rd);\n"
               "  vec3 color = " + background(r) + ";\n"
               "  if (dist >= 0.0) {\n"
               "    vec3 pos = sdfc_camera_position + rd * dist;\n"
               "    vec3 n = GetNormal(pos);\n"
               "    vec3 lightDir = " + light + ";\n"
               "    color = vec3(0.8) * " + f(r.ambient) + " + vec3(0.8) * " + light_color +
               " * max(dot(n, lightDir), 0.0) * SoftShadow(pos + n * 0.002, lightDir);\n"
               "    color = mix(color, vec3(" + f(r.fog_color[0]) + ", " + f(r.fog_color[1]) + ", " + f(r.fog_color[2]) +
               "), 1.0 - exp(-" + f(r.fog_density) + " * dist));\n"
               "  }\n"
               "  fragColor = vec4(pow(clamp(color, 0.0, 1.0), vec3(0.4545)), 1.0);\n"
               "}\n";
  s.uniforms = camera_uniforms(r);
  s.uniforms.push_back({"fractalIteration", "int", 0, "", "param", {4}, {}, {}});
  return s;
}

}  // namespace sdfc::bench
