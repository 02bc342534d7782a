cmake_minimum_required(VERSION 3.25)

# Flags that change the engine's floating-point results are refused at configure time, naming the flag, where
# it was given and why (README.md, "Building"): every SIMD level gives the scalar code's bits, and `dem` the
# recorded runs' numbers, only with IEEE arithmetic rounded once per operation in the source's order.
# src/dem/float_semantics.hpp refuses the same flags when compiling, but only at the first engine file, minutes
# into a build. Called before project() on what the command line and CXXFLAGS give (so that -m32 is named
# here, not as a failed compiler test), and after the options on what the build uses.
function(janssen_refuse_value_changing_flags where flags)
  separate_arguments(tokens UNIX_COMMAND "${flags}")
  foreach(flag IN LISTS tokens)
    set(why "")
    if(flag STREQUAL "-ffast-math" OR flag STREQUAL "-Ofast")
      set(why "it lets the compiler reorder sums, drop NaN, infinity and signed-zero handling and replace divisions, and its start-up code flushes subnormals to zero")
    elseif(flag STREQUAL "-funsafe-math-optimizations")
      set(why "it lets the compiler reorder sums, drop signed zeros and replace divisions by reciprocal multiplications")
    elseif(flag STREQUAL "-fassociative-math")
      set(why "it lets the compiler reorder sums, differently at each SIMD level")
    elseif(flag STREQUAL "-freciprocal-math")
      set(why "divisions become reciprocal multiplications, which do not round as IEEE 754 says")
    elseif(flag STREQUAL "-ffinite-math-only")
      set(why "the compiler may assume no NaN or infinity, and the engine tests for them (a blown-up run)")
    elseif(flag STREQUAL "-fno-signed-zeros")
      set(why "the engine's bits need IEEE signed zeros")
    elseif(flag MATCHES "^-mfpmath=.*(387|both)" OR flag STREQUAL "-m32")
      set(why "doubles would be computed in x87's 80-bit registers (extended precision); build for x86-64 with SSE2 arithmetic")
    endif()
    if(why)
      message(FATAL_ERROR "${where} has ${flag}: it changes the engine's floating-point results (${why}), so the "
              "SIMD levels would disagree and `dem` would not reproduce the recorded runs (README.md, \"Building\"): "
              "remove it")
    endif()
  endforeach()
endfunction()
if(DEFINED CMAKE_CXX_FLAGS)
  janssen_refuse_value_changing_flags(CMAKE_CXX_FLAGS "${CMAKE_CXX_FLAGS}")
elseif(DEFINED ENV{CXXFLAGS})
  janssen_refuse_value_changing_flags("CXXFLAGS (the environment)" "$ENV{CXXFLAGS}")
endif()
foreach(type DEBUG RELEASE RELWITHDEBINFO MINSIZEREL)
  if(DEFINED CMAKE_CXX_FLAGS_${type})
    janssen_refuse_value_changing_flags(CMAKE_CXX_FLAGS_${type} "${CMAKE_CXX_FLAGS_${type}}")
  endif()
endforeach()

