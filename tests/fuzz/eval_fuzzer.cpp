// libFuzzer target: the float interpreter against the double reference (fuzz_entries.h, eval_one).
// A comparison outside the tolerance policy, a NaN from a finite point, or an exception aborts, so
// libFuzzer keeps the input; a crash or sanitizer report is a finding by itself.
#include <cstdio>
#include <cstdlib>

#include "fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  sdfc::fuzz::Outcome r = sdfc::fuzz::eval_one(data, size);
  if (!r.ok()) {
    std::fprintf(stderr, "sdfc eval fuzzer finding: %s\nscene:\n%s\n", r.finding.c_str(),
                 sdfc::fuzz::eval_scene_text(data, size).c_str());
    std::abort();
  }
  return 0;
}
