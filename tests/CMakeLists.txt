# Test suite. Labels: unit (fast, isolated), physics (validation against analytic results and
# conservation laws), program (runs the built programs on scene files).
add_executable(dem_tests
  test_contact_law.cpp)
target_link_libraries(dem_tests PRIVATE janssen_dem GTest::gtest_main)
gtest_discover_tests(dem_tests PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60)
if(JANSSEN_BUILD_FIT AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fit/CMakeLists.txt)
  add_subdirectory(fit)
endif()
