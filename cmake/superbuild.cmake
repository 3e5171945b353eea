# The build a Python install runs (scikit-build-core, SKBUILD): the riada project itself
# is built as an inner CMake project in <build-dir>/engine, and its install is this
# project's install.
#
# Why not build it here directly: scikit-build-core clears its CMake folder (cache and
# CMakeFiles/, where every object file lives) whenever pip's isolated build environment
# is a new one, which is every `pip install`; the inner folder is not cleared, and it
# sees nanobind at a copy whose path does not move. So a second install of the same
# source compiles nothing, and one after a change to the C++ compiles what changed.
include(ExternalProject)

find_package(Python 3.11 COMPONENTS Interpreter Development.Module REQUIRED)
execute_process(
  COMMAND "${Python_EXECUTABLE}" -c "import nanobind, os; print(os.path.dirname(nanobind.__file__)); print(nanobind.__version__)"
  OUTPUT_VARIABLE _nb OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _nb_rc)
if(NOT _nb_rc EQUAL 0)
  message(FATAL_ERROR "riada: nanobind is not importable by ${Python_EXECUTABLE}")
endif()
string(REPLACE "\n" ";" _nb "${_nb}")
list(GET _nb 0 _nb_src)
list(GET _nb 1 _nb_version)
set(_nb_copy "${CMAKE_BINARY_DIR}/nanobind-${_nb_version}")
if(NOT EXISTS "${_nb_copy}/nanobind/cmake/nanobind-config.cmake")
  file(COPY "${_nb_src}" DESTINATION "${_nb_copy}")  # keeps the files' times
endif()

# what the inner project is configured with: the options of pyproject.toml, the build
# type and the tools this environment found ("|" separates list items, e.g. flavours)
set(_cache_args "-DRIADA_PYTHON:BOOL=ON" "-DPython_EXECUTABLE:FILEPATH=${Python_EXECUTABLE}"
                "-Dnanobind_DIR:PATH=${_nb_copy}/nanobind/cmake")
foreach(_v RIADA_DOUBLE RIADA_NATIVE RIADA_FLAVORS RIADA_PORTABLE RIADA_CUDA RIADA_CUDA_ARCH CMAKE_BUILD_TYPE
           CMAKE_CXX_COMPILER CMAKE_CUDA_COMPILER CMAKE_CUDA_ARCHITECTURES CMAKE_MAKE_PROGRAM)
  if(DEFINED ${_v})
    string(REPLACE ";" "|" _value "${${_v}}")
    list(APPEND _cache_args "-D${_v}:STRING=${_value}")
  endif()
endforeach()

set(RIADA_ENGINE_DIR "${CMAKE_BINARY_DIR}/engine")
ExternalProject_Add(riada_engine_build
  SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}"
  BINARY_DIR "${RIADA_ENGINE_DIR}"
  PREFIX "${CMAKE_BINARY_DIR}/engine-prefix"
  LIST_SEPARATOR |
  CMAKE_CACHE_ARGS ${_cache_args}
  BUILD_ALWAYS ON
  INSTALL_COMMAND ""
  USES_TERMINAL_CONFIGURE ON
  USES_TERMINAL_BUILD ON)

install(CODE "
  execute_process(COMMAND \"${CMAKE_COMMAND}\" --install \"${RIADA_ENGINE_DIR}\" --prefix \"\${CMAKE_INSTALL_PREFIX}\"
                  RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR \"riada: installing the engine from ${RIADA_ENGINE_DIR} failed\")
  endif()")
