// The GLSL twins of kinds/common.h: the helpers more than one kind calls. The glsl layer writes
// them before every kind's own helpers (glsl/emit.cpp, all_helpers), so a kind's helper may call them.
#include "kinds/common.h"

namespace sdfc {

const std::vector<HelperSource>& common_glsl_helpers() {
  // Listed in output order: a helper comes after the helpers it calls.
  static const std::vector<HelperSource> helpers = {
      {"sdfc_length", {}, R"(// length() without overflow: at 2^62 and past, scaled by 2^-66 first and by 2^66 after (exact);
// past the largest float, the largest float.
float sdfc_length(vec3 v) {
  float l = length(v);
  return l < 4.611686e18 ? l : min(length(v * 1.3552527e-20) * 7.378698e19, 3.4028235e38);
}
float sdfc_length(vec2 v) {
  float l = length(v);
  return l < 4.611686e18 ? l : min(length(v * 1.3552527e-20) * 7.378698e19, 3.4028235e38);
})"},
      {"sdfc_segment_distance", {"sdfc_length"}, R"(float sdfc_segment_distance(vec3 p, vec3 a, vec3 b) {
  vec3 pa = p - a;
  vec3 ba = b - a;
  float dd = dot(ba, ba);
  return sdfc_length(pa - ba * (dd > 0.0 ? clamp(dot(pa, ba) / dd, 0.0, 1.0) : 0.0));
})"},
      {"sdfc_capped", {"sdfc_length"}, R"(// A prism's or slab's distance from its section's (d.x) and its caps' (d.y).
float sdfc_capped(vec2 d) {
  return min(max(d.x, d.y), 0.0) + sdfc_length(max(d, 0.0));
})"},
      {"sdfc_turn_angle", {}, R"(// k * x with x clamped to +-1.7e38 / max(|k|, 0.5): never inf (sin(inf) is NaN), and k * x
// itself wherever |k x| stays below 1.7e38, where float's x can resolve the phase at all.
float sdfc_turn_angle(float k, float x) {
  float limit = 1.7014117e38 / max(abs(k), 0.5);
  return k * clamp(x, -limit, limit);
})"},
      {"sdfc_smin_quadratic", {}, R"(float sdfc_smin_quadratic(float a, float b, float k) {
  float h = max(k - abs(a - b), 0.0) / max(k, 1.17549435e-38);
  return min(a, b) - h * h * k * 0.25;
})"},
      {"sdfc_smin_cubic", {}, R"(float sdfc_smin_cubic(float a, float b, float k) {
  float h = max(k - abs(a - b), 0.0) / max(k, 1.17549435e-38);
  return min(a, b) - h * h * h * k * 0.166666672;
})"},
      {"sdfc_smin_exponential", {}, R"(// Shifted by the minimum so one term is exp2(0) = 1: no underflow to log2(0) far away.
float sdfc_smin_exponential(float a, float b, float k) {
  if (k < 1.17549435e-38) return min(a, b);
  float m = min(a, b);
  return m - k * log2(exp2((m - a) / k) + exp2((m - b) / k));
})"},
      {"sdfc_smin_weight_quadratic", {}, R"(float sdfc_smin_weight_quadratic(float a, float b, float k) {
  if (k < 1.17549435e-38) return b < a ? 0.0 : 1.0;  // the hard operation, as min picks
  float h = max(k - abs(a - b), 0.0) / max(k, 1.17549435e-38);
  float w = h * 0.5;
  return a < b ? 1.0 - w : b < a ? w : 0.5;
})"},
      {"sdfc_smin_weight_cubic", {}, R"(float sdfc_smin_weight_cubic(float a, float b, float k) {
  if (k < 1.17549435e-38) return b < a ? 0.0 : 1.0;  // the hard operation, as min picks
  float h = max(k - abs(a - b), 0.0) / max(k, 1.17549435e-38);
  float w = h * h * 0.5;
  return a < b ? 1.0 - w : b < a ? w : 0.5;
})"},
      {"sdfc_smin_weight_exponential", {}, R"(float sdfc_smin_weight_exponential(float a, float b, float k) {
  if (k < 1.17549435e-38) return b < a ? 0.0 : 1.0;
  float m = min(a, b);
  float ea = exp2((m - a) / k);
  float eb = exp2((m - b) / k);
  return ea / (ea + eb);
})"},
      {"sdfc_box_distance", {"sdfc_length"}, R"(// Distance from p to the box [lo, hi], 0 inside: the test before a union's group of children.
float sdfc_box_distance(vec3 p, vec3 lo, vec3 hi) {
  return sdfc_length(max(max(lo - p, p - hi), 0.0));
})"},
  };
  return helpers;
}

const char* smin_helper(int kernel) {
  static const char* names[] = {"sdfc_smin_quadratic", "sdfc_smin_cubic", "sdfc_smin_exponential"};
  return names[kernel];
}
const char* smin_weight_helper(int kernel) {
  static const char* names[] = {"sdfc_smin_weight_quadratic", "sdfc_smin_weight_cubic", "sdfc_smin_weight_exponential"};
  return names[kernel];
}

}  // namespace sdfc
