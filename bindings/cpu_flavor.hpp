// Which engine flavours this CPU runs: used by the baseline module riada._cpu (import
// time) and by the configure step of a source install (cmake/best_flavor.cpp), so that
// the flavour a local build compiles is the one riada/_core.py will load.
#pragma once

#include <string>

namespace riada::cpu {

// x86-64-v3 (the avx2 flavour): AVX, AVX2, BMI1, BMI2, F16C, FMA, LZCNT, MOVBE, XSAVE;
// x86-64-v4 (avx512): v3 + AVX512F, BW, CD, DQ, VL. libgcc's checks include the OS's
// saving of the vector registers (XCR0), not only CPUID.
inline bool runs(const std::string& flavor) {
  if (flavor == "generic" || flavor == "native") return true;  // native: built on this machine's kind
#if (defined(__x86_64__) || defined(_M_X64)) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  const bool v3 = __builtin_cpu_supports("avx") && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("bmi") &&
                  __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("f16c") && __builtin_cpu_supports("fma");
  if (flavor == "avx2") return v3;
  if (flavor == "avx512")
    return v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512vl");
#endif
  return false;
}

}  // namespace riada::cpu
