cmake_minimum_required(VERSION 3.18...3.31)
project(riada LANGUAGES CXX VERSION 0.1.0)

# pip install: this file is built again as an inner project that survives between
# installs (cmake/superbuild.cmake); everything below is that inner project, and what a
# plain CMake build (CMakePresets.json) runs
if(SKBUILD)
  include(cmake/superbuild.cmake)
  return()
endif()

option(RIADA_DOUBLE "Build the engine in double precision (Real = double)" OFF)
option(RIADA_NATIVE "Tune for this machine's CPU (-march=native)" OFF)
# The CUDA backend (issue 19): AUTO builds it where a CUDA compiler is found, ON
# requires one, OFF leaves it out (a CPU-only build works everywhere).
set(RIADA_CUDA "AUTO" CACHE STRING "Build the CUDA backend: AUTO, ON or OFF")
# The GPU architectures it is compiled for (CMAKE_CUDA_ARCHITECTURES): empty = the GPU
# of this machine if nvidia-smi sees one, else 90 (H100); e.g. "80;90" or "all-major".
set(RIADA_CUDA_ARCH "" CACHE STRING "CUDA architectures of the CUDA backend")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

find_package(OpenMP COMPONENTS CXX)

# The engine (header-only physics + the backend-agnostic solver) is built once per CPU
# flavour, each into its own Python extension riada._core_<flavour>; riada/_core.py
# loads the best one the CPU runs (runtime dispatch):
#   RIADA_NATIVE=ON     one flavour, "native" (-march=native): the fastest on this machine
#   RIADA_PORTABLE=ON   x86-64 with GCC or Clang: "generic" (baseline x86-64), "avx2"
#                       (-march=x86-64-v3: AVX2, FMA) and "avx512" (-march=x86-64-v4), so
#                       that one build (a wheel) runs the fast paths wherever they exist
#   RIADA_PORTABLE=OFF  a source install: the flavour this CPU runs best, plus "generic"
#                       (the fallback, and what RIADA_ISA=generic tests)
#   elsewhere           "generic" only
# RIADA_PORTABLE=AUTO (the default) is ON where the build cannot run what it builds
# (cross-compiling) and OFF otherwise; the build backend (build_support/riada_build.py)
# sets it ON for a wheel meant to travel (pip wheel, python -m build, cibuildwheel).
# RIADA_FLAVORS overrides the list (e.g. "generic;avx2").
set(RIADA_FLAVORS "" CACHE STRING "CPU flavours of the engine (native, generic, avx2, avx512)")
set(RIADA_PORTABLE "AUTO" CACHE STRING "Build every CPU flavour (ON), this CPU's and generic (OFF), or AUTO")
string(TOUPPER "${RIADA_PORTABLE}" _riada_portable)
if(_riada_portable STREQUAL "AUTO")
  set(_riada_portable OFF)
  if(CMAKE_CROSSCOMPILING)
    set(_riada_portable ON)
  endif()
endif()
set(RIADA_BUILD_KIND "custom")
if(NOT RIADA_FLAVORS)
  if(RIADA_NATIVE)
    set(RIADA_FLAVORS native)
    set(RIADA_BUILD_KIND "native")
  elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    if(_riada_portable)
      set(RIADA_FLAVORS generic avx2 avx512)
      set(RIADA_BUILD_KIND "portable")
    else()
      try_run(_riada_run _riada_compiled ${CMAKE_BINARY_DIR}/best_flavor
              SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cmake/best_flavor.cpp
              CXX_STANDARD 20 RUN_OUTPUT_VARIABLE _riada_best)
      string(STRIP "${_riada_best}" _riada_best)
      if(_riada_compiled AND _riada_run EQUAL 0 AND _riada_best MATCHES "^(avx512|avx2|generic)$")
        set(RIADA_FLAVORS ${_riada_best})
        if(NOT _riada_best STREQUAL "generic")
          list(PREPEND RIADA_FLAVORS generic)
        endif()
        set(RIADA_BUILD_KIND "local")
      else()
        message(WARNING "riada: could not tell which CPU flavour this machine runs; building all of them")
        set(RIADA_FLAVORS generic avx2 avx512)
        set(RIADA_BUILD_KIND "portable")
      endif()
    endif()
  else()
    set(RIADA_FLAVORS generic)
    set(RIADA_BUILD_KIND "generic")
  endif()
