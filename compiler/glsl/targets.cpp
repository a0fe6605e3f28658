#include "glsl/targets.h"

namespace sdfc {

bool parse_target(const std::string& name, Target& out) {
  if (name == "glsl410") out = Target::Glsl410;
  else if (name == "glsl300es") out = Target::Glsl300es;
  else if (name == "vulkan450") out = Target::Vulkan450;
  else if (name == "shadertoy") out = Target::Shadertoy;
  else return false;
  return true;
}

const char* target_name(Target t) {
  switch (t) {
    case Target::Glsl410: return "glsl410";
    case Target::Glsl300es: return "glsl300es";
    case Target::Vulkan450: return "vulkan450";
    case Target::Shadertoy: return "shadertoy";
  }
  return "?";
}

std::vector<std::string> target_names() { return {"glsl410", "glsl300es", "vulkan450", "shadertoy"}; }

std::vector<std::string> target_preamble(Target t) {
  switch (t) {
    case Target::Glsl410: return {"#version 410 core"};
    case Target::Glsl300es: return {"#version 300 es", "precision highp float;", "precision highp int;"};
    case Target::Vulkan450: return {"#version 450"};
    case Target::Shadertoy: return {};  // Shadertoy writes its own
  }
  return {};
}

std::string target_frag_output(Target t, const std::string& name) {
  if (t == Target::Vulkan450) return "layout(location = 0) out vec4 " + name + ";";
  if (t == Target::Shadertoy) return "";
  return "out vec4 " + name + ";";
}

std::string shadertoy_prelude() {
  return "#version 300 es\n"
         "precision highp float;\n"
         "precision highp int;\n"
         "uniform vec3 iResolution;\n"
         "uniform float iTime;\n"
         "uniform float iTimeDelta;\n"
         "uniform int iFrame;\n"
         "uniform vec4 iMouse;\n"
         "uniform vec4 iDate;\n"
         "out vec4 sdfc_shadertoy_color;\n"
         "#line 1\n";
}

std::string shadertoy_main() { return "\nvoid main() { mainImage(sdfc_shadertoy_color, gl_FragCoord.xy); }\n"; }

}  // namespace sdfc
