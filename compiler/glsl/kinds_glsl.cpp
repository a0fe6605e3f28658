// GLSL implementations of each node kind, and the helper functions they call. Each helper matches
// its CPU twin in eval/kinds_cpu.h operation for operation; change both together.
#include <algorithm>

#include "glsl/emit.h"
#include "support/float_format.h"

namespace sdfc {

const std::vector<HelperSource>& helper_sources() {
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
      {"sdfc_safe_normalize", {}, R"(// Scaled by the largest component first, so tiny vectors do not underflow; 0 gives +y.
vec3 sdfc_safe_normalize(vec3 v) {
  float m = max(abs(v.x), max(abs(v.y), abs(v.z)));
  if (!(m > 0.0)) return vec3(0.0, 1.0, 0.0);
  vec3 w = v / m;
  return w / length(w);
})"},
      {"sdfc_rotation_axis_angle", {"sdfc_safe_normalize"}, R"(// The matrix applied to points: the child turns by +degrees about axis.
// The angle is reduced mod 360 first: 1e6 degrees read as radians is 17453.293, its ulp a visible turn.
mat3 sdfc_rotation_axis_angle(vec3 axis, float degrees) {
  vec3 k = sdfc_safe_normalize(axis);
  float r = mod(degrees, 360.0) * 0.0174532924;
  float c = cos(r);
  float s = sin(r);
  float t = 1.0 - c;
  return mat3(c + t * k.x * k.x, -s * k.z + t * k.y * k.x, s * k.y + t * k.z * k.x,
              s * k.z + t * k.x * k.y, c + t * k.y * k.y, -s * k.x + t * k.z * k.y,
              -s * k.y + t * k.x * k.z, s * k.x + t * k.y * k.z, c + t * k.z * k.z);
})"},
      {"sdfc_rotation_euler", {"sdfc_rotation_axis_angle"}, R"(mat3 sdfc_rotation_euler(vec3 degrees) {
  return sdfc_rotation_axis_angle(vec3(1.0, 0.0, 0.0), degrees.x) *
         sdfc_rotation_axis_angle(vec3(0.0, 1.0, 0.0), degrees.y) *
         sdfc_rotation_axis_angle(vec3(0.0, 0.0, 1.0), degrees.z);
})"},
      {"sdfc_sphere", {"sdfc_length"}, R"(float sdfc_sphere(vec3 p, float r) {
  return sdfc_length(p) - r;
})"},
      {"sdfc_box", {"sdfc_length"}, R"(float sdfc_box(vec3 p, vec3 b) {
  vec3 q = abs(p) - b;
  return sdfc_length(max(q, 0.0)) + min(max(q.x, max(q.y, q.z)), 0.0);
})"},
      {"sdfc_round_box", {"sdfc_length"}, R"(float sdfc_round_box(vec3 p, vec3 b, float r) {
  vec3 q = abs(p) - b + vec3(r);
  return sdfc_length(max(q, 0.0)) + min(max(q.x, max(q.y, q.z)), 0.0) - r;
})"},
      {"sdfc_torus", {"sdfc_length"}, R"(float sdfc_torus(vec3 p, float major_radius, float minor_radius) {
  vec2 q = vec2(sdfc_length(p.xz) - major_radius, p.y);
  return sdfc_length(q) - minor_radius;
})"},
      {"sdfc_capsule", {"sdfc_length"}, R"(float sdfc_capsule(vec3 p, vec3 a, vec3 b, float r) {
  vec3 pa = p - a;
  vec3 ba = b - a;
  float dd = dot(ba, ba);
  float h = dd > 0.0 ? clamp(dot(pa, ba) / dd, 0.0, 1.0) : 0.0;
  return sdfc_length(pa - ba * h) - r;
})"},
      {"sdfc_capped_cylinder", {"sdfc_length"}, R"(float sdfc_capped_cylinder(vec3 p, float half_height, float r) {
  vec2 d = abs(vec2(sdfc_length(p.xz), p.y)) - vec2(r, half_height);
  return min(max(d.x, d.y), 0.0) + sdfc_length(max(d, 0.0));
})"},
      {"sdfc_capped_cone", {"sdfc_length"}, R"(float sdfc_capped_cone(vec3 p, float h, float r1, float r2) {
  vec2 q = vec2(sdfc_length(p.xz), p.y);
  vec2 k1 = vec2(r2, h);
  vec2 k2 = vec2(r2 - r1, 2.0 * h);
  vec2 ca = vec2(q.x - min(q.x, q.y < 0.0 ? r1 : r2), abs(q.y) - h);
  float kk = dot(k2, k2);  // 0 in float for a tiny point-like cone
  vec2 cb = q - k1 + k2 * (kk > 0.0 ? clamp(dot(k1 - q, k2) / kk, 0.0, 1.0) : 0.0);
  float s = (cb.x < 0.0 && ca.y < 0.0) ? -1.0 : 1.0;
  float dd = min(dot(ca, ca), dot(cb, cb));
  if (dd < 2.1267648e37) return s * sqrt(dd);
  vec2 sa = ca * 1.3552527e-20;  // past 2^124 (or inf), as sdfc_length: squares of the vectors times 2^-66
  vec2 sb = cb * 1.3552527e-20;
  return s * min(sqrt(min(dot(sa, sa), dot(sb, sb))) * 7.378698e19, 3.4028235e38);
})"},
      {"sdfc_ellipsoid", {"sdfc_length"}, R"(// (|p/r| - 1) * min(r): a bound with Lipschitz constant 1 (exact for spheres), written so
// that nothing overflows for tiny radii.
float sdfc_ellipsoid(vec3 p, vec3 r) {
  float m = min(r.x, min(r.y, r.z));
  return sdfc_length(p * (vec3(m) / r)) - m;
})"},
      {"sdfc_octahedron", {"sdfc_length"}, R"(// The plane sum halved (exactly: powers of two), so that it does not overflow near the largest float.
float sdfc_octahedron(vec3 p, float s) {
  p = abs(p);
  float mh = p.x * 0.5 + p.y * 0.5 + p.z * 0.5 - s * 0.5;
  vec3 q;
  if (1.5 * p.x < mh) q = p;
  else if (1.5 * p.y < mh) q = p.yzx;
  else if (1.5 * p.z < mh) q = p.zxy;
  // 1/sqrt(3) rounded down (0.57735027 would be 1.4e-9 over 1-Lipschitz); past the largest float, it.
  else return clamp(mh * 0.577350259 * 2.0, -3.4028235e38, 3.4028235e38);
  float k = clamp(0.5 * (q.z - q.y + s), 0.0, s);
  return sdfc_length(vec3(q.x, q.y - s + k, q.z - k));
})"},
      {"sdfc_capped", {"sdfc_length"}, R"(// A prism's or slab's distance from its section's (d.x) and its caps' (d.y).
float sdfc_capped(vec2 d) {
  return min(max(d.x, d.y), 0.0) + sdfc_length(max(d, 0.0));
})"},
      {"sdfc_box_frame", {"sdfc_length"}, R"(float sdfc_box_frame(vec3 p, vec3 b, float e) {
  vec3 q = abs(p) - b;
  vec3 w = abs(q + vec3(e)) - vec3(e);
  float dx = sdfc_length(max(vec3(q.x, w.y, w.z), 0.0)) + min(max(q.x, max(w.y, w.z)), 0.0);
  float dy = sdfc_length(max(vec3(w.x, q.y, w.z), 0.0)) + min(max(w.x, max(q.y, w.z)), 0.0);
  float dz = sdfc_length(max(vec3(w.x, w.y, q.z), 0.0)) + min(max(w.x, max(w.y, q.z)), 0.0);
  return min(min(dx, dy), dz);
})"},
      {"sdfc_hex_prism", {"sdfc_capped"}, R"(// abs(p).xz folded across the hexagon's mirror into the wedge by the +z side.
float sdfc_hex_prism(vec3 p, float r, float h) {
  float x = abs(p.x);
  float z = abs(p.z);
  float f = 2.0 * min(-0.8660254 * x + 0.5 * z, 0.0);
  x = x - f * -0.8660254;
  z = z - f * 0.5;
  vec2 e = vec2(x - clamp(x, -0.57735026 * r, 0.57735026 * r), z - r);
  return sdfc_capped(vec2(sdfc_length(e) * (e.y < 0.0 ? -1.0 : 1.0), abs(p.y) - h));
})"},
      {"sdfc_octagon_prism", {"sdfc_capped"}, R"(// x and z at most 2^126, so that the two reflections stay finite.
float sdfc_octagon_prism(vec3 p, float r, float h) {
  float x = min(abs(p.x), 8.507059e37);
  float z = min(abs(p.z), 8.507059e37);
  float f = 2.0 * min(-0.9238795 * x + 0.38268343 * z, 0.0);
  x = x - f * -0.9238795;
  z = z - f * 0.38268343;
  f = 2.0 * min(0.9238795 * x + 0.38268343 * z, 0.0);
  x = x + f * -0.9238795;
  z = z - f * 0.38268343;
  vec2 e = vec2(x - clamp(x, -0.41421357 * r, 0.41421357 * r), z - r);
  return sdfc_capped(vec2(sdfc_length(e) * (e.y < 0.0 ? -1.0 : 1.0), abs(p.y) - h));
})"},
      {"sdfc_tri_prism", {}, R"(float sdfc_tri_prism(vec3 p, float r, float h) {
  float d = max(abs(p.y) - h, max(abs(p.x) * 0.8660254 + p.z * 0.5, -p.z) - r * 0.5);
  return clamp(d, -3.4028235e38, 3.4028235e38);  // the side's sum is inf only past the largest float
})"},
      {"sdfc_link", {"sdfc_length"}, R"(float sdfc_link(vec3 p, float le, float r1, float r2) {
  vec2 q = vec2(p.x, max(abs(p.y) - le, 0.0));
  return sdfc_length(vec2(sdfc_length(q) - r1, p.z)) - r2;
})"},
      {"sdfc_round_cone", {"sdfc_length"}, R"(// Balls r1 at y = -h and r2 at y = +h and the cone tangent to both; one holding the other: the larger.
float sdfc_round_cone(vec3 p, float r1, float r2, float h) {
  float height = 2.0 * h;
  vec2 q = vec2(sdfc_length(p.xz), p.y + h);
  float d1 = sdfc_length(q) - r1;
  float d2 = sdfc_length(vec2(q.x, q.y - height)) - r2;
  if (!(height > abs(r1 - r2))) return min(d1, d2);
  float b = (r1 - r2) / height;
  float a = sqrt(1.0 - b * b);
  float k = dot(q, vec2(-b, a));
  if (k < 0.0) return d1;
  if (k > a * height) return d2;
  return dot(q, vec2(a, b)) - r1;
})"},
      {"sdfc_capped_torus", {"sdfc_length"}, R"(// sc: sin and cos of the half arc. Past the arc's end, the distance to the end of its centre line.
float sdfc_capped_torus(vec3 p, float R, float r, vec3 sc) {
  float x = abs(p.x);
  if (sc.y * x > sc.x * p.z) return sdfc_length(vec3(x - R * sc.x, p.y, p.z - R * sc.y)) - r;
  return sdfc_length(vec2(sdfc_length(vec2(x, p.z)) - R, p.y)) - r;
})"},
      {"sdfc_cut_sphere", {"sdfc_length"}, R"(// The ball below y = h; the rim is at (w, h) in the (length(p.xz), p.y) half-plane.
float sdfc_cut_sphere(vec3 p, float r, float h) {
  float rho = sdfc_length(p.xz);
  float w = sqrt(max(r * r - h * h, 0.0));
  float l = sdfc_length(vec2(rho, p.y));
  if (p.y > h && rho <= w) return p.y - h;
  if (p.y <= h && l <= r) return max(l - r, p.y - h);
  if (h * rho - w * p.y >= 0.0) return l - r;
  return sdfc_length(vec2(rho - w, p.y - h));
})"},
      {"sdfc_cut_hollow_sphere", {"sdfc_length"}, R"(float sdfc_cut_hollow_sphere(vec3 p, float r, float h, float t) {
  float rho = sdfc_length(p.xz);
  float w = sqrt(max(r * r - h * h, 0.0));
  float d = h * rho < w * p.y ? sdfc_length(vec2(rho - w, p.y - h)) : abs(sdfc_length(vec2(rho, p.y)) - r);
  return d - t;
})"},
      {"sdfc_pyramid", {"sdfc_length"}, R"(// Quilez's pyramid on a unit base at (p + (0, H/2, 0)) / s, s = 2 b, times s; its squared
// distances taken as lengths, so far points do not overflow; plus the base (below it, and inside).
float sdfc_pyramid(vec3 p, float b, float H) {
  float s = 2.0 * b;
  float hu = H / s;
  float px = clamp(abs(p.x) / s, -3.4028235e38, 3.4028235e38);  // the unit-base point saturated
  float pz = clamp(abs(p.z) / s, -3.4028235e38, 3.4028235e38);
  float py = clamp((p.y + 0.5 * H) / s, -3.4028235e38, 3.4028235e38);
  if (py < 0.0) return clamp(sdfc_length(vec3(max(px - 0.5, 0.0), py, max(pz - 0.5, 0.0))) * s, -3.4028235e38, 3.4028235e38);
  if (pz > px) {
    float t = px;
    px = pz;
    pz = t;
  }
  px = px - 0.5;
  pz = pz - 0.5;
  float m2 = hu * hu + 0.25;
  float m = sqrt(m2);
  float qx = pz;
  float qy = hu * py - 0.5 * px;
  float qz = hu * px + 0.5 * py;
  float c = max(-qx, 0.0);
  float t = clamp((qy - 0.5 * pz) / (m2 + 0.25), 0.0, 1.0);
  float da = sdfc_length(vec3(m * (qx + c), qy, qz));
  float db = sdfc_length(vec3(m * (qx + 0.5 * t), qy - m2 * t, qz));
  float d = min(qy, -qx * m2 - qy * 0.5) > 0.0 ? abs(qz) : min(da, db);
  return clamp((qz < 0.0 ? max(-(d / m), -py) : d / m) * s, -3.4028235e38, 3.4028235e38);
})"},
      {"sdfc_rhombus", {"sdfc_capped"}, R"(// x and z at most 2^100, so that the products below stay finite.
float sdfc_rhombus(vec3 p, float la, float lb, float h, float ra) {
  float x = min(abs(p.x), 1.2676506e30);
  float z = min(abs(p.z), 1.2676506e30);
  float bb = la * la + lb * lb;
  float f = bb > 0.0 ? clamp((la * (la - 2.0 * x) - lb * (lb - 2.0 * z)) / bb, -1.0, 1.0) : 0.0;
  vec2 e = vec2(x - 0.5 * la * (1.0 - f), z - 0.5 * lb * (1.0 + f));
  float side = x * lb + z * la - la * lb < 0.0 ? -1.0 : 1.0;
  return sdfc_capped(vec2(sdfc_length(e) * side - ra, abs(p.y) - h));
})"},
      {"sdfc_rounded_cylinder", {"sdfc_capped"}, R"(float sdfc_rounded_cylinder(vec3 p, float h, float r, float rr) {
  return sdfc_capped(vec2(sdfc_length(p.xz) - r + rr, abs(p.y) - h + rr)) - rr;
})"},
      {"sdfc_solid_angle", {"sdfc_length"}, R"(// Apex at the origin, axis +y, sc: sin and cos of the half angle; the side's line counts as inside.
float sdfc_solid_angle(vec3 p, float r, vec3 sc) {
  vec2 c = sc.xy;
  vec2 q = vec2(sdfc_length(p.xz), p.y);
  float l = sdfc_length(q) - r;
  float m = sdfc_length(q - c * clamp(dot(q, c), 0.0, r));
  return max(l, m * (c.y * q.x - c.x * q.y > 0.0 ? 1.0 : -1.0));
})"},
      {"sdfc_infinite_cylinder", {"sdfc_length"}, R"(float sdfc_infinite_cylinder(vec3 p, float r) {
  return sdfc_length(p.xz) - r;
})"},
      {"sdfc_segment_distance", {"sdfc_length"}, R"(float sdfc_segment_distance(vec3 p, vec3 a, vec3 b) {
  vec3 pa = p - a;
  vec3 ba = b - a;
  float dd = dot(ba, ba);
  return sdfc_length(pa - ba * (dd > 0.0 ? clamp(dot(pa, ba) / dd, 0.0, 1.0) : 0.0));
})"},
      {"sdfc_triangle", {"sdfc_segment_distance"}, R"(// Over the inside the plane's distance, elsewhere (and for corners on one line) the nearest edge's.
// The normal from the corner opposite the longest edge: two long, nearly parallel edges cancel.
// Each edge's side is measured from its corner nearer p, for the same reason.
// p clamped to +-2^100 first, so that no dot product of an edge and p - a corner overflows.
float sdfc_triangle(vec3 p, vec3 a, vec3 b, vec3 c, float t) {
  p = clamp(p, -1.2676506e30, 1.2676506e30);
  vec3 ba = b - a;
  vec3 cb = c - b;
  vec3 ac = a - c;
  float lab = dot(ba, ba);
  float lbc = dot(cb, cb);
  float lca = dot(ac, ac);
  vec3 nor = lbc >= lab && lbc >= lca ? cross(ba, ac) : lab >= lca ? cross(ac, cb) : cross(cb, ba);
  float big = max(abs(nor.x), max(abs(nor.y), abs(nor.z)));
  if (big > 0.0) {
    vec3 n = nor / big;
    n = n / length(n);
    vec3 pa = p - a;
    vec3 pb = p - b;
    vec3 pc = p - c;
    float da = dot(pa, pa);
    float db = dot(pb, pb);
    float dc = dot(pc, pc);
    // Each edge's side from its corner nearer p (from the far one two long vectors cancel).
    float s = sign(dot(cross(ba, n), da <= db ? pa : pb)) + sign(dot(cross(cb, n), db <= dc ? pb : pc)) +
              sign(dot(cross(ac, n), dc <= da ? pc : pa));
    if (s >= 2.0) return abs(dot(n, p - a)) - t;
  }
  return min(min(sdfc_segment_distance(p, a, b), sdfc_segment_distance(p, b, c)), sdfc_segment_distance(p, c, a)) - t;
})"},
      {"sdfc_turn_angle", {}, R"(// k * x with x clamped to +-1.7e38 / max(|k|, 0.5): never inf (sin(inf) is NaN), and k * x
// itself wherever |k x| stays below 1.7e38, where float's x can resolve the phase at all.
float sdfc_turn_angle(float k, float x) {
  float limit = 1.7014117e38 / max(abs(k), 0.5);
  return k * clamp(x, -limit, limit);
})"},
      {"sdfc_twist", {"sdfc_length", "sdfc_turn_angle"}, R"(// p.xz pulled in to the disc of radius r (w: by how much), then turned by -rate * y degrees.
vec4 sdfc_twist(vec3 p, float rate, float r) {
  float l = sdfc_length(p.xz);
  float w = max(l - r, 0.0);
  if (l > r) {
    float f = r / l;
    p.x = p.x * f;
    p.z = p.z * f;
  }
  float a = sdfc_turn_angle(rate * 0.0174532924, p.y);
  float c = cos(a);
  float s = sin(a);
  return vec4(c * p.x + s * p.z, p.y, c * p.z - s * p.x, w);
})"},
      {"sdfc_bend", {"sdfc_length", "sdfc_turn_angle"}, R"(// p.xy pulled in to the disc of radius r (w: by how much), then turned by -rate * x degrees.
vec4 sdfc_bend(vec3 p, float rate, float r) {
  float l = sdfc_length(p.xy);
  float w = max(l - r, 0.0);
  if (l > r) {
    float f = r / l;
    p.x = p.x * f;
    p.y = p.y * f;
  }
  float a = sdfc_turn_angle(rate * 0.0174532924, p.x);
  float c = cos(a);
  float s = sin(a);
  return vec4(c * p.x + s * p.y, c * p.y - s * p.x, p.z, w);
})"},
      {"sdfc_displacement", {}, R"(// The point clamped as sdfc_turn_angle clamps x, once for the three sines.
float sdfc_displacement(vec3 p, float a, float f) {
  float limit = 1.7014117e38 / max(abs(f), 0.5);
  vec3 q = clamp(p, -limit, limit);
  return a * (sin(f * q.x) * sin(f * q.y) * sin(f * q.z));
})"},
      {"sdfc_sincos_degrees", {}, R"(// sin and cos of an angle in degrees, reduced mod 360 first (as the rotations are).
vec3 sdfc_sincos_degrees(float degrees) {
  float r = mod(degrees, 360.0) * 0.0174532924;
  return vec3(sin(r), cos(r), 0.0);
})"},
      // Blends: k below the smallest normal float is the hard operation (no division by ~0). The
      // polynomial kernels get there without a branch (h is 0 unless |a - b| < k, and the correction
      // is below k), which llvmpipe runs measurably faster in an instances loop (docs/benchmarks.md).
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
      // The colour function's blend weights: d smin / d a, the share of a's colour (spec/nodes.md,
      // "Colour"); the twins of cpu::smin_weight.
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
      {"sdfc_table_texel", {}, R"(// Texel i of the union tables' texture (rows of 1024 texels: spec/nodes.md, "Union tables").
vec4 sdfc_table_texel(int i) {
  return texelFetch(sdfc_tables, ivec2(i & 1023, i >> 10), 0);
})"},
      {"sdfc_repeat", {}, R"(// Floor-based mod, per axis; a period of 0 leaves that axis alone.
float sdfc_repeat_axis(float x, float c) {
  return c > 0.0 ? mod(x + 0.5 * c, c) - 0.5 * c : x;
}
vec3 sdfc_repeat(vec3 p, vec3 c) {
  return vec3(sdfc_repeat_axis(p.x, c.x), sdfc_repeat_axis(p.y, c.y), sdfc_repeat_axis(p.z, c.z));
})"},
      {"sdfc_repeat_finite", {}, R"(// n copies spaced s apart, centred on 0; floor(x + 0.5) because GLSL leaves round() ties open.
float sdfc_repeat_finite_axis(float x, float s, float n) {
  if (!(s > 0.0)) return x;
  float shifted = x + s * ((n - 1.0) * 0.5);
  return shifted - s * clamp(floor(shifted / s + 0.5), 0.0, n - 1.0);
}
vec3 sdfc_repeat_finite(vec3 p, vec3 s, vec3 n) {
  return vec3(sdfc_repeat_finite_axis(p.x, s.x, n.x), sdfc_repeat_finite_axis(p.y, s.y, n.y),
              sdfc_repeat_finite_axis(p.z, s.z, n.z));
})"},
  };
  return helpers;
}

