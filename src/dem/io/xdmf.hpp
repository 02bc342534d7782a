// XDMF descriptions of a run file's particle snapshots, so that ParaView (or VisIt) opens them directly:
// `paraview RUN.xdmf`. The XML only points into the HDF5 file; no data is copied.
#pragma once

#include <string>

namespace dem {

// Writes RUN.xdmf beside RUN.h5 (same stem) describing /samples/* as a time series and /particles (the
// final state) as its own grid; returns the path written (as RUN.xdmf.tmp, renamed into place). Throws
// h5::Error if the run file cannot be read or the description cannot be written (leaving no RUN.xdmf.tmp).
std::string write_xdmf(const std::string& run_path);
// The description's path beside a run file: RUN.xdmf for RUN.h5.
std::string xdmf_path(const std::string& run_path);

}  // namespace dem
