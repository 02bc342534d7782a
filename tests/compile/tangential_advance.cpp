// Compiled by the tests only (tests/CMakeLists.txt, "compile.*"): a tangential law whose member advance does
// not match ContactLaw's call must not compile (else the kernel would skip it, and the law's history would
// neither rotate nor increment). With GOOD_ADVANCE the same law, its advance declared right, compiles: the
// control that the failure is the signature's and not this file's.
#include "law/contact_law.hpp"

namespace {
struct SpringWithOwnAdvance : dem::MindlinLinearSpring {
#ifdef GOOD_ADVANCE
  void advance(const dem::LawInput& in, const dem::PlainVec3& slip_t, dem::PlainVec3* history) const {
    dem::MindlinLinearSpring::advance(in, slip_t, history);
  }
#else
  void advance(const dem::LawInput& in, dem::PlainVec3* history) const { (void)in, (void)history; }  // no slip_t
#endif
};
}  // namespace

int main() {
  const dem::ContactLaw<dem::HertzViscoelastic, SpringWithOwnAdvance, dem::NoRolling> law{};
  dem::PlainVec3 history[1];
  const dem::LawOutput out = law.evaluate(dem::PairCoefficients{}, dem::LawInput{}, history);
  return out.sliding ? 1 : 0;
}
