# janssen-fit: Ceres fits of the Janssen and modified Janssen models to run files (docs/fit.md).
# The fitter reads run files through janssen_h5 and does not link the engine (src/dem).
find_package(nlohmann_json 3 REQUIRED)  # Debian: nlohmann-json3-dev

add_library(janssen_fit STATIC
  fit.cpp
  run_file.cpp
  case_analysis.cpp
  study.cpp
  latex.cpp
  repeats.cpp
  analyses.cpp)
target_include_directories(janssen_fit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(janssen_fit PUBLIC Ceres::ceres GSL::gsl janssen_h5 nlohmann_json::nlohmann_json yaml-cpp)
target_compile_definitions(janssen_fit PRIVATE JANSSEN_VERSION_STRING="${JANSSEN_VERSION_STRING}")

add_executable(janssen-fit main.cpp)
target_link_libraries(janssen-fit PRIVATE janssen_fit CLI11::CLI11)
# --version prints the version the case and study JSON record (program_version), as dem --version does dem's.
target_compile_definitions(janssen-fit PRIVATE JANSSEN_VERSION_STRING="${JANSSEN_VERSION_STRING}")
