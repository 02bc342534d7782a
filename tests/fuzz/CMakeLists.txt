# A seeded mutation loop over the scene parser (label unit); SCENE_MUTATIONS=N runs longer on demand.
add_executable(scene_mutation_tests test_scene_mutations.cpp)
target_link_libraries(scene_mutation_tests PRIVATE janssen_dem GTest::gtest_main)
target_compile_definitions(scene_mutation_tests PRIVATE JANSSEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(scene_mutation_tests PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60)