endif()
message(STATUS "riada: ${RIADA_BUILD_KIND} build, engine flavours ${RIADA_FLAVORS}")

# What a flavour was compiled for, recorded in every run.json: the sums of a pair loop
# are vectorised per target, so the same case can round differently on another CPU, and a
# chaotic result such as an impact count can change (docs/theory/ucorr.md, session 9).
# "default" is the baseline x86-64 of generic; native names the CPU GCC tuned for.
function(riada_flavor_target flavor out)
  set(t "default")
  if(flavor STREQUAL "avx2")
    set(t "x86-64-v3")
  elseif(flavor STREQUAL "avx512")
    set(t "x86-64-v4")
  elseif(flavor STREQUAL "native")
    set(t "native")
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -march=native -Q --help=target
                      OUTPUT_VARIABLE help ERROR_QUIET RESULT_VARIABLE rc)
      if(rc EQUAL 0 AND help MATCHES "-march=[ \t]+([A-Za-z0-9_.-]+)")
        set(t "${CMAKE_MATCH_1}")
        # A compiler older than the CPU names the newest -march it knows but enables what
        # the CPU has: GCC 12 on AMD Zen 5 says "znver3" with AVX-512 on. Such a build
        # rounds as AVX-512 does, not as znver3 does, so its target says so.
        execute_process(COMMAND ${CMAKE_CXX_COMPILER} -march=${t} -Q --help=target
                        OUTPUT_VARIABLE named ERROR_QUIET RESULT_VARIABLE rc2)
        if(rc2 EQUAL 0 AND help MATCHES "-mavx512f[ \t]+\\[enabled\\]"
           AND NOT named MATCHES "-mavx512f[ \t]+\\[enabled\\]")
          set(t "${t}+avx512")
        endif()
      endif()
    endif()
  endif()
  set(${out} "${t}" PARENT_SCOPE)
endfunction()

