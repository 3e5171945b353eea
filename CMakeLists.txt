cmake_minimum_required(VERSION 3.18...3.31)
project(riada LANGUAGES CXX VERSION 0.1.0)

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

# Header-only physics + the backend-agnostic solver
add_library(riada_engine STATIC cpp/src/solver.cpp)
target_include_directories(riada_engine PUBLIC cpp/include)
set_target_properties(riada_engine PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(RIADA_DOUBLE)
  target_compile_definitions(riada_engine PUBLIC RIADA_DOUBLE)
endif()
if(OpenMP_CXX_FOUND)
  target_link_libraries(riada_engine PUBLIC OpenMP::OpenMP_CXX)
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # -fno-math-errno: sqrt vectorizes (nothing reads errno); hidden visibility: the
  # engine's inline functions are not interposable, so the compiler inlines them
  target_compile_options(riada_engine PRIVATE -Wall -Wextra -fno-math-errno -fno-semantic-interposition)
  set_target_properties(riada_engine PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(RIADA_NATIVE)
    target_compile_options(riada_engine PUBLIC -march=native)
  endif()
endif()

# What the engine was compiled for, recorded in every run.json: the sums of a pair loop
# are vectorised per target, so the same case can round differently on another CPU, and a
# chaotic result such as an impact count can change (docs/theory/ucorr.md, session 9).
set(RIADA_TARGET "default")
if(RIADA_NATIVE)
  set(RIADA_TARGET "native")
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -march=native -Q --help=target
                    OUTPUT_VARIABLE _riada_target_help ERROR_QUIET RESULT_VARIABLE _riada_rc)
    if(_riada_rc EQUAL 0 AND _riada_target_help MATCHES "-march=[ \t]+([A-Za-z0-9_.-]+)")
      set(RIADA_TARGET "${CMAKE_MATCH_1}")
    endif()
  endif()
endif()
message(STATUS "riada: engine compiled for ${RIADA_TARGET} (${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION})")

# The CUDA backend: the solver instantiated by nvcc, plus the device queries. Its
# header (backend/cuda/cuda.hpp) is plain C++ over the runtime API, so the bindings,
# compiled by the host compiler, call it; the runtime is linked statically and finds
# the driver only when a device is used, so the module loads on a machine without one.
set(RIADA_HAVE_CUDA OFF)
string(TOUPPER "${RIADA_CUDA}" _riada_cuda)
if(NOT _riada_cuda STREQUAL "OFF")
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    set(RIADA_HAVE_CUDA ON)
  elseif(_riada_cuda STREQUAL "ON")
    message(FATAL_ERROR "RIADA_CUDA=ON but no CUDA compiler was found (set CMAKE_CUDA_COMPILER or put nvcc on PATH)")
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
  message(STATUS "riada: CUDA backend for architectures ${CMAKE_CUDA_ARCHITECTURES} (${CMAKE_CUDA_COMPILER_VERSION})")
else()
  message(STATUS "riada: no CUDA backend (RIADA_CUDA=${RIADA_CUDA})")
endif()

# Python extension riada._core (only when built for Python, e.g. by pip)
if(SKBUILD OR RIADA_PYTHON)
  find_package(Python 3.11 COMPONENTS Interpreter Development.Module REQUIRED)
  execute_process(
    COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
    OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
  find_package(nanobind CONFIG REQUIRED)
  nanobind_add_module(_core NB_STATIC bindings/module.cpp)
  target_link_libraries(_core PRIVATE riada_engine)
  if(RIADA_HAVE_CUDA)
    target_link_libraries(_core PRIVATE riada_cuda)
    target_compile_definitions(_core PRIVATE RIADA_CUDA_ARCHS="${CMAKE_CUDA_ARCHITECTURES}")
  endif()
  target_compile_definitions(_core PRIVATE RIADA_VERSION="${PROJECT_VERSION}" RIADA_TARGET="${RIADA_TARGET}"
                             RIADA_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
  install(TARGETS _core LIBRARY DESTINATION riada)
endif()
