#pragma once
// SIMD instruction sets the stereo kernels are built for, and which of them this CPU runs.
// Every level computes bit-identical results; `best` picks the widest one the CPU supports.
namespace videt {

enum class SimdLevel { scalar, sse2, avx2, avx512, best };

bool simd_supported(SimdLevel level);     // scalar and best: always true
SimdLevel resolve_simd(SimdLevel level);  // best -> the widest supported level
const char* simd_name(SimdLevel level);   // "scalar", "sse2", "avx2", "avx512", "best"
// Parses a name as simd_name() writes it; returns false for anything else.
bool parse_simd(const char* name, SimdLevel& level);

}  // namespace videt
