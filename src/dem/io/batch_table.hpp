// The batch table, /batches in the run file and in the checkpoint (docs/run-file.md): one column per
// BatchRecord field, one row per batch, each column with its unit.
#pragma once

#include <vector>

#include "h5file.hpp"
#include "observe/batch_record.hpp"

namespace dem {

// Writes (or overwrites) the columns in `group`.
void write_batches(h5::Group& group, const std::vector<BatchRecord>& rows);
std::vector<BatchRecord> read_batches(const h5::Group& group);

}  // namespace dem
