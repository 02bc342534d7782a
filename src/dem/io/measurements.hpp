// Writes the final-packing measurements (observe/measure.hpp) into a run file or a `dem profile` file:
// /profile/centre, /profile/branch and /statistics (docs/run-file.md).
#pragma once

#include "h5file.hpp"
#include "observe/measure.hpp"

namespace dem {

// One slab profile as the datasets of `group` (one value per slab, each with its unit) and its attributes.
void write_profile(h5::Group& group, const SlabProfile& profile);

// The contact-force distributions as sub-groups of `group` (interior_band_0..3, floor, side_wall) and their
// shared bin_edges.
void write_contact_statistics(h5::Group& group, const ContactStatistics& statistics);

// /profile and /statistics under `root`, replacing those present (`dem profile` rewrites them in place).
void write_packing_measurements(h5::Group& root, const PackingMeasurements& measurements);

}  // namespace dem
