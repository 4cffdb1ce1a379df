cmake_minimum_required(VERSION 3.20)
project(scan2bim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SCAN2BIM_BUILD_TESTS "Build the GoogleTest suite" ON)
set(SCAN2BIM_WITH_FREENECT "AUTO" CACHE STRING "Kinect v1 capture via libfreenect: AUTO, ON, OFF")
option(SCAN2BIM_SANITIZE "Build with AddressSanitizer and UBSan (scripts/test_sanitize.sh)" OFF)
option(SCAN2BIM_FUZZ "Build the libFuzzer harnesses, clang only (scripts/fuzz.sh)" OFF)
option(SCAN2BIM_WERROR "Treat compiler warnings as errors (on in CI)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# CGAL's own FindOpenMesh breaks with Debian's package: look OpenMesh up by config first.
find_package(OpenMesh CONFIG QUIET)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED CONFIG)  # header-only kd-tree (libnanoflann-dev)
find_package(nlohmann_json REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(CGAL REQUIRED)
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(SCAN2BIM_WERROR)
  add_compile_options(-Werror)
endif()
# CGAL asks for this to avoid its Boost-less fallback warnings in Release.
add_compile_definitions(CGAL_DISABLE_ROUNDING_MATH_CHECK)
if(SCAN2BIM_SANITIZE)
  # Any finding aborts the test (no recovery), with usable stack traces.
  set(SCAN2BIM_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
      -fno-omit-frame-pointer)
  add_compile_options(${SCAN2BIM_SANITIZE_FLAGS})
  add_link_options(${SCAN2BIM_SANITIZE_FLAGS})
endif()
if(SCAN2BIM_FUZZ)
  # Coverage for libFuzzer in every library; the harnesses add the fuzzer main.
  set(SCAN2BIM_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
      -fno-omit-frame-pointer)
  add_compile_options(${SCAN2BIM_FUZZ_FLAGS})
  add_link_options(-fsanitize=address,undefined)
endif()

set(SCAN2BIM_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data/real" CACHE PATH
    "Real scans used by optional tests (also $SCAN2BIM_DATA)")

include(GNUInstallDirs)
# include/scan2bim/version.h, from project()'s version.
configure_file(include/scan2bim/version.h.in
               ${PROJECT_BINARY_DIR}/include/scan2bim/version.h @ONLY)

# Layers, bottom up: core -> formats -> sim, stages, eval, registration -> pipeline
# -> batch -> app.
add_subdirectory(src/core)
add_subdirectory(formats)
add_subdirectory(src/sim)
add_subdirectory(src/stages)
add_subdirectory(src/eval)
add_subdirectory(src/registration)
add_subdirectory(src/pipeline)
add_subdirectory(src/batch)
add_subdirectory(src/app)

include(cmake/install.cmake)

if(SCAN2BIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SCAN2BIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