namespace {

const char* kSminHelpers[] = {"sdfc_smin_quadratic", "sdfc_smin_cubic", "sdfc_smin_exponential"};
const char* kSminWeightHelpers[] = {"sdfc_smin_weight_quadratic", "sdfc_smin_weight_cubic", "sdfc_smin_weight_exponential"};

std::string default_colour() { return glsl_vec3_literal(kDefaultColour); }

// The colour function's blend of colours `ca` (side a) and `cb` by a's weight in smin(a, b, k):
// a new colour variable, written before the blend's own distance.
std::string blended_colour(GlslWriter& w, int kernel, const std::string& a, const std::string& b, const std::string& k,
                           const std::string& ca, const std::string& cb, NodeId owner) {
  const char* weight = kSminWeightHelpers[kernel];
  w.use_helper(weight);
  return w.colour_var("mix(" + cb + ", " + ca + ", " + weight + "(" + a + ", " + b + ", " + k + "))", owner);
}

// A union culled by its plan (passes/culling.h), as the evaluator walks it (eval/eval.cpp): the
// first child seeds the value; each group's children are evaluated only where the group's box is
// within reach of the value so far.
Task<std::string> culled_union(GlslWriter& w, NodeId id, std::string p, const UnionCulling& plan) {
  const Node& n = w.node(id);
  bool smooth = n.kind() == KindId::SmoothUnion;
  const char* smin = smooth ? kSminHelpers[n.attrs[attr::kKernel]] : "";
  std::string k = smooth ? w.value(n.args[0]) : "";
  if (smooth) w.use_helper(smin);
  w.use_helper("sdfc_box_distance");
  std::string acc = w.dist(co_await w.shape(n.kids[plan.order[0]], p), id);
  std::string allowance = plan.reach > 0 ? acc + " + " + glsl_literal(plan.reach) : acc;
  for (std::int32_t root : plan.roots) {
    if (const UnionTable* table = plan.table_at(root)) {
      co_await emit_union_table(w, id, p, plan, *table, acc);
      continue;
    }
    // Depth first, left before right; an explicit stack of (group, entering) keeps it iterative.
    std::vector<std::pair<std::int32_t, bool>> pending{{root, true}};
    while (!pending.empty()) {
      auto [gi, entering] = pending.back();
      pending.pop_back();
      const CullGroup& g = plan.groups[static_cast<std::size_t>(gi)];
      if (!entering) {
        if (!g.box.always) w.close_block(id);
        continue;
      }
      if (!g.box.always) {
        std::string d = "sdfc_box_distance(" + p + ", " + glsl_vec3_literal(g.box.lo) + ", " + glsl_vec3_literal(g.box.hi) + ")";
        if (g.box.growth != 1.0f) d = glsl_float(g.box.growth) + " * " + d;
        w.open_block("if (" + d + " <= max(" + allowance + ", 0.0))", id);
      }
      pending.push_back({gi, false});
      if (g.left >= 0) {
        pending.push_back({g.right, true});
        pending.push_back({g.left, true});
        continue;
      }
      for (std::uint32_t c = g.begin; c < g.end; ++c) {
        std::string di = co_await w.shape(n.kids[plan.order[c]], p);
        w.statement(acc + " = " + (smooth ? std::string(smin) + "(" + acc + ", " + di + ", " + k + ")" : "min(" + acc + ", " + di + ")") + ";", id);
      }
    }
  }
  co_return acc;
}

// x clamped to the largest float: x itself wherever it is finite (GLSL 4.x has signed infinities).
std::string saturated(const std::string& x) { return "clamp(" + x + ", -3.4028235e38, 3.4028235e38)"; }

std::string call(GlslWriter& w, const std::string& helper, const std::string& p, const Node& n) {
  w.use_helper(helper);
  std::string s = helper + "(" + p;
  for (NodeId a : n.args) s += ", " + w.value(a);
  return s + ")";
}

}  // namespace

