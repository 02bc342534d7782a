// Insertion of a batch of the feeding protocol, and the protocol's random generator (GSL's MT19937, seeded
// with the scene's seed; its state is part of the checkpoint, so a resumed run draws the same numbers).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include <gsl/gsl_rng.h>

#include "scene/scene.hpp"
#include "step/system.hpp"

namespace dem {

struct RngDeleter {
  void operator()(gsl_rng* r) const { gsl_rng_free(r); }
};
using Rng = std::unique_ptr<gsl_rng, RngDeleter>;

Rng make_rng(std::uint64_t seed);
// Puts `rng` in the state make_rng(seed) starts in.
void seed_rng(gsl_rng* rng, std::uint64_t seed);

// Inserts one batch of `count` spheres (diameters and positions drawn from `rng`) without overlaps in a
// region above the pile (see insertion.cpp) and adds them to `system` in spatial order: layers of one
// largest diameter from the bottom of the region, then rows in y, then x. Deterministic for a given rng state.
void insert_batch(System& system, const Scene& scene, gsl_rng* rng, std::size_t count);

}  // namespace dem
