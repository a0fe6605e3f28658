#include "support/test_util.h"

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

namespace sdfc::test {

std::string source_dir() { return SDFC_SOURCE_DIR; }

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in.good());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> example_paths() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(source_dir() + "/examples"))
    if (e.path().extension() == ".json") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

Scene scene_from(const std::string& json_text) {
  DiagnosticSink sink("test.json");
  Scene scene;
  bool ok = load_scene_text(json_text, sink, scene);
  INFO(sink.format_all());
  REQUIRE(ok);
  return scene;
}

std::vector<Diagnostic> errors_of(const std::string& json_text) {
  DiagnosticSink sink("test.json");
  Scene scene;
  bool ok = load_scene_text(json_text, sink, scene);
  REQUIRE_FALSE(ok);
  std::vector<Diagnostic> errors;
  for (const auto& d : sink.all())
    if (d.severity == Severity::Error) errors.push_back(d);
  return errors;
}

bool has_error(const std::vector<Diagnostic>& diags, const std::string& pointer, const std::string& text) {
  for (const auto& d : diags)
    if (d.location == pointer && (d.message + " (" + d.allowed + ")").find(text) != std::string::npos) return true;
  std::string all;
  for (const auto& d : diags) all += d.format() + "\n";
  UNSCOPED_INFO("diagnostics were:\n" << all);
  return false;
}

RunResult run_sdfc_under_xvfb(const std::string& args) {
  // run_sdfc prefixes the binary; wrap it by running the wrapper with the binary as its argument.
  return run_sdfc(args, "", "timeout 120 xvfb-run -a -s \"-screen 0 1280x1024x24\" ");
}

std::string example_file(const std::string& name) { return source_dir() + "/examples/" + name; }

std::string scratch_file(const std::string& name, const std::string& content) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / ("sdfc-scratch-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::path p = dir / name;
  if (!content.empty()) std::ofstream(p, std::ios::binary) << content;
  return p.string();
}

RunResult run_sdfc(const std::string& args, const std::string& stdin_file) { return run_sdfc(args, stdin_file, ""); }

RunResult run_sdfc(const std::string& args, const std::string& stdin_file, const std::string& wrapper) {
  namespace fs = std::filesystem;
  static int counter = 0;
  fs::path dir = fs::temp_directory_path() / ("sdfc-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string out = (dir / ("out" + std::to_string(counter))).string();
  std::string err = (dir / ("err" + std::to_string(counter++))).string();
  std::string cmd = wrapper + std::string(SDFC_BINARY) + " " + args + " >" + out + " 2>" + err +
                    (stdin_file.empty() ? " </dev/null" : " <" + stdin_file);
  int status = std::system(cmd.c_str());
  RunResult r{WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), read_text(out), read_text(err)};
  return r;
}

std::vector<glm::dvec3> probe_points(std::uint32_t seed, std::size_t random_count, double r) {
  std::vector<glm::dvec3> pts = {{0, 0, 0}, {r, 0, 0}, {0, r, 0}, {0, 0, r}, {-r, -r, -r}};
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j) {
      double a = r * i / 2, b = r * j / 2;
      pts.push_back({0, a, b});  // on the symmetry planes
      pts.push_back({a, 0, b});
      pts.push_back({a, b, 0});
    }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-r, r);
  for (std::size_t i = 0; i < random_count; ++i) pts.push_back({u(rng), u(rng), u(rng)});
  return pts;
}

std::vector<glm::dvec3> random_points(std::uint32_t seed, std::size_t count, double r) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-r, r);
  std::vector<glm::dvec3> pts;
  for (std::size_t i = 0; i < count; ++i) pts.push_back({u(rng), u(rng), u(rng)});
  return pts;
}

}  // namespace sdfc::test
