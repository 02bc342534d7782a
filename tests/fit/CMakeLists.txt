# Tests of janssen-fit (label "unit"): synthetic curves, coverage of the reported intervals, model
# selection, saturation flag, run-file reading and bad input through the built program.
add_executable(fit_tests
  synthetic.cpp
  test_recovery.cpp
  test_coverage.cpp
  test_selection.cpp
  test_latex.cpp
  test_program.cpp
  test_analyses.cpp
  test_trends.cpp
  test_known_answers.cpp)
target_link_libraries(fit_tests PRIVATE janssen_fit janssen_h5 GSL::gsl GTest::gtest_main)
target_compile_definitions(fit_tests PRIVATE JANSSEN_FIT_EXE="$<TARGET_FILE:janssen-fit>"
                           JANSSEN_NUMBER_FORMAT_CASES="${CMAKE_CURRENT_SOURCE_DIR}/number_format_cases.tsv"
                           JANSSEN_CLAIMS_PY="${PROJECT_SOURCE_DIR}/study/scripts/claims.py")
add_dependencies(fit_tests janssen-fit)
gtest_discover_tests(fit_tests PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60)
