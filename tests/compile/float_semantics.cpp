// Compiled by the tests only (tests/CMakeLists.txt, "compile.*"): the engine's headers refuse a build whose
// floating-point rules would change its numbers (src/dem/float_semantics.hpp): -ffast-math, x87 arithmetic,
// reassociation. This file includes the contact kernels' header, so the check is shown to reach the code whose
// bits the SIMD levels must share; built with the project's own flags it compiles (the control).
#include "step/contact_batch.hpp"

int main() { return 0; }
