#pragma once
// Shared by the libFuzzer harnesses (docs/reliability.md): each calls one reader's in-memory entry point on the
// fuzzer's bytes. A reader may refuse the input with InputError, which is its contract; anything else escaping
// (another exception, a crash, a sanitizer report, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "tables/input_error.hpp"

namespace facetray::fuzz {

inline std::string bytes_of(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs f; InputError is a clean refusal and is swallowed.
template <class F>
int refusal_ok(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace facetray::fuzz
