#pragma once
// The widest vector unit this CPU has, for the hand-vectorised kernels: the project builds
// for baseline x86-64, so each kernel carries AVX-512, AVX2+FMA and SSE2 variants and
// picks one at run time.

namespace mv::internal {

enum class VectorUnit { avx512, avx2, sse2 };

/// Detected once; the same for every call.
VectorUnit vector_unit();

/// "avx512", "avx2" or "sse2": for benchmark reports.
const char* to_string(VectorUnit unit);

}  // namespace mv::internal
