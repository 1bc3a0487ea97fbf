cmake_minimum_required(VERSION 3.25)
project(gouge VERSION 0.1.0 LANGUAGES CXX C
        DESCRIPTION "2D combined finite-discrete element simulator of sheared granular fault gouge")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GOUGE_WERROR "Treat compiler warnings as errors" ON)
option(GOUGE_BUILD_TESTS "Build the tests" ON)
option(GOUGE_BUILD_BENCH "Build the benchmarks" ON)
option(GOUGE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
set(GOUGE_MARCH "x86-64-v3" CACHE STRING "Value for -march in optimised builds (empty: compiler default)")
set(GOUGE_PYTHON "/usr/bin/python3" CACHE FILEPATH
    "Python interpreter that sees Debian's python3-* packages (used by the Python tests and gouge-figures)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ---- dependencies (Debian 12 packages, see scripts/install-deps.sh) ----
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(tomlplusplus REQUIRED)
# Serial HDF5 only: pin the serial flavour of Debian's libhdf5-dev.
set(HDF5_PREFER_PARALLEL OFF)
set(HDF5_ROOT /usr/lib/x86_64-linux-gnu/hdf5/serial)
find_package(HDF5 REQUIRED COMPONENTS C)
if(HDF5_IS_PARALLEL)
  message(FATAL_ERROR "gouge needs the serial HDF5 library; found a parallel one at ${HDF5_INCLUDE_DIRS}")
endif()
# Gmsh ships no CMake config file.
find_library(GMSH_LIBRARY NAMES gmsh REQUIRED)
find_path(GMSH_INCLUDE_DIR NAMES gmsh.h REQUIRED)
find_path(CLI11_INCLUDE_DIR NAMES CLI/CLI.hpp REQUIRED)

# ---- common compile options ----
add_library(gouge_options INTERFACE)
target_compile_options(gouge_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast)
if(GOUGE_WERROR)
  target_compile_options(gouge_options INTERFACE -Werror)
endif()
if(GOUGE_MARCH AND CMAKE_BUILD_TYPE MATCHES "Release|RelWithDebInfo")
  target_compile_options(gouge_options INTERFACE -march=${GOUGE_MARCH})
endif()
if(GOUGE_SANITIZE)
  target_compile_options(gouge_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(gouge_options INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(src)
add_subdirectory(apps/gouge)

if(GOUGE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GOUGE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
