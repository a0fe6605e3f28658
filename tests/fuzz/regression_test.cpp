// The fuzz targets' entry functions (fuzz_entries.h) in a plain Catch2 suite, so every build (g++
// and without libFuzzer included) replays what the fuzzers found: each file in
// tests/fuzz/regressions/compile/ through compile_one, each in tests/fuzz/regressions/eval/ through
// eval_one, and the seed corpus (examples/ and tests/golden/) through both. The dictionary is held
// to the catalogue and the JSON Schema here too.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <set>

#include "catalogue/catalogue.h"
#include "kinds/docs.h"
#include "fuzz_entries.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;

namespace {

std::vector<std::string> files_in(const std::string& dir, const std::string& extension = "") {
  std::vector<std::string> out;
  if (!std::filesystem::is_directory(dir)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && (extension.empty() || e.path().extension() == extension) &&
        e.path().filename().string()[0] != '.')
      out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

const std::uint8_t* bytes_of(const std::string& s) { return reinterpret_cast<const std::uint8_t*>(s.data()); }

std::vector<std::string> seed_corpus() {
  std::vector<std::string> out = example_paths();
  for (const auto& f : files_in(source_dir() + "/tests/golden", ".json")) out.push_back(f);
  return out;
}

// The dictionary's entries, unescaped as libFuzzer reads them (\\, \", \xHH).
std::vector<std::string> dictionary_entries(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    start = end + 1;
    if (line.empty() || line[0] == '#') continue;
    std::size_t open = line.find('"'), close = line.rfind('"');
    REQUIRE(open != std::string::npos);
    REQUIRE(close > open);
    std::string value;
    for (std::size_t i = open + 1; i < close; ++i) {
      if (line[i] == '\\' && i + 1 < close) {
        char c = line[++i];
        if (c == 'x' && i + 2 < close) {
          value += static_cast<char>(std::stoi(line.substr(i + 1, 2), nullptr, 16));
          i += 2;
        } else {
          value += c;
        }
      } else {
        value += line[i];
      }
    }
    out.push_back(value);
  }
  return out;
}

void schema_names(const nlohmann::json& j, std::set<std::string>& keys, std::set<std::string>& values) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      if (k == "properties" && v.is_object())
        for (const auto& [name, ignored] : v.items()) keys.insert(name);
      if (k == "enum" && v.is_array())
        for (const auto& e : v)
          if (e.is_string()) values.insert(e.get<std::string>());
      if (k == "const" && v.is_string()) values.insert(v.get<std::string>());
      schema_names(v, keys, values);
    }
  } else if (j.is_array()) {
    for (const auto& e : j) schema_names(e, keys, values);
  }
}

}  // namespace

TEST_CASE("every compile regression input is rejected with a diagnostic or compiles for every target") {
  auto inputs = files_in(source_dir() + "/tests/fuzz/regressions/compile");
  REQUIRE(!inputs.empty());
  for (const auto& path : inputs) {
    INFO(path);
    std::string bytes = read_text(path);
    fuzz::Outcome r = fuzz::compile_one(bytes_of(bytes), bytes.size());
    CHECK(r.finding == "");
  }
}

TEST_CASE("every eval regression input stays within the tolerance policy") {
  auto inputs = files_in(source_dir() + "/tests/fuzz/regressions/eval");
  REQUIRE(!inputs.empty());
  for (const auto& path : inputs) {
    INFO(path);
    std::string bytes = read_text(path);
    fuzz::Outcome r = fuzz::eval_one(bytes_of(bytes), bytes.size());
    CHECK(r.finding == "");
  }
}

TEST_CASE("the seed corpus is accepted by both fuzz entries") {
  auto seeds = seed_corpus();
  REQUIRE(seeds.size() >= 10);
  for (const auto& path : seeds) {
    INFO(path);
    std::string bytes = read_text(path);
    fuzz::Outcome c = fuzz::compile_one(bytes_of(bytes), bytes.size());
    CHECK(c.finding == "");
    CHECK(c.verdict == fuzz::Verdict::Accepted);
    fuzz::Outcome e = fuzz::eval_one(bytes_of(bytes), bytes.size());
    CHECK(e.finding == "");
    CHECK(e.verdict == fuzz::Verdict::Accepted);
  }
}

TEST_CASE("the compile entry takes broken scenes as user errors") {
  const std::vector<std::string> broken = {
      "", "{", "[]", "{\"version\": 1}", "{\"version\": 1, \"root\": {\"op\": \"sphear\", \"radius\": 1}}",
      "{\"version\": 1, \"root\": {\"op\": \"sphere\", \"radius\": -1}}", "{\"version\": 1, \"root\": {\"op\": \"sphere\", \"radius\": 1e400}}",
      std::string("{\"version\": 1, \"root\": {\"op\": \"sph\xff\xfe\"}}"), std::string(600, '[') + std::string(600, ']')};
  for (const auto& text : broken) {
    INFO(text.substr(0, 80));
    fuzz::Outcome r = fuzz::compile_one(bytes_of(text), text.size());
    CHECK(r.finding == "");
    CHECK(r.verdict == fuzz::Verdict::Rejected);
  }
}

TEST_CASE("eval entry recipes are valid random scenes") {
  // A recipe (an input that is not JSON) seeds random_scene: every one must be a valid scene that
  // the evaluator holds within the policy.
  for (std::uint8_t seed = 1; seed <= 12; ++seed) {
    std::vector<std::uint8_t> recipe = {seed, 0, 0, 0, 0, 0, 0, 0, static_cast<std::uint8_t>(seed % 5), 2, 64, 64, 40, 0, 0};
    INFO("recipe seed " << int(seed));
    fuzz::Outcome r = fuzz::eval_one(recipe.data(), recipe.size());
    CHECK(r.finding == "");
    CHECK(r.verdict == fuzz::Verdict::Accepted);
    CHECK(fuzz::eval_scene_text(recipe.data(), recipe.size()).find("\"root\"") != std::string::npos);
  }
}

TEST_CASE("the fuzz dictionary names every op field and schema key") {
  std::vector<std::string> entries = dictionary_entries(read_text(source_dir() + "/tests/fuzz/scene.dict"));
  REQUIRE(entries.size() > 50);
  auto has = [&](const std::string& needle) {
    return std::any_of(entries.begin(), entries.end(), [&](const std::string& e) { return e.find(needle) != std::string::npos; });
  };
  std::set<std::string> keys, values;
  schema_names(scene_json_schema(), keys, values);
  keys.erase("$schema");
  for (const NodeKind& k : catalogue()) {
    values.insert(k.op);
    for (const FieldSpec& f : k.fields) {
      keys.insert(f.name);
      for (const auto& c : f.choices) values.insert(c);
    }
  }
  for (const auto& kernel : kernel_names()) values.insert(kernel);
  REQUIRE(keys.size() > 30);
  REQUIRE(values.size() > static_cast<std::size_t>(kKindCount));
  std::string missing;
  for (const auto& k : keys)
    if (!has("\"" + k + "\":")) missing += "\"\\\"" + k + "\\\":\"\n";
  for (const auto& v : values)
    if (!has("\"" + v + "\"")) missing += "\"\\\"" + v + "\\\"\"\n";
  INFO("add these lines to tests/fuzz/scene.dict:\n" << missing);
  CHECK(missing.empty());
}
