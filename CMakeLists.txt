cmake_minimum_required(VERSION 3.20)
project(skewframe VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
# The Python module (python/) links the static library into a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(SKEWFRAME_BUILD_TESTS "Build the GoogleTest suite" ON)
# scripts/sanitize: every target with AddressSanitizer + UndefinedBehaviorSanitizer
# (any UB report is fatal, so a test that triggers one fails).
option(SKEWFRAME_SANITIZE "Build with -fsanitize=address,undefined" OFF)
# scripts/fuzz: the libFuzzer targets of fuzz/ (clang only), one per reader.
option(SKEWFRAME_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)
if(SKEWFRAME_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SKEWFRAME_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SKEWFRAME_FUZZ needs clang (CC=clang CXX=clang++)")
  endif()
  # Everything is instrumented for coverage and checked by ASan/UBSan; the fuzz
  # executables add libFuzzer's main at link time.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Gmsh REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(OpenMP REQUIRED)
find_path(LBFGSPP_INCLUDE_DIR LBFGS.h PATH_SUFFIXES include REQUIRED)
find_package(ZLIB REQUIRED)  # the compressed binary VTK files
find_package(CHOLMOD REQUIRED)  # sparse Cholesky factorizations (SuiteSparse)

file(GLOB_RECURSE SKEWFRAME_SOURCES CONFIGURE_DEPENDS src/skewframe/*.cpp)
add_library(skewframe_lib STATIC ${SKEWFRAME_SOURCES})
target_include_directories(skewframe_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${LBFGSPP_INCLUDE_DIR})
target_link_libraries(skewframe_lib PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Gmsh::Gmsh PkgConfig::CAIRO OpenMP::OpenMP_CXX ZLIB::ZLIB CHOLMOD::CHOLMOD)
target_compile_options(skewframe_lib PRIVATE -Wall -Wextra)
set_target_properties(skewframe_lib PROPERTIES OUTPUT_NAME skewframe)

file(GLOB SKEWFRAME_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
add_executable(skewframe ${SKEWFRAME_CLI_SOURCES})
target_include_directories(skewframe PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(skewframe PRIVATE skewframe_lib CLI11::CLI11 Threads::Threads)
# skewframe --version and report.json "version".
target_compile_definitions(skewframe PRIVATE SKEWFRAME_VERSION="${PROJECT_VERSION}")
set_target_properties(skewframe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Quad meshing benchmark against gmsh (bench/quad/compare.sh).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/quad/CMakeLists.txt)
  add_subdirectory(bench/quad)
endif()
# Hex meshing benchmark against gmsh (bench/hex/compare.sh).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/hex/CMakeLists.txt)
  add_subdirectory(bench/hex)
endif()

if(SKEWFRAME_BUILD_TESTS AND NOT SKEWFRAME_FUZZ)
  enable_testing()
  add_subdirectory(tests)
endif()

# The Python module `skewframe` (pybind11, numpy): built into build/python/skewframe/
# when pybind11 is found; not with the sanitizers or the fuzzers (an instrumented
# module does not load into an uninstrumented interpreter).
option(SKEWFRAME_PYTHON "Build the Python module (python/)" ON)
if(SKEWFRAME_PYTHON AND NOT SKEWFRAME_FUZZ AND NOT SKEWFRAME_SANITIZE)
  add_subdirectory(python)
endif()
if(SKEWFRAME_FUZZ)
  add_subdirectory(fuzz)
else()
  # The fuzz targets without libFuzzer or sanitizers, replaying saved inputs for
  # valgrind (fuzz/replay_main.cpp; built on demand by scripts/fuzz).
  foreach(t msh medit obj off vtk constraints_2d constraints_3d)
    add_executable(fuzz_replay_${t} EXCLUDE_FROM_ALL fuzz/fuzz_${t}.cpp fuzz/replay_main.cpp)
    target_include_directories(fuzz_replay_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(fuzz_replay_${t} PRIVATE skewframe_lib)
  endforeach()
endif()

option(SKEWFRAME_BUILD_BENCH "Build the Google Benchmark micro-benchmarks in bench/ (scripts/bench turns it on)" OFF)
if(SKEWFRAME_BUILD_BENCH)
  add_subdirectory(bench)
endif()
