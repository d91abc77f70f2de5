cmake_minimum_required(VERSION 3.25)
project(pendular VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "DEM engine for wet granular matter in the pendular regime")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The browser explorer (`cmake --workflow --preset wasm`, docs/web.md): emscripten builds the
# collision engine alone into a static site; nothing below (the many-particle engine, GSL,
# SUNDIALS, MPI, the tests) is part of it.
if(EMSCRIPTEN)
  add_subdirectory(web)
  return()
endif()

option(PENDULAR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PENDULAR_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(PENDULAR_WERROR "Treat warnings as errors" ON)
option(PENDULAR_BUILD_FUZZERS "Build the libFuzzer targets (clang)" OFF)
# MPI (Debian libopenmpi-dev): several processes share a sweep's, a study's or a fit's work.
# AUTO builds with it where it is found; ON requires it; OFF builds the one-process program.
# With MPI comes Zoltan (below).
set(PENDULAR_MPI AUTO CACHE STRING "Build with MPI: AUTO, ON or OFF")
set_property(CACHE PENDULAR_MPI PROPERTY STRINGS AUTO ON OFF)
# The Python module `pendular` (python/, Debian pybind11-dev and python3-dev): AUTO builds it
# where pybind11 is found, ON requires it, OFF leaves it out.
set(PENDULAR_PYTHON AUTO CACHE STRING "Build the Python module: AUTO, ON or OFF")
set_property(CACHE PENDULAR_PYTHON PROPERTY STRINGS AUTO ON OFF)

# All dependencies are Debian packages (scripts/install-deps.sh).
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
# xxHash (libxxhash-dev) ships no CMake package, only pkg-config's.
find_package(PkgConfig REQUIRED)
pkg_check_modules(xxhash REQUIRED IMPORTED_TARGET libxxhash)
if(PENDULAR_MPI STREQUAL "ON")
  find_package(MPI REQUIRED COMPONENTS CXX)
elseif(PENDULAR_MPI STREQUAL "AUTO")
  find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
  message(STATUS "pendular: with MPI ${MPI_CXX_VERSION} (${MPIEXEC_EXECUTABLE})")
  # Zoltan (Debian libtrilinos-zoltan-dev): the partitioner of the domain decomposition
  # (core/spatial_partition), needed wherever MPI is. Found by its header and library: the
  # package's ZoltanConfig.cmake target gives no include directory and names the development
  # links of PT-Scotch (libptscotch.so ...), which Debian's Zoltan package does not install; the
  # shared library names its own dependencies.
  find_path(ZOLTAN_INCLUDE_DIR zoltan.h PATH_SUFFIXES trilinos)
  find_library(ZOLTAN_LIBRARY NAMES trilinos_zoltan zoltan)
  if(NOT ZOLTAN_INCLUDE_DIR OR NOT ZOLTAN_LIBRARY)
    message(FATAL_ERROR "pendular: MPI is found but Zoltan is not; install Debian "
      "libtrilinos-zoltan-dev (scripts/install-deps.sh), or configure with -DPENDULAR_MPI=OFF")
  endif()
  add_library(Zoltan::zoltan UNKNOWN IMPORTED)
  set_target_properties(Zoltan::zoltan PROPERTIES
    IMPORTED_LOCATION "${ZOLTAN_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${ZOLTAN_INCLUDE_DIR}")
  message(STATUS "pendular: with Zoltan (${ZOLTAN_LIBRARY})")
else()
  message(STATUS "pendular: without MPI (one process)")
endif()

if(NOT PENDULAR_PYTHON STREQUAL "OFF")
  # Debian's python3, whose packages (python3-numpy, python3-pytest) the module and its tests
  # use, before another python3 on the PATH (pyenv's, a virtual environment's).
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    # pybind11 finds the interpreter again (as Python): the same one.
    set(PYBIND11_FINDPYTHON ON)
    set(Python_EXECUTABLE ${Python3_EXECUTABLE})
    if(PENDULAR_PYTHON STREQUAL "ON")
      find_package(pybind11 CONFIG REQUIRED)
    else()
      find_package(pybind11 CONFIG QUIET)
    endif()
  elseif(PENDULAR_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "pendular: PENDULAR_PYTHON=ON needs python3-dev")
  endif()
endif()
if(pybind11_FOUND)
  message(STATUS "pendular: with the Python module (pybind11 ${pybind11_VERSION})")
  # The engine's static libraries go into the module's shared object: position-independent,
  # and without semantic interposition, so that a global function is inlined as in the program.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
else()
  message(STATUS "pendular: without the Python module (no pybind11)")
endif()

add_library(pendular_warnings INTERFACE)
target_compile_options(pendular_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  $<$<BOOL:${PENDULAR_WERROR}>:-Werror>)

add_subdirectory(src)
add_subdirectory(apps)
if(pybind11_FOUND)
  add_subdirectory(python)
endif()

# `cmake --install build/release --prefix PREFIX`: the program, its man page, the examples
# and the documentation (the program needs nothing else at run time).
include(GNUInstallDirs)
install(TARGETS pendular RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES docs/man/pendular.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pendular/examples)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} PATTERN man EXCLUDE)
install(FILES README.md LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})

if(PENDULAR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(PENDULAR_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(PENDULAR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
