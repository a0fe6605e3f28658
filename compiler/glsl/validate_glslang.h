#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "glsl/targets.h"

namespace sdfc {

struct GlslangError {
  int line = 0;  // 1-based line in the source given, 0 when glslang named none
  std::string message;
};

struct GlslangResult {
  bool ok = false;
  std::vector<GlslangError> errors;
  std::string log;
};

enum class ShaderStage { Fragment, Vertex };

// Compiles and links a complete shader of the stage (a fragment shader by default) in process with
// glslang. With `spirv`, also generates SPIR-V (Vulkan target only).
GlslangResult glslang_check(const std::string& source, Target target, std::vector<std::uint32_t>* spirv = nullptr,
                            ShaderStage stage = ShaderStage::Fragment);

}  // namespace sdfc
