# The DEM engine library. It does not link Ceres (the fitter is separate).
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/version.hpp @ONLY)
# Sub-folders: protocol/ (the feeding run: insertion, settling, the run loop), observe/ (measurements, pure
# functions returning values), io/ (every HDF5 read and write of the engine: run file, checkpoint,
# measurement groups, and the ParaView description of a run file).
add_library(janssen_dem STATIC
  forces.cpp
  io/batch_table.cpp
  io/checkpoint.cpp
  io/measurements.cpp
  io/run_file.cpp
  io/xdmf.cpp
  observe/batch_record.cpp
  observe/measure.cpp
  protocol/feeding.cpp
  protocol/insertion.cpp
  protocol/settling.cpp
  reference_step.cpp
  law/registry.cpp
  neighbor_list.cpp
  contact_batch.cpp
  simd_kernels.cpp
  parallel.cpp
  scales.cpp
  scene.cpp
  scene_reader.cpp
  snapshot.cpp
  system.cpp)
target_include_directories(janssen_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(janssen_dem PUBLIC Eigen3::Eigen GSL::gsl yaml-cpp janssen_h5 OpenMP::OpenMP_CXX)
# Google Highway: the lane kernels (simd_kernels.cpp) and the CPU detection of the SIMD levels.
target_link_libraries(janssen_dem PRIVATE hwy::hwy)
