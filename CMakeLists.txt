cmake_minimum_required(VERSION 3.25)
project(revolvec VERSION 0.1.0 LANGUAGES C CXX)

# revolvec: reward evolution with language models, rewards written in a small
# language that is parsed, type-checked and compiled to native code.
# Every dependency is a Debian package; scripts/setup.sh installs them.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(REVOLVEC_FUZZ "Build only the libFuzzer targets (needs clang-16)" OFF)
option(REVOLVEC_BENCH "Build the benchmarks" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(RevolvecToolchain)
include(RevolvecEmbed)

find_package(antlr4-runtime 4.9 REQUIRED CONFIG)
find_package(fmt REQUIRED CONFIG)
find_package(tomlplusplus REQUIRED CONFIG)
find_package(nlohmann_json 3.11 REQUIRED CONFIG)

if(REVOLVEC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "REVOLVEC_FUZZ needs clang (CXX=clang++-16)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(grammar)
add_subdirectory(compiler)
add_subdirectory(envs)
add_subdirectory(runtime)

if(REVOLVEC_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

find_package(CLI11 REQUIRED CONFIG)
find_package(doctest REQUIRED CONFIG)

find_package(Torch REQUIRED)  # sets TORCH_LIBRARIES for rl/ and the tests
add_subdirectory(rl)
add_subdirectory(evolution)
add_subdirectory(cli)
add_subdirectory(python)

enable_testing()
add_subdirectory(tests)
if(REVOLVEC_BENCH)
  add_subdirectory(bench)
endif()
