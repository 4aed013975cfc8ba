#include "engine/manifold/internal/vector_unit.hpp"

namespace mv::internal {

VectorUnit vector_unit() {
  static const VectorUnit unit = [] {
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) return VectorUnit::avx512;
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return VectorUnit::avx2;
    return VectorUnit::sse2;
  }();
  return unit;
}

const char* to_string(VectorUnit unit) {
  switch (unit) {
    case VectorUnit::avx512:
      return "avx512";
    case VectorUnit::avx2:
      return "avx2";
    case VectorUnit::sse2:
      return "sse2";
  }
  return "sse2";
}

}  // namespace mv::internal
