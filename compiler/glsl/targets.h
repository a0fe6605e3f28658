#pragma once
#include <string>
#include <vector>

namespace sdfc {

enum class Target { Glsl410, Glsl300es, Vulkan450 };

bool parse_target(const std::string& name, Target& out);
const char* target_name(Target t);
std::vector<std::string> target_names();
// The lines a complete shader for the target starts with: #version, and precision for ES.
std::vector<std::string> target_preamble(Target t);
// How the target declares the fragment output.
std::string target_frag_output(Target t, const std::string& name);

}  // namespace sdfc
