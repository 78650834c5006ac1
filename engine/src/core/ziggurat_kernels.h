#pragma once
// The ziggurat's multiversioned kernel (simd_dispatch.h): a baseline, an AVX2 and an AVX-512
// variant that give bit-identical results, declared here so that the tests can run every one.
#include <cstddef>
#include <cstdint>

#include "core/simd_dispatch.h"

namespace mcb::simd {

// FillStandardNormal (mcb/core/ziggurat.h), fast path: out[k] = u x[i] of the candidate in the
// k-th 32-bit half of words[] (low half first; (n + 1) / 2 words), its ziggurat value when it
// lies in its block's rectangle. The indices of those that do not go to rejected[] (room for n),
// in increasing order; returns how many.
std::size_t ZigguratCandidatesBaseline(const std::uint64_t* words, std::size_t n, double* out,
                                       std::uint32_t* rejected);
std::size_t ZigguratCandidatesAvx2(const std::uint64_t* words, std::size_t n, double* out,
                                   std::uint32_t* rejected);
std::size_t ZigguratCandidatesAvx512(const std::uint64_t* words, std::size_t n, double* out,
                                     std::uint32_t* rejected);

}  // namespace mcb::simd
