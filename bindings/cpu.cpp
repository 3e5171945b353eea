// nanobind module riada._cpu: which engine flavours this CPU can run (runtime
// dispatch, issue 20). Compiled for the baseline of the architecture, so that it loads
// on any CPU; riada/_core.py asks it before it loads riada._core_<flavour>.
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>

#include <string>

namespace nb = nanobind;

namespace {

// x86-64-v3 (the avx2 flavour): AVX, AVX2, BMI1, BMI2, F16C, FMA, LZCNT, MOVBE, XSAVE;
// x86-64-v4 (avx512): v3 + AVX512F, BW, CD, DQ, VL. libgcc's checks include the OS's
// saving of the vector registers (XCR0), not only CPUID.
bool runs(const std::string& flavor) {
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

}  // namespace

NB_MODULE(_cpu, m) {
  m.doc() = "riada: which engine flavours (riada._core_<flavour>) this CPU runs";
  m.def("runs", &runs, nb::arg("flavor"), "True if this CPU has every instruction set the flavour was compiled for");
}
