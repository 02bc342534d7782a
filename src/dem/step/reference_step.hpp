// The reference time step: one velocity-Verlet step written plainly, to read and to test the fast path
// against (docs/physics.md §12). Every pair is tested by brute force, each contact goes through the scalar
// contact law (law/contact_law.hpp, the very code the SIMD batches compile), the floor and the cylinder are
// written out, and the sums run in the plain order: for each particle, gravity, then its pairs (i, j) in
// lexicographic order, then the floor, then the cylinder. That is the fast path's order too when the
// system fits in one sweep block (step/forces.cpp), so there the two give the same bits; with several blocks
// they differ by the order of the sums only (tests/test_reference_step.cpp).
//
// Slow on purpose: O(N^2) pairs, no threads, no neighbour list, no batches. Periodic sides use the minimum
// image; positions are never wrapped (the fast path wraps them at a neighbour rebuild).
#pragma once

#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "step/system.hpp"

namespace dem {

struct ReferenceState {
  // Positions, velocities and spins, and the forces and torques of the last evaluation (the first half
  // kick of the next step uses them).
  Particles particles;
  // Tangential histories of the pair contacts, keyed (i, j) with i < j and the normal from i to j; a pair
  // that is not in contact has none.
  std::map<std::pair<std::uint32_t, std::uint32_t>, ContactHistory> pair_history;
  std::vector<ContactHistory> floor_history, cylinder_history;  // per particle
};

// The state of a System as the reference keeps it: its particles and the histories of its contacts.
ReferenceState reference_state_of(const System& system);

// One step of `state` with the system's settings (dt, gravity, materials, container, contact laws).
void reference_step(ReferenceState& state, const SystemSettings& settings);

}  // namespace dem
