#pragma once
// The generated city of scripts/gen-city.py, built in memory for `sdfc bench` (no Python needed):
// a floor plane and `count` varied primitives on a jittered grid in one top-level union, with the
// script's render block. Byte for byte the script's output for the same count and seed
// (tests/bench_test.cpp holds the two to that); examples/city.json is count 1000, seed 1.
#include <cstdint>
#include <string>

namespace sdfc::bench {

constexpr int kCityMaxCount = 20000;

// The scene's JSON text. Throws std::invalid_argument for a count outside 1 to kCityMaxCount.
std::string city_scene_json(int count, std::uint64_t seed = 1);

}  // namespace sdfc::bench
