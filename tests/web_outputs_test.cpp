// The web outputs and the vertex stage's SPIR-V as the command line writes them (issue 26): the ES
// module and page of hostile file names read by a real JavaScript parser (node), the module's
// tablesTexture, and spirv-val on both stages. The browser side is tests/web/check_web.py.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

#include "support/test_util.h"
#include "web/web_export.h"

using namespace sdfc;
using namespace sdfc::test;
namespace fs = std::filesystem;

// Issue 26: the web outputs of hostile file names, read by a real JavaScript parser (node), and the
// vertex stage's SPIR-V.
namespace {
struct ShellResult {
  int exit_code;
  std::string output;  // standard output and error together
};
ShellResult shell(const std::string& command) {
  static int counter = 0;
  const std::string log = scratch_file("shell" + std::to_string(counter++) + ".log");
  int status = std::system(("(" + command + ") >" + log + " 2>&1").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), read_text(log)};
}
// A single-quoted shell word: every byte but ' stands for itself there (CR, LF, backslash included).
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
// The page's script as the HTML parser finds it: from its <script> tag to the first "</script>".
std::string page_script(const std::string& page) {
  const std::string open = "<script type=\"module\">";
  std::size_t begin = page.find(open);
  if (begin == std::string::npos) return "";
  begin += open.size();
  return page.substr(begin, page.find("</script>", begin) - begin);
}
bool node_installed() { return shell("command -v node").exit_code == 0; }
}  // namespace

TEST_CASE("the ES module and page of hostile file names parse in node") {
  // node is a test package (scripts/install-deps.sh --with-tests): there is no skipping without it.
  INFO("node is not installed (bash scripts/install-deps.sh --with-tests installs nodejs)");
  REQUIRE(node_installed());
  const std::string scene = read_text(example_file("primitives.json"));
  // Every character JavaScript treats as a line end (LF, CR, U+2028, U+2029), a backslash at the
  // end, quotes, HTML's comment and tag openers, and a byte that is not UTF-8.
  const std::vector<std::string> names = {"cr\r.json", "lf\n.json", "ls\xE2\x80\xA8.json", "ps\xE2\x80\xA9.json", "end\\",
                                          "q\"'`.json", "c<!--x--><b>&amp;.json", "bad\xFF.json", "crlf\r\nx = 1;\r\n"};
  fs::path dir = fs::path(scratch_file("hostile-names"));
  fs::create_directories(dir);
  auto parses = [&](const std::string& what, const std::string& module, const std::string& page) {
    const std::string m = (dir / "m.mjs").string(), s = (dir / "page.mjs").string();
    std::ofstream(m, std::ios::binary) << module;
    std::ofstream(s, std::ios::binary) << page_script(page);
    auto check_module = shell("node --check " + m), check_page = shell("node --check " + s);
    INFO(what << ": module: " << check_module.output << "page script: " << check_page.output);
    CHECK(check_module.exit_code == 0);
    CHECK(check_page.exit_code == 0);
    CHECK(page.find("</script>") == page.rfind("</script>"));  // one script, ended where sdfc ends it
    // Imported, it evaluates (a parse error anywhere in it would fail here too).
    auto run = shell("node " + source_dir() + "/tests/web/module_in_node.mjs " + m + " no-tables");
    INFO(run.output);
    CHECK(run.exit_code == 0);
  };
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string path = (dir / names[i]).string(), module = (dir / "out.mjs").string(), page = (dir / "out.html").string();
    std::ofstream(path, std::ios::binary) << scene;
    auto r = run_sdfc("compile " + quoted(path) + " -o /dev/null --module " + module + " --html " + page);
    INFO("name " << i << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    const std::string text = read_text(module);
    // The header names the file as a string literal: JSON's escapes, invalid bytes as U+FFFD.
    const std::string literal = nlohmann::json(names[i]).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    if (names[i].find('<') == std::string::npos && names[i].find("\xE2\x80") == std::string::npos)
      CHECK(text.find(" from " + literal + ": ") != std::string::npos);
    for (const char* end : {"\r", "\xE2\x80\xA8", "\xE2\x80\xA9"}) CHECK(text.find(end) == std::string::npos);
    parses("name " + std::to_string(i), text, read_text(page));
  }
  // No file can be named "*/" ('/' ends a path's part), but the functions take any title.
  CompileOptions o;
  o.target = Target::Glsl300es;
  o.full_shader = o.vertex_shader = true;
  CompileOutput out = compile_scene(scene_from(scene), o, "x.json");
  for (const std::string title : {"*/ x = 1; /*", "</script><script>", "a\u2028b\u2029c\r\nd\\"}) {
    WebShaders w{out.glsl, out.vertex_glsl, uniforms_json(out.uniforms, Target::Glsl300es, 1, Bounds{}), title};
    parses("title " + title, es_module(w), html_page(w));
  }
}

