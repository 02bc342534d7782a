# Tests of the feeding protocol and the stress measurements (project issue 3).
#   protocol_physics_tests  (label physics)  V10-V13 and the Janssen effect on packings poured by `dem run`,
#                                            isotropic stress of a compressed periodic packing (in process),
#                                            the insertion of a batch: no overlaps, spatial order (in process),
#                                            the settling criterion met and not met, its stop hook (in process),
#                                            the run's observer changes no dataset, and bench/fill_profile's
#                                            analysis of the settling checks (in process)
#   protocol_program_tests  (label program)  kill -9 and --resume bitwise, seeds, the base scenes through
#                                            `dem run` and `dem profile`
# The poured packings are cached in <build>/tests/protocol/protocol_runs (see protocol_support.hpp), so
# each simulation runs once per build of `dem` even though ctest starts one process per test.

if(NOT TARGET dem)
  return()
endif()

# The poured packings take about a minute each in a Release build, about ten times longer under the
# sanitizers (make sanitize) and some thirty times longer in a Debug build (-O0; measured 2026-12-24: the
# first tests of a Debug build ran past 300 s while they poured their packing), where ctest's --timeout
# cannot lift a per-test TIMEOUT.
if(JANSSEN_SANITIZE OR CMAKE_BUILD_TYPE STREQUAL "Debug")
  set(_protocol_timeout 3600)
else()
  set(_protocol_timeout 300)
endif()

set(_protocol_defs
  DEM_EXE="$<TARGET_FILE:dem>"
  JANSSEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(protocol_physics_tests test_feeding_physics.cpp test_isotropic.cpp test_insertion.cpp test_settling.cpp
                                      test_feeding_observer.cpp)
# test_feeding_observer.cpp tests bench/fill_analysis.hpp, the profiler's analysis of the settling checks.
target_include_directories(protocol_physics_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench)
target_link_libraries(protocol_physics_tests PRIVATE janssen_dem janssen_h5 GTest::gtest_main)
target_compile_definitions(protocol_physics_tests PRIVATE ${_protocol_defs})
add_dependencies(protocol_physics_tests dem)
gtest_discover_tests(protocol_physics_tests PROPERTIES LABELS "physics" ENVIRONMENT "OMP_NUM_THREADS=1"
                     TIMEOUT ${_protocol_timeout} DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

add_executable(protocol_program_tests test_feeding_program.cpp)
target_link_libraries(protocol_program_tests PRIVATE janssen_dem janssen_h5 GTest::gtest_main)
target_compile_definitions(protocol_program_tests PRIVATE ${_protocol_defs})
add_dependencies(protocol_program_tests dem)
# janssen-fit's words for a checkpoint are dem's (src/h5/run_file_kind.hpp): one test gives both the same file.
if(TARGET janssen-fit)
  target_compile_definitions(protocol_program_tests PRIVATE JANSSEN_FIT_EXE="$<TARGET_FILE:janssen-fit>")
  add_dependencies(protocol_program_tests janssen-fit)
endif()
gtest_discover_tests(protocol_program_tests PROPERTIES LABELS "program" ENVIRONMENT "OMP_NUM_THREADS=1"
                     TIMEOUT ${_protocol_timeout} DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