foreach(_flavor ${RIADA_FLAVORS})
  set(_eng riada_engine_${_flavor})
  add_library(${_eng} STATIC cpp/src/solver.cpp)
  target_include_directories(${_eng} PUBLIC cpp/include)
  set_target_properties(${_eng} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(RIADA_DOUBLE)
    target_compile_definitions(${_eng} PUBLIC RIADA_DOUBLE)
  endif()
  if(OpenMP_CXX_FOUND)
    target_link_libraries(${_eng} PUBLIC OpenMP::OpenMP_CXX)
  endif()
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    # -fno-math-errno: sqrt vectorizes (nothing reads errno); -fno-trapping-math: the
    # pair loop's divisions under a condition (Pi_ab only where v_ab . r_ab < 0) may be
    # computed in every lane and selected, which is how it vectorizes without AVX-512's
    # masks (nothing unmasks FP traps; the values are those of IEEE non-stop arithmetic
    # either way); hidden visibility: the engine's inline functions are not
    # interposable, so the compiler inlines them
    target_compile_options(${_eng} PRIVATE -Wall -Wextra -fno-math-errno -fno-trapping-math
                                           -fno-semantic-interposition)
    set_target_properties(${_eng} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
    if(_flavor STREQUAL "native")
      target_compile_options(${_eng} PUBLIC -march=native)
    elseif(_flavor STREQUAL "avx2")
      target_compile_options(${_eng} PUBLIC -march=x86-64-v3)
    elseif(_flavor STREQUAL "avx512")
      target_compile_options(${_eng} PUBLIC -march=x86-64-v4)
    endif()
  endif()
  riada_flavor_target(${_flavor} _t)
  set(RIADA_TARGET_${_flavor} "${_t}")
  message(STATUS "riada: engine flavour ${_flavor} compiled for ${_t} (${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION})")
endforeach()

# The CUDA backend: the solver instantiated by nvcc, plus the device queries. Its
# header (backend/cuda/cuda.hpp) is plain C++ over the runtime API, so the bindings,
# compiled by the host compiler, call it; the runtime is linked statically and finds
# the driver only when a device is used, so the module loads on a machine without one.
# RIADA_CUDA=AUTO builds it where nvcc is found: in a portable build always, otherwise
# where this machine also shows an NVIDIA GPU or driver (nothing else runs it); ON requires
# it, OFF leaves it out. RIADA_CUDA_STATUS says which, for `riada info`.
set(RIADA_HAVE_CUDA OFF)
string(TOUPPER "${RIADA_CUDA}" _riada_cuda)
set(RIADA_CUDA_STATUS "RIADA_CUDA=OFF")
if(NOT _riada_cuda STREQUAL "OFF")
  set(_riada_gpu_seen OFF)
  find_program(_riada_smi nvidia-smi)
  find_library(_riada_libcuda NAMES cuda PATHS /usr/lib/wsl/lib)
  if(_riada_smi OR EXISTS /proc/driver/nvidia/version OR EXISTS /dev/nvidia0
     OR (_riada_libcuda AND NOT _riada_libcuda MATCHES "stubs"))
    set(_riada_gpu_seen ON)
  endif()
  if(_riada_cuda STREQUAL "ON" OR RIADA_BUILD_KIND STREQUAL "portable" OR _riada_gpu_seen)
    include(CheckLanguage)
    check_language(CUDA)  # runs nvcc on a test file: only where the backend would be built
    if(CMAKE_CUDA_COMPILER)
      set(RIADA_HAVE_CUDA ON)
      set(RIADA_CUDA_STATUS "built")
    elseif(_riada_cuda STREQUAL "ON")
      message(FATAL_ERROR "RIADA_CUDA=ON but no CUDA compiler was found (set CMAKE_CUDA_COMPILER or put nvcc on PATH)")
    else()
      set(RIADA_CUDA_STATUS "no CUDA compiler (nvcc) was found at build time")
    endif()
  else()
    find_program(_riada_nvcc nvcc)
    set(RIADA_CUDA_STATUS "no NVIDIA GPU or driver on the build machine, so nothing here could run it")
    if(NOT _riada_nvcc)
      set(RIADA_CUDA_STATUS "no CUDA compiler (nvcc) and no NVIDIA GPU or driver on the build machine")
    endif()
  endif()
endif()
if(RIADA_HAVE_CUDA)
  if(RIADA_CUDA_ARCH)
    set(CMAKE_CUDA_ARCHITECTURES "${RIADA_CUDA_ARCH}")
  elseif(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
    execute_process(COMMAND nvidia-smi --query-gpu=compute_cap --format=csv,noheader
                    OUTPUT_VARIABLE _riada_cc ERROR_QUIET RESULT_VARIABLE _riada_smi)
    if(_riada_smi EQUAL 0 AND _riada_cc MATCHES "^([0-9]+)\\.([0-9]+)")
      set(CMAKE_CUDA_ARCHITECTURES "${CMAKE_MATCH_1}${CMAKE_MATCH_2}")
    else()
      set(CMAKE_CUDA_ARCHITECTURES 90)
    endif()
  endif()
  enable_language(CUDA)
  find_package(CUDAToolkit REQUIRED)
  set(CMAKE_CUDA_STANDARD 20)
  set(CMAKE_CUDA_STANDARD_REQUIRED ON)
  # solver_cuda.cu as six translation units (3 definition files x 2 dimensions) that
  # nvcc compiles in parallel; together they instantiate every variant once
  set(_riada_cuda_parts)
  foreach(_part 1 2 3)
    foreach(_dim 2 3)
      add_library(riada_cuda_p${_part}d${_dim} OBJECT cpp/src/cuda/solver_cuda.cu)
      target_compile_definitions(riada_cuda_p${_part}d${_dim} PRIVATE RIADA_SOLVER_PART=${_part} RIADA_CUDA_DIM=${_dim})
      list(APPEND _riada_cuda_parts riada_cuda_p${_part}d${_dim})
    endforeach()
  endforeach()
  add_library(riada_cuda STATIC cpp/src/cuda/devices.cpp)
  foreach(_t riada_cuda ${_riada_cuda_parts})
    target_include_directories(${_t} PUBLIC cpp/include)
    target_compile_definitions(${_t} PUBLIC RIADA_HAVE_CUDA)
    if(RIADA_DOUBLE)
      target_compile_definitions(${_t} PUBLIC RIADA_DOUBLE)
    endif()
    target_compile_options(${_t} PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--extended-lambda --expt-relaxed-constexpr>)
    target_link_libraries(${_t} PUBLIC CUDA::cudart_static)
    set_target_properties(${_t} PROPERTIES POSITION_INDEPENDENT_CODE ON CUDA_SEPARABLE_COMPILATION OFF)
  endforeach()
  foreach(_t ${_riada_cuda_parts})
    target_sources(riada_cuda PRIVATE $<TARGET_OBJECTS:${_t}>)
  endforeach()
  # the device check (benchmarks/gpu_check.sh), built on demand from these objects:
  # cmake --build <build dir> --target riada_cuda_check
  if(OpenMP_CXX_FOUND)
    add_executable(riada_cuda_check EXCLUDE_FROM_ALL cpp/tests/cuda_check.cu)
    target_link_libraries(riada_cuda_check PRIVATE riada_cuda OpenMP::OpenMP_CXX)
    target_compile_options(riada_cuda_check PRIVATE --extended-lambda --expt-relaxed-constexpr -Xcompiler=-fopenmp)
  endif()
  message(STATUS "riada: CUDA backend for architectures ${CMAKE_CUDA_ARCHITECTURES} (${CMAKE_CUDA_COMPILER_VERSION})")
else()
  message(STATUS "riada: no CUDA backend: ${RIADA_CUDA_STATUS}")
endif()

# Python extension riada._core (only when built for Python, e.g. by pip)
if(RIADA_PYTHON)
  find_package(Python 3.11 COMPONENTS Interpreter Development.Module REQUIRED)
  if(NOT nanobind_DIR)
    execute_process(
      COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
      OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
  endif()
  find_package(nanobind CONFIG REQUIRED)
  # which CPU features this CPU has (riada/_core.py asks before loading a flavour):
  # baseline code only, so that it loads on any x86-64
  nanobind_add_module(_cpu NB_STATIC NB_DOMAIN riada_cpu bindings/cpu.cpp)
  install(TARGETS _cpu LIBRARY DESTINATION riada)
  foreach(_flavor ${RIADA_FLAVORS})
    set(_mod _core_${_flavor})
    # each flavour in a nanobind domain of its own: two may be loaded in one process
    nanobind_add_module(${_mod} NB_STATIC NB_DOMAIN riada_${_flavor} bindings/module.cpp)
    target_link_libraries(${_mod} PRIVATE riada_engine_${_flavor})
    if(RIADA_HAVE_CUDA)
      target_link_libraries(${_mod} PRIVATE riada_cuda)
      target_compile_definitions(${_mod} PRIVATE RIADA_CUDA_ARCHS="${CMAKE_CUDA_ARCHITECTURES}")
    endif()
    target_compile_definitions(${_mod} PRIVATE RIADA_MODULE=${_mod} RIADA_FLAVOR="${_flavor}"
                               RIADA_VERSION="${PROJECT_VERSION}" RIADA_TARGET="${RIADA_TARGET_${_flavor}}"
                               RIADA_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
                               RIADA_BUILD_KIND="${RIADA_BUILD_KIND}" RIADA_CUDA_STATUS="${RIADA_CUDA_STATUS}")
    install(TARGETS ${_mod} LIBRARY DESTINATION riada)
  endforeach()
endif()
