// Golden GLSL: every tests/golden/*.json and every example, for every target, compared with the
// expected file beside the input (tests/golden/NAME.TARGET.glsl; examples' in tests/golden/examples/).
// Regenerate after an intended change with: SDFC_UPDATE_GOLDEN=1 ctest -R golden  (or scripts/update-golden.sh)
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;
namespace fs = std::filesystem;

namespace {

void check_golden(const fs::path& input, const fs::path& expected_dir) {
  bool update = std::getenv("SDFC_UPDATE_GOLDEN") != nullptr;
  for (Target t : {Target::Glsl410, Target::Glsl300es, Target::Vulkan450, Target::Shadertoy}) {
    CompileOptions o;
    o.target = t;
    std::string glsl = compile_scene(scene_from(read_text(input.string())), o, input.filename().string()).glsl;
    fs::path expected = expected_dir / (input.stem().string() + "." + target_name(t) + ".glsl");
    INFO("golden file " << expected.string() << " (regenerate: SDFC_UPDATE_GOLDEN=1 ctest -R golden)");
    if (update) {
      fs::create_directories(expected_dir);
      std::ofstream(expected, std::ios::binary) << glsl;
    }
    REQUIRE(fs::exists(expected));
    CHECK(read_text(expected.string()) == glsl);
  }
}

}  // namespace

TEST_CASE("golden GLSL of the feature scenes in tests/golden") {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(source_dir() + "/tests/golden"))
    if (e.path().extension() == ".json") {
      check_golden(e.path(), e.path().parent_path());
      ++n;
    }
  CHECK(n >= 4);
}

TEST_CASE("golden GLSL of the examples") {
  for (const auto& path : example_paths()) check_golden(path, source_dir() + "/tests/golden/examples");
}
