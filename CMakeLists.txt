cmake_minimum_required(VERSION 3.25)
project(ripples VERSION 0.1.0 DESCRIPTION "Emergence of aeolian impact ripples" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RIPPLES_WERROR "Treat warnings as errors" OFF)
option(RIPPLES_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RIPPLES_BUILD_TESTS "Build the test suite" ON)
option(RIPPLES_BUILD_BENCH "Build the Google Benchmark programs" ON)
# Off by default: the committed validation outputs were made by the portable x86-64 build, and
# -march=native changes rounding (FMA contraction), so chaotic DEM runs diverge from them.
option(RIPPLES_NATIVE "Compile for this machine's CPU (-march=native; see bench/RESULTS.md)" OFF)

find_package(GSL REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)

add_library(ripples_warnings INTERFACE)
target_compile_options(ripples_warnings INTERFACE -Wall -Wextra $<$<BOOL:${RIPPLES_WERROR}>:-Werror>)
if(RIPPLES_SANITIZE)
  target_compile_options(ripples_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                    -fno-sanitize-recover=undefined)
  target_link_options(ripples_warnings INTERFACE -fsanitize=address,undefined)
endif()

if(RIPPLES_NATIVE)
  target_compile_options(ripples_warnings INTERFACE -march=native)
endif()

configure_file(include/ripples/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/ripples/version.hpp @ONLY)

add_subdirectory(src)
if(RIPPLES_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RIPPLES_BUILD_BENCH)
  add_subdirectory(bench)
endif()