// Each case co_returns the node's distance variable; children are reached with co_await w.shape.
Task<std::string> emit_shape_kind(GlslWriter& w, NodeId id, std::string p) {
  const Node& n = w.node(id);
  switch (n.kind()) {
    case KindId::Sphere: co_return w.dist(call(w, "sdfc_sphere", p, n), id);
    case KindId::Box: co_return w.dist(call(w, "sdfc_box", p, n), id);
    case KindId::RoundBox: co_return w.dist(call(w, "sdfc_round_box", p, n), id);
    case KindId::Torus: co_return w.dist(call(w, "sdfc_torus", p, n), id);
    case KindId::Capsule: co_return w.dist(call(w, "sdfc_capsule", p, n), id);
    case KindId::CappedCylinder: co_return w.dist(call(w, "sdfc_capped_cylinder", p, n), id);
    case KindId::CappedCone: co_return w.dist(call(w, "sdfc_capped_cone", p, n), id);
    // As cpu::plane: p halved and the dot product doubled (exact), so that no partial sum overflows.
    case KindId::Plane:
      co_return w.dist(saturated("dot(" + p + " * 0.5, " + w.value(n.args[0]) + ") * 2.0 - " + w.value(n.args[1])), id);
    case KindId::Ellipsoid: co_return w.dist(call(w, "sdfc_ellipsoid", p, n), id);
    case KindId::Octahedron: co_return w.dist(call(w, "sdfc_octahedron", p, n), id);
    case KindId::BoxFrame: co_return w.dist(call(w, "sdfc_box_frame", p, n), id);
    case KindId::HexPrism: co_return w.dist(call(w, "sdfc_hex_prism", p, n), id);
    case KindId::OctagonPrism: co_return w.dist(call(w, "sdfc_octagon_prism", p, n), id);
    case KindId::TriPrism: co_return w.dist(call(w, "sdfc_tri_prism", p, n), id);
    case KindId::Link: co_return w.dist(call(w, "sdfc_link", p, n), id);
    case KindId::RoundCone: co_return w.dist(call(w, "sdfc_round_cone", p, n), id);
    case KindId::CappedTorus: co_return w.dist(call(w, "sdfc_capped_torus", p, n), id);
    case KindId::CutSphere: co_return w.dist(call(w, "sdfc_cut_sphere", p, n), id);
    case KindId::CutHollowSphere: co_return w.dist(call(w, "sdfc_cut_hollow_sphere", p, n), id);
    case KindId::Pyramid: co_return w.dist(call(w, "sdfc_pyramid", p, n), id);
    case KindId::Rhombus: co_return w.dist(call(w, "sdfc_rhombus", p, n), id);
    case KindId::RoundedCylinder: co_return w.dist(call(w, "sdfc_rounded_cylinder", p, n), id);
    case KindId::SolidAngle: co_return w.dist(call(w, "sdfc_solid_angle", p, n), id);
    case KindId::InfiniteCylinder: co_return w.dist(call(w, "sdfc_infinite_cylinder", p, n), id);
    case KindId::Triangle: co_return w.dist(call(w, "sdfc_triangle", p, n), id);
    case KindId::Union:
    case KindId::Intersection:
    case KindId::Subtraction: {
      if (const UnionCulling* plan = w.culling(id)) co_return co_await culled_union(w, id, p, *plan);
      std::vector<std::string> ds, cs;
      for (NodeId k : n.kids) {
        ds.push_back(co_await w.shape(k, p));
        cs.push_back(w.colour());
      }
      w.set_colour(cs[0]);
      if (w.colour_mode() && std::any_of(cs.begin(), cs.end(), [&](const std::string& c) { return c != cs[0]; })) {
        // The colour of the child that decides: min and max as GLSL defines them (min(a, b) is
        // b < a ? b : a), each step a branch that takes the distance and the colour together.
        std::string acc = w.dist(ds[0], id), col = w.colour_var(cs[0], id);
        for (std::size_t i = 1; i < ds.size(); ++i) {
          const bool sub = n.kind() == KindId::Subtraction;
          const std::string v = sub ? "-" + ds[i] : ds[i];
          const std::string wins = n.kind() == KindId::Union ? v + " < " + acc : acc + " < " + v;
          w.statement("if (" + wins + ") { " + acc + " = " + v + "; " + col + " = " + cs[i] + "; }", id);
        }
        w.set_colour(col);
        co_return acc;
      }
      std::string acc = ds[0];
      for (std::size_t i = 1; i < ds.size(); ++i) {
        if (n.kind() == KindId::Union) acc = "min(" + acc + ", " + ds[i] + ")";
        else if (n.kind() == KindId::Intersection) acc = "max(" + acc + ", " + ds[i] + ")";
        else acc = "max(" + acc + ", -" + ds[i] + ")";
        // Long n-ary folds are split into one statement per step, to keep lines and nesting short.
        if (i + 1 < ds.size() && i % 8 == 0) acc = w.dist(acc, id);
      }
      co_return ds.size() == 1 ? ds[0] : w.dist(acc, id);
    }
    case KindId::SmoothUnion:
    case KindId::SmoothIntersection:
    case KindId::SmoothSubtraction: {
      if (const UnionCulling* plan = w.culling(id)) co_return co_await culled_union(w, id, p, *plan);
      const char* smin = kSminHelpers[n.attrs[attr::kKernel]];
      w.use_helper(smin);
      std::string k = w.value(n.args[0]);
      std::string acc = co_await w.shape(n.kids[0], p);
      std::string col = w.colour();
      const int kernel = n.attrs[attr::kKernel];
      for (std::size_t i = 1; i < n.kids.size(); ++i) {
        std::string di = co_await w.shape(n.kids[i], p);
        if (w.colour_mode() && w.colour() != col) {
          // a is the fold so far (negated for the intersection and subtraction, as below), b the child.
          const bool negate_b = n.kind() == KindId::SmoothIntersection;
          const bool negate_a = n.kind() != KindId::SmoothUnion;
          col = blended_colour(w, kernel, (negate_a ? "-" : "") + acc, (negate_b ? "-" : "") + di, k, col, w.colour(), id);
        }
        std::string f = std::string(smin) + "(";
        if (n.kind() == KindId::SmoothUnion) acc = w.dist(f + acc + ", " + di + ", " + k + ")", id);
        else if (n.kind() == KindId::SmoothIntersection) acc = w.dist("-" + f + "-" + acc + ", -" + di + ", " + k + ")", id);
        else acc = w.dist("-" + f + "-" + acc + ", " + di + ", " + k + ")", id);
      }
      w.set_colour(col);
      co_return acc;
    }
    case KindId::Color: {
      std::string d = co_await w.shape(n.kids[0], p);
      w.set_colour(w.value(n.args[0]));  // over the child's colour
      co_return d;
    }
    case KindId::Translate: {
      // `precise` where the target has it (GLSL 4.00 and up): without it a compiler may fold the
      // offset into the child's own constants, (p - o) - c as p - (o + c), rounding them at the
      // offset's magnitude (llvmpipe: a capped torus translated by 5000 on z, 1.5e-4 off at its arc's
      // end, 18 times its budget; issue 26). GLSL ES 3.00 has no `precise`.
      const std::string q = p + " - " + w.value(n.args[0]);
      if (w.target() != Target::Glsl410 && w.target() != Target::Vulkan450) co_return co_await w.shape(n.kids[0], w.point(q, id));
      const std::string name = w.fresh("p");
      w.statement("precise vec3 " + name + " = " + q + ";", id);
      co_return co_await w.shape(n.kids[0], name);
    }
    case KindId::Rotate: co_return co_await w.shape(n.kids[0], w.point(w.value(n.args[0]) + " * " + p, id));
    // The point and the value clamped to the largest float, as the evaluator saturates them
    // (eval/eval.cpp): p / 1e-6 at 1e33 is inf, and inf - inf in the child NaN.
    case KindId::Scale: {
      std::string s = w.value(n.args[0]);
      std::string d = co_await w.shape(n.kids[0], w.point(saturated(p + " / " + s), id));
      co_return w.dist(saturated(d + " * " + s), id);
    }
    case KindId::Stretch: {
      std::string s = w.value(n.args[0]);
      std::string d = co_await w.shape(n.kids[0], w.point(saturated(p + " / " + s), id));
      co_return w.dist(saturated(d + " * max(" + s + ".x, max(" + s + ".y, " + s + ".z))"), id);
    }
    case KindId::Twist:
    case KindId::Bend: {
      // The turned point and, in .w, how far it was pulled in to the radius (added to the value).
      std::string t = w.fresh("t");
      w.statement("vec4 " + t + " = " + call(w, n.kind() == KindId::Twist ? "sdfc_twist" : "sdfc_bend", p, n) + ";", id);
      std::string d = co_await w.shape(n.kids[0], w.point(t + ".xyz", id));
      co_return w.dist(saturated(d + " + " + t + ".w"), id);
    }
    case KindId::Displace: {
      std::string a = w.value(n.args[0]), f = w.value(n.args[1]);
      std::string d = co_await w.shape(n.kids[0], p);
      w.use_helper("sdfc_displacement");
      co_return w.dist(d + " + sdfc_displacement(" + p + ", " + a + ", " + f + ")", id);
    }
    // The value before the child: the order the recursive emitter's `shape(..) + " - " + value(..)`
    // was evaluated in by g++ (the goldens keep it).
    case KindId::Round: {
      std::string r = w.value(n.args[0]);
      std::string d = co_await w.shape(n.kids[0], p);
      co_return w.dist(d + " - " + r, id);
    }
    case KindId::Onion: {
      std::string r = w.value(n.args[0]);
      std::string d = co_await w.shape(n.kids[0], p);
      co_return w.dist("abs(" + d + ") - " + r, id);
    }
    case KindId::Mirror: {
      const Node& offset = w.node(n.args[0]);
      bool zero = offset.is_const() && !w.overridden(n.args[0]) && offset.data == std::vector<double>{0, 0, 0};
      std::string o = zero ? "" : w.value(n.args[0]);
      std::string comps[3];
      for (int a = 0; a < 3; ++a) {
        std::string c = p + "." + "xyz"[a];
        if (!(n.attrs[attr::kAxes] & (1 << a))) comps[a] = c;
        else if (zero) comps[a] = "abs(" + c + ")";  // abs(x - 0) + 0 is abs(x), bit for bit
        else comps[a] = "abs(" + c + " - " + o + "." + "xyz"[a] + ") + " + o + "." + "xyz"[a];
      }
      co_return co_await w.shape(n.kids[0], w.point("vec3(" + comps[0] + ", " + comps[1] + ", " + comps[2] + ")", id));
    }
    case KindId::Repeat: co_return co_await w.shape(n.kids[0], w.point(call(w, "sdfc_repeat", p, n), id));
    case KindId::RepeatFinite: co_return co_await w.shape(n.kids[0], w.point(call(w, "sdfc_repeat_finite", p, n), id));
    case KindId::Instances: {
      const Node& positions = w.node(n.args[0]);
      if (positions.is_const() && positions.data.empty()) {
        w.set_colour(default_colour());  // an empty set of instances is nowhere, in no colour
        co_return w.dist("1e+30", id);
      }
      std::string arr = w.value(n.args[0]);
      std::string bound;
      if (positions.is_const()) {
        std::size_t count = positions.data.size() / 3;
        bound = std::to_string(count);
      } else {
        const Param& param = w.module().params[static_cast<std::size_t>(positions.attrs[attr::kParam])];
        // The runtime may set fewer active positions than the array holds, never more.
        bound = "min(" + uniform_count_name(param) + ", " + std::to_string(param.max_count) + ")";
      }
      bool smooth = n.attrs[attr::kCombine] == 1;
      std::string k = smooth ? w.value(n.args[1]) : "";
      const char* smin = kSminHelpers[n.attrs[attr::kInstancesKernel]];
      if (smooth) w.use_helper(smin);
      // The first instance seeds the accumulator and the loop combines the rest; combining into
      // 1e+30 first would give the same values, but llvmpipe runs this form about 10% faster on
      // the bouncy balls (docs/benchmarks.md). The child's code appears twice: it is usually a
      // primitive. The evaluator (eval.cpp) folds in the same order.
      // A constant array has at least one entry here, so it needs neither the count nor the branch.
      std::string acc = w.dist("1e+30", id);
      // The colour function: the colour so far beside the distance so far, each copy's colour its
      // entry of the colours array, or else the child's.
      const bool colour = w.colour_mode();
      // Copy i takes colour i mod their count: a constant array's length, or a uniform one's active
      // count (at least 1: an array set to none reads its unset entry 0).
      const bool has_colours = colour && n.args.size() > 2;  // sceneSDF reads none
      const bool const_colours = has_colours && w.node(n.args[2]).is_const();
      const std::string colours = !has_colours ? "" : const_colours ? w.array_global(n.args[2], "sdfc_colours") : w.value(n.args[2]);
      std::string colour_count;
      if (!colours.empty()) {
        const Node& c = w.node(n.args[2]);
        colour_count = const_colours ? std::to_string(c.data.size() / 3)
                                     : "max(min(" + uniform_count_name(w.module().params[static_cast<std::size_t>(c.attrs[attr::kParam])]) +
                                           ", " + std::to_string(w.module().params[static_cast<std::size_t>(c.attrs[attr::kParam])].max_count) + "), 1)";
      }
      const std::string col = colour ? w.colour_var(default_colour(), id) : "";
      auto copy_colour = [&](const std::string& index) {
        if (colours.empty()) return w.colour();
        return colours + "[" + (index == "0" || colour_count == "1" ? "0" : index + " % " + colour_count) + "]";
      };
      // Folds copy `di` (colour `ci`) into the value so far.
      auto fold = [&](const std::string& di, const std::string& ci) {
        if (!colour) {
          w.statement(acc + " = " + (smooth ? std::string(smin) + "(" + acc + ", " + di + ", " + k + ")" : "min(" + acc + ", " + di + ")") + ";", id);
        } else if (!smooth) {
          w.statement("if (" + di + " < " + acc + ") { " + acc + " = " + di + "; " + col + " = " + ci + "; }", id);
        } else {
          std::string mixed = blended_colour(w, n.attrs[attr::kInstancesKernel], acc, di, k, col, ci, id);
          w.statement(acc + " = " + smin + "(" + acc + ", " + di + ", " + k + ");", id);
          w.statement(col + " = " + mixed + ";", id);
        }
      };
      if (!positions.is_const()) {
        std::string n_active = w.fresh("n");
        w.statement("int " + n_active + " = " + bound + ";", id);
        w.open_block("if (" + n_active + " > 0)", id);
        bound = n_active;
      }
      std::string first = co_await w.shape(n.kids[0], w.point(p + " - " + arr + "[0]", id));
      w.statement(acc + " = " + first + ";", id);
      if (colour) w.statement(col + " = " + copy_colour("0") + ";", id);
      if (const InstancesCulling* plan = w.instances_culling(id)) {
        // Groups of consecutive positions, each visited where its box (the hull of its positions
        // grown by the child's box) is within reach; the fold keeps the array's order.
        w.use_helper("sdfc_box_distance");
        std::string groups = w.instance_groups(n.args[0], *plan);
        std::string g = w.fresh("g"), first_i = w.fresh("i"), i = w.fresh("i");
        std::string size = std::to_string(plan->group_size);
        w.open_block("for (int " + g + " = 0; " + g + " < " + std::to_string(plan->group_count) + "; ++" + g + ")", id);
        w.statement("int " + first_i + " = " + g + " * " + size + ";", id);
        w.statement("if (" + first_i + " >= " + bound + ") break;", id);
        std::string test = "sdfc_box_distance(" + p + ", " + groups + "[2 * " + g + "] + " + glsl_vec3_literal(plan->child.lo) + ", " +
                           groups + "[2 * " + g + " + 1] + " + glsl_vec3_literal(plan->child.hi) + ")";
        if (plan->child.growth != 1.0f) test = glsl_float(plan->child.growth) + " * " + test;
        std::string allowance = plan->reach > 0 ? acc + " + " + glsl_literal(plan->reach) : acc;
        w.open_block("if (" + test + " <= max(" + allowance + ", 0.0))", id);
        w.open_block("for (int " + i + " = max(" + first_i + ", 1); " + i + " < min(" + first_i + " + " + size + ", " + bound +
                         "); ++" + i + ")", id);
        std::string di = co_await w.shape(n.kids[0], w.point(p + " - " + arr + "[" + i + "]", id));
        fold(di, copy_colour(i));
        w.close_block(id);
        w.close_block(id);
        w.close_block(id);
      } else if (bound != "1") {
        std::string i = w.fresh("i");
        w.open_block("for (int " + i + " = 1; " + i + " < " + bound + "; ++" + i + ")", id);
        std::string di = co_await w.shape(n.kids[0], w.point(p + " - " + arr + "[" + i + "]", id));
        fold(di, copy_colour(i));
        w.close_block(id);
      }
      if (!positions.is_const()) w.close_block(id);
      w.set_colour(colour ? col : default_colour());
      co_return acc;
    }
    case KindId::Iterate:
    case KindId::Count: break;
  }
  throw InternalError("no GLSL implementation of " + kind_info(n.kind()).op);
}

}  // namespace sdfc
