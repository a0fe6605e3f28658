#pragma once
#include <string>
#include <vector>

namespace sdfc {

// Shadertoy: GLSL ES 3.00 as Shadertoy wants it pasted: no #version or precision lines, no
// uniforms (params become constants), and a full shader defines mainImage(fragColor, fragCoord).
enum class Target { Glsl410, Glsl300es, Vulkan450, Shadertoy };

bool parse_target(const std::string& name, Target& out);
const char* target_name(Target t);
std::vector<std::string> target_names();
// The lines a complete shader for the target starts with: #version, and precision for ES.
std::vector<std::string> target_preamble(Target t);
// How the target declares the fragment output ("" for Shadertoy: mainImage's parameter is it).
std::string target_frag_output(Target t, const std::string& name);
// What Shadertoy puts around a pasted shader, for validating it as Shadertoy compiles it: the
// prelude (version, precision, its uniforms; ends with "#line 1" so line numbers stay the pasted
// code's) and the main that calls mainImage.
std::string shadertoy_prelude();
std::string shadertoy_main();

}  // namespace sdfc
