cmake_minimum_required(VERSION 3.25)
project(smear VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SMEAR_BUILD_TESTS "Build the unit, property and render tests" ON)
option(SMEAR_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(SmearWarnings)
include(SmearTesting)
include(SmearFuzzing)

# Every dependency is a Debian 12 package found as an imported target.
find_package(glm REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(CLI11 REQUIRED)
find_package(embree 3.13 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(nlohmann_json REQUIRED)
# Debian builds tinygltf as a shared library (README.Debian): link it, do not
# define TINYGLTF_IMPLEMENTATION.
find_package(TinyGLTF REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's OpenImageIO CMake config names /usr/include/opencv4, which does not
# exist, so find_package(OpenImageIO CONFIG) fails; pkg-config is reliable.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

if(SMEAR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()
if(SMEAR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(src/util)
add_subdirectory(src/anim)
add_subdirectory(src/scene)
add_subdirectory(src/gltf)
add_subdirectory(src/image)
add_subdirectory(src/render)
add_subdirectory(src/figure)
add_subdirectory(src/cli)

if(SMEAR_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SMEAR_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(SMEAR_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
