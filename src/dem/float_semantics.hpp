// The floating-point rules the engine's numbers depend on, checked when it is compiled. Every SIMD level gives
// the bits of the scalar code (tests/simd/simd_levels.sh) because each operation rounds once, in double, as
// IEEE 754 says, in the order the source writes it. A flag that lets the compiler reorder sums, drop signed
// zeros or NaN and infinity handling, replace a division by a reciprocal multiplication, or compute in x87's
// 80-bit registers gives other numbers, differently at each level (and -ffast-math's start-up code flushes
// subnormals to zero), so the build refuses it here instead of producing a `dem` whose runs do not match the
// recorded ones (README.md, "Building"). Included by types.hpp, so every file of the engine checks it.
// (FMA contraction is pinned by CMakeLists.txt's -ffp-contract=off, which comes after CMAKE_CXX_FLAGS on the
// command line and so wins over a -ffp-contract=fast there; no macro tells it apart.)
#pragma once

#if defined(__FAST_MATH__)
#error "janssen_silo: built with -ffast-math (or -Ofast): the engine's numbers need IEEE arithmetic; remove the flag (README.md, Building)"
#endif
#if defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__
#error "janssen_silo: built with -ffinite-math-only: the engine tests for NaN and infinity (a blown-up run); remove the flag"
#endif
#if defined(__ASSOCIATIVE_MATH__)
#error "janssen_silo: built with -fassociative-math: sums would be reordered and the SIMD levels would disagree; remove the flag"
#endif
#if defined(__RECIPROCAL_MATH__)
#error "janssen_silo: built with -freciprocal-math: divisions would not round as IEEE says; remove the flag"
#endif
#if defined(__NO_SIGNED_ZEROS__)
#error "janssen_silo: built with -fno-signed-zeros: the engine's bits need IEEE signed zeros; remove the flag"
#endif
#if defined(__FLT_EVAL_METHOD__) && __FLT_EVAL_METHOD__ != 0
#error "janssen_silo: doubles are evaluated in extended precision (x87: -m32 or -mfpmath=387); build for x86-64 with SSE2 arithmetic"
#endif
