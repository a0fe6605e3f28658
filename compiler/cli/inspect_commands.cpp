// sdfc eval, catalogue and schema: the scene at a point, the node kinds, the JSON Schema.
#include "cli/commands.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "kinds/docs.h"
#include "driver.h"
#include "eval/eval.h"
#include "support/float_format.h"

#include "cli/cli_args.h"

namespace sdfc::cli {

int cmd_eval(int argc, char** argv) {
  Args a = parse_args(argc, argv, 2, {"--double", "--no-opt", "--no-cull", "--gradient", "--color"}, {});
  if (a.positional.size() != 4) throw UsageError{"eval takes a scene file and three coordinates"};
  if (a.has("--gradient") && a.has("--color")) throw UsageError{"eval takes --gradient or --color, not both"};
  double xyz[3];
  for (int i = 0; i < 3; ++i) {
    const std::string& s = a.positional[static_cast<std::size_t>(i + 1)];
    char* end = nullptr;
    xyz[i] = std::strtod(s.c_str(), &end);
    // A coordinate is a finite float (the interpreter in float and the shader see one): nan, inf and
    // magnitudes that do not round to a float (3.4028236e38, 1e39) are bad usage, as in a scene.
    if (s.empty() || *end != '\0' || !std::isfinite(xyz[i]) || std::fabs(xyz[i]) >= 0x1.ffffffp127)
      throw UsageError{"coordinate '" + s + "' is not a finite float (magnitude at most 3.4028235e38)"};
  }
  // The evaluator promises finite results (spec/tolerance.md); a NaN or infinite one is a bug in sdfc.
  auto not_finite = [&](double value, const char* what) {
    throw InternalError("the " + std::string(what) + " at (" + shortest_double(xyz[0]) + ", " + shortest_double(xyz[1]) +
                        ", " + shortest_double(xyz[2]) + ") is " + shortest_double(value) +
                        ", not a finite number (please report this with the scene file)");
  };
  DiagnosticSink sink(a.positional[0]);
  Scene scene;
  if (!load_scene_file(a.positional[0], sink, scene)) return report(sink);
  Module m = lower_scene(scene);
  if (!a.has("--no-opt")) m = optimize(m);
  const bool cull = !a.has("--no-cull") && scene.render_settings.cull;
  if (a.has("--gradient")) {
    // Exact gradient by dual numbers (double), with central differences beside it as a cross-check.
    Evaluator<Dual<double>> dual(m, {}, cull);
    Evaluator<double> plain(m, {}, cull);
    glm::dvec3 p(xyz[0], xyz[1], xyz[2]);
    DistanceGradient g = gradient_at(dual, p);
    glm::dvec3 fd = finite_difference_gradient(plain, p, 1e-6);
    if (!std::isfinite(g.distance)) not_finite(g.distance, "distance");
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(g.gradient[i])) not_finite(g.gradient[i], "gradient");
    std::printf("distance %s\ngradient %s %s %s\nfinite differences (h = 1e-6) %.9g %.9g %.9g\n",
                shortest_double(g.distance).c_str(), shortest_double(g.gradient.x).c_str(),
                shortest_double(g.gradient.y).c_str(), shortest_double(g.gradient.z).c_str(), fd.x, fd.y, fd.z);
    return kExitOk;
  }
  if (a.has("--color")) {
    // The colour function is written without culling (spec/nodes.md, "Colour"): so is this.
    auto print = [&](const auto& e, auto x, auto y, auto z) {
      const auto d = e.distance({x, y, z});
      if (!std::isfinite(double(d.v))) not_finite(double(d.v), "distance");
      // Each number as the shortest text that reads back to it in the evaluator's precision.
      auto text = [](auto v) { return std::is_same_v<decltype(v), float> ? glsl_float(float(v)) : shortest_double(double(v)); };
      std::printf("distance %s\ncolor %s %s %s\n", text(d.v).c_str(), text(d.c[0]).c_str(), text(d.c[1]).c_str(), text(d.c[2]).c_str());
    };
    if (a.has("--double")) print(Evaluator<Coloured<double>>(m, {}, false), xyz[0], xyz[1], xyz[2]);
    else print(Evaluator<Coloured<float>>(m, {}, false), float(xyz[0]), float(xyz[1]), float(xyz[2]));
    return kExitOk;
  }
  if (a.has("--double")) {
    Evaluator<double> e(m, {}, cull);
    double d = e.distance({xyz[0], xyz[1], xyz[2]});
    if (!std::isfinite(d)) not_finite(d, "distance (double)");
    std::printf("%s\n", shortest_double(d).c_str());
  } else {
    Evaluator<float> e(m, {}, cull);
    float d = e.distance({static_cast<float>(xyz[0]), static_cast<float>(xyz[1]), static_cast<float>(xyz[2])});
    if (!std::isfinite(d)) not_finite(d, "distance (float)");
    std::printf("%.9g\n", static_cast<double>(d));
  }
  return kExitOk;
}


int cmd_catalogue(int argc, char** argv) {
  Args a = parse_args(argc, argv, 2, {"--markdown"}, {});
  if (!a.positional.empty()) throw UsageError{"catalogue takes no arguments"};
  print_out(a.has("--markdown") ? catalogue_markdown() : catalogue_text());
  return kExitOk;
}

int cmd_schema(int argc, char** argv) {
  Args a = parse_args(argc, argv, 2, {}, {});
  if (!a.positional.empty()) throw UsageError{"schema takes no arguments"};
  print_out(scene_json_schema().dump(2) + "\n");
  return kExitOk;
}

}  // namespace sdfc::cli
