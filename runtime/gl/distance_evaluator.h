#pragma once
// Runs the compiler's emitted `float sceneSDF(vec3 p)` (or `vec3 sceneColor(vec3 p)`) on the GPU, or
// Mesa llvmpipe in CI, at given points and reads the values back, so tests and `sdfc check` can hold
// the generated GLSL against the CPU evaluator. Draws offscreen in a HeadlessContext.
#include <cstddef>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "gl/context.h"
#include "glsl/emit.h"

namespace sdfc::gl {

// What a DistanceEvaluator's program computes at each point: sceneSDF, or (for a scene with colour)
// sceneColor.
enum class FieldOutput { Distance, Colour };

// Runs the emitted glsl410 snippet (text exactly as the compiler emits it: no #version line; it
// declares its own uniforms, possibly with initializers) on points. Must not outlive its context.
class DistanceEvaluator {
 public:
  // Prepends "#version 410 core", appends a fragment shader main. Throws std::runtime_error with the
  // GL info log (and the numbered source) on compile/link failure. Sets every uniform from its
  // UniformInfo default (arrays: the active entries; uniforms the GL compiler optimised out are
  // skipped).
  DistanceEvaluator(HeadlessContext& ctx, const std::string& snippet, const std::vector<UniformInfo>& uniforms,
                    FieldOutput output = FieldOutput::Distance);
  ~DistanceEvaluator();
  DistanceEvaluator(const DistanceEvaluator&) = delete;
  DistanceEvaluator& operator=(const DistanceEvaluator&) = delete;

  // Replaces a uniform's value: one value per component ("vec3": 3 per entry; arrays: as many
  // entries as given, from entry 0; "int": the values are rounded). Returns false when the uniform
  // is declared but the GL compiler optimised it out; throws std::invalid_argument for a name not
  // in the uniform list, a value count that does not fit its type, or the union tables' texture
  // (its texels are the scene's constants, uploaded once with the program).
  bool set_uniform_values(const std::string& name, const std::vector<float>& values);

  // One distance per point, in order, exactly as the shader wrote them (NaN and Inf included).
  // Throws std::runtime_error on a GL error or an incomplete framebuffer.
  // (FieldOutput::Colour: four floats per point, the colour and a 0.)
  std::vector<float> evaluate(const std::vector<glm::vec3>& points);
  // FieldOutput::Colour: sceneColor at each point.
  std::vector<glm::vec3> evaluate_colours(const std::vector<glm::vec3>& points);

  // How many points one draw covers; larger batches are split into draws of this size.
  std::size_t chunk_points() const { return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_); }

 private:
  HeadlessContext& ctx_;
  std::vector<UniformInfo> uniforms_;
  unsigned program_ = 0, vertex_array_ = 0, points_texture_ = 0, distance_texture_ = 0, framebuffer_ = 0;
  unsigned table_texture_ = 0;  // the union tables' texture (gl/table_texture.h), when the shader has one
  int width_ = 0, height_ = 0;  // the chunk: points texture and render target size
  int components_ = 1;          // floats per point written: 1 (R32F distance) or 4 (RGBA32F colour)
  void release() noexcept;
};

}  // namespace sdfc::gl
