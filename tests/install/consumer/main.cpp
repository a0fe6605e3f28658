// Compiles a scene given as text to a glsl300es snippet through the installed library and prints it;
// exit 1 with the diagnostics when the scene is invalid.
#include <cstdio>

#include <sdfc/driver.h>

int main() {
  const char* scene = R"({"version": 1, "root": {"op": "smooth_union", "k": 0.3, "children": [
      {"op": "sphere", "radius": 1}, {"op": "translate", "offset": [1.2, 0, 0], "child": {"op": "box", "half_size": [0.5, 0.5, 0.5]}}]}})";
  sdfc::DiagnosticSink sink("consumer.json");
  sdfc::Scene parsed;
  if (!sdfc::load_scene_text(scene, sink, parsed)) {
    std::fputs(sink.format_all().c_str(), stderr);
    return 1;
  }
  sdfc::CompileOptions options;
  options.target = sdfc::Target::Glsl300es;
  sdfc::CompileOutput out = sdfc::compile_scene(parsed, options, "consumer.json");
  std::fputs(out.glsl.c_str(), stdout);
  return 0;
}
