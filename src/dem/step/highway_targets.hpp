// Which of Google Highway's targets the engine compiles, for the two files that include Highway
// (step/simd_kernels.cpp, the lane kernels; step/contact_batch.cpp, the CPU detection): include this first.
// SSSE3 and SSE4 are not dispatched to (the baseline level is scalar), so not compiled; nor AVX3_DL (AVX-512
// with VNNI, VBMI2 and the rest), which the kernels are not written for: the AVX3 target runs on those CPUs.
// Every other attainable target is compiled whatever the compiler's baseline. By default Highway compiles only
// the targets at or above the baseline, so with -march=native (JANSSEN_NATIVE) on an AVX-512 machine, or
// -march=icelake-server, there were no AVX2 kernels for DEM_SIMD=avx2 (simd_kernels.cpp's #error); and where the
// baseline has AVX3_DL's features and AVX-VNNI (-march=native on Zen 4/5, sapphirerapids) Highway 1.0.3 stopped
// at its own "Logic error: best baseline should be included in dynamic targets". For the portable build
// (baseline SSE2) this is the set Highway compiles anyway. tests/CMakeLists.txt, compile.simd_kernels_*,
// compiles both files for those baselines.
#pragma once

#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS (HWY_SSSE3 | HWY_SSE4 | HWY_AVX3_DL)
#endif
#ifndef HWY_COMPILE_ALL_ATTAINABLE
#define HWY_COMPILE_ALL_ATTAINABLE
#endif
