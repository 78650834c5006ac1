#pragma once
// The libFuzzer entry point every harness in tests/fuzz/ defines. A harness feeds the bytes to
// one reader of untrusted input; bad input must come back as an InputError (or an HTTP 4xx),
// never a crash, a hang, an uncaught exception or a sanitizer report. The same function runs
// under libFuzzer (fuzz_<name>, -DMCB_FUZZ=ON with clang) and in the normal build's replay
// (mcb_fuzz_replay_<name>, ctest fuzz_regressions_<name>).
#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace mcb::fuzz {

inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Stops the process as a finding: a harness calls it when a reader broke its contract
// without crashing (e.g. an error without a message, HTTP 500 for a request).
[[noreturn]] inline void Finding() { __builtin_trap(); }

}  // namespace mcb::fuzz
