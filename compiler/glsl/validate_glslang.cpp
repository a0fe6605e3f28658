#include "glsl/validate_glslang.h"

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include <mutex>
#include <sstream>

namespace sdfc {

namespace {

void parse_log(const std::string& log, std::vector<GlslangError>& out) {
  // Lines look like "ERROR: 0:12: 'foo' : undeclared identifier".
  std::istringstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("ERROR: ", 0) != 0) continue;
    std::string rest = line.substr(7);
    GlslangError e;
    e.message = rest;
    std::size_t c1 = rest.find(':');
    std::size_t c2 = c1 == std::string::npos ? c1 : rest.find(':', c1 + 1);
    if (c2 != std::string::npos) {
      try {
        e.line = std::stoi(rest.substr(c1 + 1, c2 - c1 - 1));
        std::size_t text = rest.find_first_not_of(' ', c2 + 1);
        e.message = text == std::string::npos ? "" : rest.substr(text);
      } catch (...) {
        e.line = 0;
      }
    }
    out.push_back(e);
  }
}

}  // namespace

GlslangResult glslang_check(const std::string& source, Target target, std::vector<std::uint32_t>* spirv, ShaderStage stage_kind) {
  static std::once_flag init;
  std::call_once(init, [] { glslang::InitializeProcess(); });

  GlslangResult result;
  const EShLanguage stage = stage_kind == ShaderStage::Vertex ? EShLangVertex : EShLangFragment;
  glslang::TShader shader(stage);
  // Shadertoy code is checked the way Shadertoy compiles it: inside its prelude and main.
  const bool wrap = target == Target::Shadertoy && stage == EShLangFragment;
  const std::string wrapped = wrap ? shadertoy_prelude() + source + shadertoy_main() : source;
  const char* text = wrapped.c_str();
  shader.setStrings(&text, 1);
  auto messages = static_cast<EShMessages>(EShMsgDefault);
  if (target == Target::Vulkan450) {
    shader.setEnvInput(glslang::EShSourceGlsl, stage, glslang::EShClientVulkan, 100);
    shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_0);
    shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_0);
    messages = static_cast<EShMessages>(EShMsgSpvRules | EShMsgVulkanRules);
  }
  // No OpenGL client environment for the GL targets: it would apply GL_ARB_gl_spirv rules and reject
  // plain `uniform float x;`.
  if (!shader.parse(GetDefaultResources(), 100, false, messages)) {
    result.log = shader.getInfoLog();
    parse_log(result.log, result.errors);
    return result;
  }
  glslang::TProgram program;  // declared after the shader, so it is destroyed first
  program.addShader(&shader);
  if (!program.link(messages)) {
    result.log = program.getInfoLog();
    parse_log(result.log, result.errors);
    if (result.errors.empty()) result.errors.push_back({0, result.log});
    return result;
  }
  if (spirv) {
    if (target != Target::Vulkan450) {
      result.errors.push_back({0, "SPIR-V output needs the vulkan450 target"});
      return result;
    }
    glslang::SpvOptions options;
    options.validate = true;
    glslang::GlslangToSpv(*program.getIntermediate(stage), *spirv, &options);
  }
  result.ok = true;
  return result;
}

}  // namespace sdfc
