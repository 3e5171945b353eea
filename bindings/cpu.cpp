// nanobind module riada._cpu: which engine flavours this CPU can run (runtime
// dispatch). Compiled for the baseline of the architecture, so that it loads on any
// CPU; riada/_core.py asks it before it loads riada._core_<flavour>.
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>

#include "cpu_flavor.hpp"

namespace nb = nanobind;

NB_MODULE(_cpu, m) {
  m.doc() = "riada: which engine flavours (riada._core_<flavour>) this CPU runs";
  m.def("runs", &riada::cpu::runs, nb::arg("flavor"),
        "True if this CPU has every instruction set the flavour was compiled for");
}
