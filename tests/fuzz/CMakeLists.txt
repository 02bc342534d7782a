# A seeded mutation loop over the scene parser (label unit); SCENE_MUTATIONS=N runs longer on demand.
add_executable(scene_mutation_tests test_scene_mutations.cpp)
target_link_libraries(scene_mutation_tests PRIVATE janssen_dem GTest::gtest_main)
target_compile_definitions(scene_mutation_tests PRIVATE JANSSEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(scene_mutation_tests PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60)

# The table of hand-written bad scenes (label unit).
add_executable(bad_scene_tests test_bad_scenes.cpp)
target_link_libraries(bad_scene_tests PRIVATE janssen_dem GTest::gtest_main)
gtest_discover_tests(bad_scene_tests PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60)
