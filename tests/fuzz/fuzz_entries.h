#pragma once
// The fuzz targets' entry functions. Each takes one input and says what became of it; a finding (a
// crash aside) is a non-empty `finding`. The libFuzzer targets (compile_fuzzer.cpp, eval_fuzzer.cpp)
// abort on a finding, so libFuzzer saves the input; the regression suite (regression_test.cpp)
// replays tests/fuzz/regressions/ and the seed corpus through the same functions in every build,
// g++ and without libFuzzer included.
#include <cstddef>
#include <cstdint>
#include <string>

namespace sdfc::fuzz {

enum class Verdict {
  Rejected,  // not a scene: the compiler said why with diagnostics (a user error, which is fine)
  Accepted,  // a valid scene that went through every stage the target runs
};

struct Outcome {
  Verdict verdict = Verdict::Rejected;
  std::string finding;  // empty unless the compiler is at fault: what went wrong
  bool ok() const { return finding.empty(); }
};

// Read JSON -> validate -> lower -> optimize -> emit GLSL for every target (each validated by
// glslang, as compile_scene does) and, for one input in four, a full-shader variant picked by a
// hash of the input. A
// rejected input must come back as at least one well-formed diagnostic; an InternalError, any other
// exception, or a verifier failure is a finding.
Outcome compile_one(const std::uint8_t* data, std::size_t size);

// Evaluates a scene in the float interpreter against the double reference at `sdfc check`'s points
// (check_points, 64 of them), under the tolerance policy (compare_to_reference), as `sdfc check`
// does: the optimized IR in float, and the unoptimized IR in float (its budget from the IR it walks),
// each against the optimized IR in double; a NaN from a finite point in either precision is a
// finding too. An input that starts with '{' (after whitespace) is scene JSON; any other input
// is a recipe: its first bytes seed random_scene (check/random_scene.h) and pick its options, so most
// of the fuzzer's inputs are valid scenes.
Outcome eval_one(const std::uint8_t* data, std::size_t size);

// The scene JSON an eval_one input stands for ("" when it is rejected), for reports and tests.
std::string eval_scene_text(const std::uint8_t* data, std::size_t size);

}  // namespace sdfc::fuzz