project(janssen_silo VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the engine is only useful optimised. Debug/RelWithDebInfo stay available.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(JANSSEN_BUILD_TESTS "Build the test suite" ON)
option(JANSSEN_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(JANSSEN_BUILD_FIT "Build the fitter (src/fit, needs Ceres)" ON)
option(JANSSEN_NATIVE "Optimise for this machine's CPU (-march=native)" OFF)
option(JANSSEN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (make sanitize)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# -ffp-contract=off: never fuse a*b + c into one rounding (FMA), so that the contact kernels compiled for
# AVX2/AVX-512 (contact_batch.hpp) give the bits of the portable ones (ISO mode's default; said explicitly).
# -fno-math-errno: std::sqrt need not set errno for a negative argument, which lets the kernels use the SIMD
# square root; the engine never reads errno, and the results are the same bits.
# -fno-trapping-math: the engine never unmasks FP exceptions, so a division may be computed where its
# result is then not selected; without it the compiler keeps such divisions behind branches, and AVX2 and
# SSE2 cannot vectorise the kernel (IEEE results are unchanged: same bits).
add_compile_options(-ffp-contract=off -fno-math-errno -fno-trapping-math)
if(JANSSEN_NATIVE)
  add_compile_options(-march=native)
endif()
if(JANSSEN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# The flags the build uses (janssen_refuse_value_changing_flags above): CMAKE_CXX_FLAGS with CXXFLAGS, the build
# type's own (each configuration's in a multi-configuration generator), and what add_compile_options and the
# JANSSEN_* options add.
janssen_refuse_value_changing_flags(CMAKE_CXX_FLAGS "${CMAKE_CXX_FLAGS}")
if(CMAKE_CONFIGURATION_TYPES)
  set(janssen_build_types ${CMAKE_CONFIGURATION_TYPES})
else()
  set(janssen_build_types ${CMAKE_BUILD_TYPE})
endif()
foreach(type IN LISTS janssen_build_types)
  string(TOUPPER "${type}" type)
  janssen_refuse_value_changing_flags(CMAKE_CXX_FLAGS_${type} "${CMAKE_CXX_FLAGS_${type}}")
endforeach()
get_directory_property(janssen_compile_options COMPILE_OPTIONS)
list(JOIN janssen_compile_options " " janssen_compile_options)
janssen_refuse_value_changing_flags("the compile options (add_compile_options, JANSSEN_* options)"
                                    "${janssen_compile_options}")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(hwy 1.0 REQUIRED)  # Google Highway (libhwy-dev): the portable SIMD kernels
find_package(Ceres REQUIRED)

if(NOT CLI11_FOUND)
  # Debian's libcli11-dev ships the header; its CMake config is optional across versions.
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${CLI11_INCLUDE_DIR})
endif()

# Program version recorded in every output file: the project version plus the git commit when known.
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE JANSSEN_GIT_VERSION
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT JANSSEN_GIT_VERSION)
  set(JANSSEN_GIT_VERSION "unknown")
endif()
set(JANSSEN_VERSION_STRING "${PROJECT_VERSION}+${JANSSEN_GIT_VERSION}")

# The engine's version (what `dem` writes into run files) names the last commit that changed the engine's
# sources, not the checkout's: a commit that touches only the fitter, the pipeline or the paper then leaves the
# `dem` binary as it was, so Snakemake does not rerun finished simulations (a paper-profile run spread over
# several sessions keeps its finished cases). "-dirty" when those sources have uncommitted changes.
set(JANSSEN_ENGINE_PATHS src/dem src/h5 src/app CMakeLists.txt)
execute_process(COMMAND git log -1 --format=%H -- ${JANSSEN_ENGINE_PATHS}
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE JANSSEN_ENGINE_COMMIT
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git status --porcelain -- ${JANSSEN_ENGINE_PATHS}
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE JANSSEN_ENGINE_CHANGES
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(JANSSEN_ENGINE_COMMIT)
  string(SUBSTRING "${JANSSEN_ENGINE_COMMIT}" 0 12 JANSSEN_ENGINE_COMMIT)
  if(JANSSEN_ENGINE_CHANGES)
    string(APPEND JANSSEN_ENGINE_COMMIT "-dirty")
  endif()
  set(JANSSEN_ENGINE_VERSION_STRING "${PROJECT_VERSION}+${JANSSEN_ENGINE_COMMIT}")
else()
  set(JANSSEN_ENGINE_VERSION_STRING "${JANSSEN_VERSION_STRING}")
endif()

add_subdirectory(src/h5)
add_subdirectory(src/dem)
if(JANSSEN_BUILD_FIT AND EXISTS ${CMAKE_SOURCE_DIR}/src/fit/CMakeLists.txt)
  add_subdirectory(src/fit)
endif()
add_subdirectory(src/app)

if(JANSSEN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
  add_subdirectory(tests/fuzz)
endif()
if(JANSSEN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
