#pragma once
// SHA-256's compression function over whole 64-byte blocks (FIPS 180-4, 6.2.2), in two variants:
// portable C++ and the x86 SHA extensions (SHA-NI: sha256rnds2, sha256msg1/msg2; Intel, "Intel
// SHA Extensions", 2013, the structure of its reference code). Both give the same state; the
// extensions are used when the CPU has them (decided once per process), and
// tests/engine/core/sha256_blocks_test.cpp runs both on the same inputs.
#include <cstddef>
#include <cstdint>

namespace mcb::sha256 {

void CompressScalar(std::uint32_t state[8], const unsigned char* blocks, std::size_t count);
// Precondition: HaveShaNi().
void CompressShaNi(std::uint32_t state[8], const unsigned char* blocks, std::size_t count);
bool HaveShaNi();
// CompressShaNi when the CPU has the extensions, else CompressScalar.
void Compress(std::uint32_t state[8], const unsigned char* blocks, std::size_t count);

}  // namespace mcb::sha256