TEST_CASE("the ES module's tablesTexture builds the texture of the tables entry") {
  INFO("node is not installed (bash scripts/install-deps.sh --with-tests installs nodejs)");
  REQUIRE(node_installed());
  // city.json keeps union tables in a texture (the default --table-data); primitives.json has none.
  for (const char* scene : {"city.json", "primitives.json"}) {
    const std::string module = scratch_file(std::string(scene) + ".mjs");
    REQUIRE(run_sdfc("compile " + example_file(scene) + " -o /dev/null --module " + module).exit_code == 0);
    auto run = shell("node " + source_dir() + "/tests/web/module_in_node.mjs " + module + " " +
                     (std::string(scene) == "city.json" ? "tables" : "no-tables"));
    INFO(scene << ": " << run.output);
    CHECK(run.exit_code == 0);
  }
}

TEST_CASE("compile writes the vertex stage's SPIR-V and spirv-val accepts both stages") {
  const std::string frag = scratch_file("stage.frag.spv"), vert = scratch_file("stage.vert.spv");
  fs::remove(vert);
  auto r = run_sdfc("compile " + example_file("primitives.json") + " --target vulkan450 -o /dev/null --spirv " + frag +
                    " --spirv-vertex " + vert);
  REQUIRE(r.exit_code == 0);
  // The execution model of each module's OpEntryPoint (opcode 15; 0 vertex, 4 fragment), after the
  // 5-word header; each instruction's first word holds its word count above its opcode.
  auto execution_model = [](const std::string& path) {
    std::string bytes = read_text(path);
    std::vector<std::uint32_t> w(bytes.size() / 4);
    std::memcpy(w.data(), bytes.data(), w.size() * 4);
    if (w.size() < 5 || w[0] != 0x07230203u) return -1;
    for (std::size_t i = 5; i < w.size() && (w[i] >> 16) > 0; i += w[i] >> 16)
      if ((w[i] & 0xffffu) == 15 && i + 1 < w.size()) return static_cast<int>(w[i + 1]);
    return -1;
  };
  CHECK(execution_model(frag) == 4);
  CHECK(execution_model(vert) == 0);
  // spirv-val (spirv-tools, a build package) for the Vulkan 1.0 environment glslang targets.
  for (const std::string& spv : {frag, vert}) {
    auto v = shell("spirv-val --target-env vulkan1.0 " + spv);
    INFO(spv << ": " << v.output);
    CHECK(v.exit_code == 0);
  }
  CHECK(run_sdfc("help compile").out.find("--spirv-vertex FILE") != std::string::npos);
  CHECK(run_sdfc("compile " + example_file("primitives.json") + " --spirv-vertex " + vert).exit_code == 2);  // needs vulkan450
  auto unwritable =
      run_sdfc("compile " + example_file("primitives.json") + " --target vulkan450 -o /dev/null --spirv-vertex /nonexistent/v.spv");
  CHECK(unwritable.exit_code == 1);  // a failed write: exit 1, the path and the reason
  CHECK(unwritable.err.find("cannot write /nonexistent/v.spv") != std::string::npos);
}
