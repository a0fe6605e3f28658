// libFuzzer target: the compiler pipeline (fuzz_entries.h, compile_one). Any input the compiler
// mishandles aborts, so libFuzzer keeps it; a crash or sanitizer report is a finding by itself.
#include <cstdio>
#include <cstdlib>

#include "fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  sdfc::fuzz::Outcome r = sdfc::fuzz::compile_one(data, size);
  if (!r.ok()) {
    std::fprintf(stderr, "sdfc compile fuzzer finding: %s\n", r.finding.c_str());
    std::abort();
  }
  return 0;
}
