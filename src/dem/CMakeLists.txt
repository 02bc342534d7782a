# The DEM engine library. It does not link Ceres (the fitter is separate).
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/version.hpp @ONLY)
# Sub-folders, in the order of a run and, inside it, of a time step (README.md, "Where things are in the
# engine", has the map): scene/ (the scene file read and validated), law/ (materials, contact laws, their
# registry and time scales), boundary/ (the container and its walls), protocol/ (the feeding run: insertion,
# settling, the run loop), search/ (the neighbour list), step/ (the time step: forces, contact batches, SIMD
# lanes, threads, the plain reference step), observe/ (snapshots and measurements, pure functions returning
# values), io/ (every HDF5 read and write of the engine: run file, checkpoint, measurement groups, and the
# ParaView description of a run file). Top level: what every stage shares (types, particles, version).
# The include root is this folder: `#include "step/system.hpp"`.
add_library(janssen_dem STATIC
  scene/scene.cpp
  scene/scene_reader.cpp
  law/registry.cpp
  law/scales.cpp
  protocol/feeding.cpp
  protocol/insertion.cpp
  protocol/settling.cpp
  search/neighbor_list.cpp
  step/system.cpp
  step/forces.cpp
  step/contact_batch.cpp
  step/simd_kernels.cpp
  step/parallel.cpp
  step/reference_step.cpp
  observe/snapshot.cpp
  observe/batch_record.cpp
  observe/measure.cpp
  io/batch_table.cpp
  io/checkpoint.cpp
  io/measurements.cpp
  io/run_file.cpp
  io/xdmf.cpp)
target_include_directories(janssen_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(janssen_dem PUBLIC Eigen3::Eigen GSL::gsl yaml-cpp janssen_h5 OpenMP::OpenMP_CXX)
# Google Highway: the lane kernels (step/simd_kernels.cpp) and the CPU detection of the SIMD levels.
target_link_libraries(janssen_dem PRIVATE hwy::hwy)
