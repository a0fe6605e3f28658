#include "city_scene.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace sdfc::bench {

namespace {

// splitmix64, as the script's Rng.
struct Rng {
  std::uint64_t state;
  std::uint64_t next() {
    state += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  long long in(long long lo, long long hi) { return lo + static_cast<long long>(next() % static_cast<std::uint64_t>(hi - lo + 1)); }
};

// m thousandths as a JSON number, as the script's num(): 1500 -> 1.5, -50 -> -0.05, 2000 -> 2.
std::string num(long long m) {
  std::string sign = m < 0 ? "-" : "";
  if (m < 0) m = -m;
  long long whole = m / 1000, frac = m % 1000;
  if (frac == 0) return sign + std::to_string(whole);
  char buf[8];
  std::snprintf(buf, sizeof buf, "%03lld", frac);
  std::string f = buf;
  while (f.back() == '0') f.pop_back();
  return sign + std::to_string(whole) + "." + f;
}

std::string vec(long long a, long long b, long long c) { return "[" + num(a) + ", " + num(b) + ", " + num(c) + "]"; }

struct Kind {
  const char* name;
  int weight;
};
constexpr Kind kKinds[] = {{"box", 34},    {"round_box", 14},  {"capped_cylinder", 12}, {"capped_cone", 8}, {"sphere", 7},
                           {"torus", 7},   {"octahedron", 6},  {"ellipsoid", 7},        {"capsule", 5}};

constexpr long long kSpacing = 4000, kJitter = 500, kMinHalf = 400, kMaxHalf = 1400;

std::string pick_kind(Rng& rng) {
  long long r = rng.in(0, 99);
  for (const Kind& k : kKinds) {
    if (r < k.weight) return k.name;
    r -= k.weight;
  }
  throw std::logic_error("internal error: the city's kind weights do not add up to 100");
}

}  // namespace

std::string city_scene_json(int count, std::uint64_t seed) {
  if (count < 1 || count > kCityMaxCount)
    throw std::invalid_argument("city count " + std::to_string(count) + " is outside 1 to " + std::to_string(kCityMaxCount));
  Rng rng{seed};
  long long side = 1;
  while (side * side < count) ++side;
  long long rows = (count + side - 1) / side;
  long long r2 = (side * side + rows * rows) / 4 + 1;
  std::vector<std::string> children;
  for (long long i = 0; i < count; ++i) {
    long long col = i % side, row = i / side;
    long long x = (2 * col - (side - 1)) * kSpacing / 2 + rng.in(0, 2 * kJitter) - kJitter;
    long long z = (2 * row - (rows - 1)) * kSpacing / 2 + rng.in(0, 2 * kJitter) - kJitter;
    long long dc = 2 * col - (side - 1), dr = 2 * row - (rows - 1);
    long long d2 = (dc * dc + dr * dr) / 4;
    long long tall = 1000 + 5000 * std::max(0LL, r2 - d2) / r2;
    std::string kind = pick_kind(rng);
    long long w = rng.in(kMinHalf, kMaxHalf);
    long long d = rng.in(kMinHalf, kMaxHalf);
    long long h = rng.in(300, tall);
    long long turn = rng.in(0, 99);
    long long angle = rng.in(5, 85);
    enum { None, Axis, Euler } rotate = None;
    std::string shape;
    long long y = 0;
    if (kind == "box") {
      shape = "{\"op\": \"box\", \"half_size\": " + vec(w, h, d) + "}";
      y = h;
      if (turn < 40) rotate = Axis;
    } else if (kind == "round_box") {
      long long rr = std::min({w, h, d}) / 4;
      shape = "{\"op\": \"round_box\", \"half_size\": " + vec(w - rr, h - rr, d - rr) + ", \"radius\": " + num(rr) + "}";
      y = h;
      if (turn < 40) rotate = Axis;
    } else if (kind == "capped_cylinder") {
      shape = "{\"op\": \"capped_cylinder\", \"half_height\": " + num(h) + ", \"radius\": " + num(w) + "}";
      y = h;
    } else if (kind == "capped_cone") {
      shape = "{\"op\": \"capped_cone\", \"half_height\": " + num(h) + ", \"bottom_radius\": " + num(w) +
              ", \"top_radius\": " + num(w * (turn % 60) / 100) + "}";
      y = h;
    } else if (kind == "sphere") {
      shape = "{\"op\": \"sphere\", \"radius\": " + num(w) + "}";
      y = w;
    } else if (kind == "torus") {
      long long minor = w / 4, major = w - minor;
      shape = "{\"op\": \"torus\", \"major_radius\": " + num(major) + ", \"minor_radius\": " + num(minor) + "}";
      if (turn < 50) {  // standing on its rim, turned about y
        rotate = Euler;
        y = w;
      } else {
        y = minor;
      }
    } else if (kind == "octahedron") {
      shape = "{\"op\": \"octahedron\", \"size\": " + num(w) + "}";
      y = w;
      if (turn < 40) rotate = Axis;
    } else if (kind == "ellipsoid") {
      shape = "{\"op\": \"ellipsoid\", \"radii\": " + vec(w, h, d) + "}";
      y = h;
      if (turn < 40) rotate = Axis;
    } else {  // capsule: a vertical post
      long long r = w / 2;
      shape = "{\"op\": \"capsule\", \"a\": " + vec(0, -h, 0) + ", \"b\": " + vec(0, h, 0) + ", \"radius\": " + num(r) + "}";
      y = h + r;
    }
    if (rotate == Axis)
      shape = "{\"op\": \"rotate\", \"axis\": [0, 1, 0], \"angle\": " + num(angle * 1000) + ", \"child\": " + shape + "}";
    else if (rotate == Euler)
      shape = "{\"op\": \"rotate\", \"euler\": " + vec(90000, angle * 1000, 0) + ", \"child\": " + shape + "}";
    children.push_back("{\"op\": \"translate\", \"offset\": " + vec(x, y, z) + ", \"child\": " + shape + "}");
  }

  long long extent = std::max(side, rows) * kSpacing / 2 + kSpacing;
  std::string camera = vec(extent, extent * 8 / 10 + 6000, extent * 15 / 10);
  std::string target = vec(0, 0, -(extent / 5));
  long long max_distance = extent * 4 + 20000;
  std::string fog = num(std::max(1LL, 350000 / extent));
  std::string c = std::to_string(count), s = std::to_string(seed);
  std::string out;
  out += "{\n";
  out += "  \"version\": 1,\n";
  out += "  \"description\": \"A generated city of " + c + " objects (python3 scripts/gen-city.py --count " + c + " --seed " + s +
         "): varied primitives on a jittered grid, one union over a floor plane.\",\n";
  out += "  \"render\": {\n";
  out += "    \"camera\": {\"position\": " + camera + ", \"target\": " + target + ", \"fov\": 45},\n";
  out += "    \"shading\": \"lit\",\n";
  out += "    \"lights\": [{\"direction\": [0.5, 0.9, 0.3], \"color\": [1, 0.96, 0.9], \"intensity\": 0.85}],\n";
  out += "    \"ambient\": 0.2,\n";
  out += "    \"shadows\": \"hard\",\n";
  out += "    \"fog\": {\"density\": " + fog + ", \"color\": [0.62, 0.68, 0.75]},\n";
  out += "    \"background\": {\"top\": [0.45, 0.58, 0.75], \"bottom\": [0.62, 0.68, 0.75]},\n";
  out += "    \"march\": {\"max_distance\": " + num(max_distance) + "}\n";
  out += "  },\n";
  out += "  \"root\": {\"op\": \"union\", \"children\": [\n";
  out += "    {\"op\": \"plane\", \"normal\": [0, 1, 0], \"offset\": 0}";
  for (const auto& child : children) out += ",\n    " + child;
  out += "\n  ]}\n}\n";
  return out;
}

}  // namespace sdfc::bench
