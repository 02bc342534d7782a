# The DEM engine library. It does not link Ceres (the fitter is separate).
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/version.hpp @ONLY)
add_library(janssen_dem STATIC
  forces.cpp
  measure.cpp
  protocol.cpp
  reference_step.cpp
  law/registry.cpp
  neighbor_list.cpp
  contact_batch.cpp
  simd_kernels.cpp
  parallel.cpp
  run_file.cpp
  scales.cpp
  scene.cpp
  scene_reader.cpp
  snapshot.cpp
  system.cpp
  xdmf.cpp)
target_include_directories(janssen_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(janssen_dem PUBLIC Eigen3::Eigen GSL::gsl yaml-cpp janssen_h5 OpenMP::OpenMP_CXX)
# Google Highway: the lane kernels (simd_kernels.cpp) and the CPU detection of the SIMD levels.
target_link_libraries(janssen_dem PRIVATE hwy::hwy)
