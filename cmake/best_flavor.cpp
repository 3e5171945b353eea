// Prints the best engine flavour this CPU runs (CMakeLists.txt, a local build): the
// same checks riada._cpu makes at import, so the flavour built is the one loaded.
#include <cstdio>

#include "../bindings/cpu_flavor.hpp"

int main() {
  for (const char* f : {"avx512", "avx2"})
    if (riada::cpu::runs(f)) {
      std::puts(f);
      return 0;
    }
  std::puts("generic");
  return 0;
}
