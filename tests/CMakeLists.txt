# Test suite of the engine. One executable per CTest label, so that each test carries the right label:
#   unit     fast, isolated checks of one piece (contact law, neighbour list, scene reader)
#   physics  validation against analytic solutions and conservation laws (docs/physics.md §4, V1-V9)
#   program  runs the built `dem` program on the scene files in tests/scenes and reads its run files
# Run e.g. `ctest -L physics` from the build directory.

add_executable(dem_unit_tests
  test_contact_batch.cpp
  test_contact_law.cpp
  test_h5_checksum.cpp
  test_kick_lanes.cpp
  test_neighbor_list.cpp
  test_observers.cpp
  test_scene.cpp
  test_wall_geometry.cpp)
target_link_libraries(dem_unit_tests PRIVATE janssen_dem GTest::gtest_main)
target_compile_definitions(dem_unit_tests PRIVATE JANSSEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# One OpenMP thread unless a test sets its own (the determinism tests do): the systems are tiny, and on
# a shared machine spinning OpenMP threads slow small runs down by an order of magnitude.
gtest_discover_tests(dem_unit_tests PROPERTIES LABELS "unit" ENVIRONMENT "OMP_NUM_THREADS=1" DISCOVERY_TIMEOUT 60)

add_executable(dem_physics_tests
  test_collisions.cpp
  test_walls_friction.cpp
  test_cylinder_wall.cpp
  test_conservation.cpp
  test_rolling_limiter.cpp
  test_oblique_impulse.cpp
  test_measurement_state.cpp
  test_reference_step.cpp
  test_law_state.cpp
  test_integration_order.cpp
  test_contact_history.cpp)
target_link_libraries(dem_physics_tests PRIVATE janssen_dem GTest::gtest_main OpenMP::OpenMP_CXX)
gtest_discover_tests(dem_physics_tests PROPERTIES LABELS "physics" ENVIRONMENT "OMP_NUM_THREADS=1" DISCOVERY_TIMEOUT 60)

if(TARGET dem)
  add_executable(dem_program_tests test_program.cpp test_extremes.cpp)
  target_link_libraries(dem_program_tests PRIVATE janssen_dem janssen_h5 GTest::gtest_main)
  target_compile_definitions(dem_program_tests PRIVATE
    DEM_EXE="$<TARGET_FILE:dem>"
    DEM_TEST_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes"
    JANSSEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(dem_program_tests dem)
  gtest_discover_tests(dem_program_tests PROPERTIES LABELS "program" ENVIRONMENT "OMP_NUM_THREADS=1" DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

if(JANSSEN_BUILD_FIT AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fit/CMakeLists.txt)
  add_subdirectory(fit)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/protocol/CMakeLists.txt)
  add_subdirectory(protocol)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/CMakeLists.txt)
  add_subdirectory(pipeline)
endif()
# The verdict rules of study/scripts/claims.py on synthetic data (Debian's Python: the pipeline's interpreter).
if(EXISTS /usr/bin/python3)
  add_test(NAME claims_rules COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/claims -v)
  set_tests_properties(claims_rules PROPERTIES LABELS unit)
  # The figure scripts on synthetic inputs of configurations other than the profiles' (one repeat per case).
  add_test(NAME figure_scripts COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/figures -v)
  set_tests_properties(figure_scripts PROPERTIES LABELS unit)
  # The Janssen rules of the reproduction record's README (study/scripts/janssen_checks.py), and the
  # per-case time table of a profile run (bench/paper_profile_times.py).
  add_test(NAME reproduction_janssen_rules
           COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/reproduction -v)
  set_tests_properties(reproduction_janssen_rules PROPERTIES LABELS unit)
endif()
# The mutation runner (tests/mutation/run.py, which replays the audits of docs/physics.md §13 and docs/fit.md)
# on three Python mutants of a copy of claims.py: two killed by their tests, one argued equivalent wrongly on
# purpose and reported as a disagreement, the file restored byte for byte, also after a SIGTERM; no C++ is built.
if(EXISTS /usr/bin/python3)
  add_test(NAME mutation.runner_selftest COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mutation/selftest.py -v)
  set_tests_properties(mutation.runner_selftest PROPERTIES LABELS "unit;mutation_fast" TIMEOUT 120)
  # The project's lists still apply: each listed file exists and holds its original text exactly once (an edit
  # that moves a listed text would otherwise be found only at the next replay).
  add_test(NAME mutation.lists_apply COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mutation/run.py --check)
  set_tests_properties(mutation.lists_apply PROPERTIES LABELS "unit;mutation_fast")
endif()

# The repository stands alone: no tracked file may refer to a file outside it (docs/physics.md is the spec).
# A tangential law's advance() with the wrong signature is refused at compile time (law/contact_law.hpp's
# static_assert), and the same file with it right compiles. The targets are built by the tests only.
add_executable(compile_bad_advance EXCLUDE_FROM_ALL compile/tangential_advance.cpp)
add_executable(compile_good_advance EXCLUDE_FROM_ALL compile/tangential_advance.cpp)
target_compile_definitions(compile_good_advance PRIVATE GOOD_ADVANCE)
foreach(target compile_bad_advance compile_good_advance)
  target_link_libraries(${target} PRIVATE janssen_dem)
endforeach()
add_test(NAME compile.tangential_advance_with_wrong_signature_is_refused
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target compile_bad_advance)
set_tests_properties(compile.tangential_advance_with_wrong_signature_is_refused PROPERTIES
  LABELS unit PASS_REGULAR_EXPRESSION "advance must be callable as advance")
add_test(NAME compile.tangential_advance_with_right_signature_compiles
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target compile_good_advance)
set_tests_properties(compile.tangential_advance_with_right_signature_compiles PROPERTIES LABELS unit)
# Both build in this build tree: one at a time, so that `ctest -j` never runs two builds of its shared
# targets (janssen_dem, when it is out of date) at once.
set_tests_properties(compile.tangential_advance_with_wrong_signature_is_refused
                     compile.tangential_advance_with_right_signature_compiles PROPERTIES RESOURCE_LOCK build_tree)

# A build with flags that change the engine's floating-point results is refused by the compiler, naming the
# flag (src/dem/float_semantics.hpp); the same file with the project's flags compiles (the control). And the
# two files that include Highway compile when the compiler's baseline is AVX-512 (-march=native on an AVX-512
# machine, JANSSEN_NATIVE; src/dem/step/highway_targets.hpp): icelake-server is AVX-512 F/VL/DQ/BW with AES
# (Highway's AVX3 baseline), sapphirerapids adds AVX-VNNI to the VBMI2 family (Highway's AVX3_DL), as
# -march=native on Zen 4/5 does. Compile-only, so they test those builds on any x86-64 machine.
add_executable(compile_float_semantics EXCLUDE_FROM_ALL compile/float_semantics.cpp)
target_link_libraries(compile_float_semantics PRIVATE janssen_dem)
add_test(NAME compile.float_semantics_project_flags_compile
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target compile_float_semantics)
set(compile_tests compile.float_semantics_project_flags_compile)
# name | the flags added | what the refusal must say
foreach(case "fast_math|-ffast-math|built with -ffast-math"
             "ofast|-Ofast|built with -ffast-math"
             "reassociation|-fassociative-math -fno-signed-zeros|built with -fassociative-math"
             "reciprocal|-freciprocal-math|built with -freciprocal-math"
             "finite_math|-ffinite-math-only|built with -ffinite-math-only"
             "x87|-mfpmath=387|evaluated in extended precision")
  string(REPLACE "|" ";" fields "${case}")
  list(GET fields 0 name)
  list(GET fields 1 flags)
  list(GET fields 2 message)
  separate_arguments(flags UNIX_COMMAND "${flags}")
  add_executable(compile_float_${name} EXCLUDE_FROM_ALL compile/float_semantics.cpp)
  target_link_libraries(compile_float_${name} PRIVATE janssen_dem)
  target_compile_options(compile_float_${name} PRIVATE ${flags})
  add_test(NAME compile.float_semantics_${name}_is_refused
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target compile_float_${name})
  set_tests_properties(compile.float_semantics_${name}_is_refused PROPERTIES PASS_REGULAR_EXPRESSION "${message}")
  list(APPEND compile_tests compile.float_semantics_${name}_is_refused)
endforeach()
foreach(arch icelake-server sapphirerapids)
  add_library(compile_simd_kernels_${arch} OBJECT EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/src/dem/step/simd_kernels.cpp
              ${PROJECT_SOURCE_DIR}/src/dem/step/contact_batch.cpp)
  target_link_libraries(compile_simd_kernels_${arch} PRIVATE janssen_dem hwy::hwy)
  target_compile_options(compile_simd_kernels_${arch} PRIVATE -march=${arch})
  add_test(NAME compile.simd_kernels_compile_with_march_${arch}
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target compile_simd_kernels_${arch})
  list(APPEND compile_tests compile.simd_kernels_compile_with_march_${arch})
endforeach()
set_tests_properties(${compile_tests} PROPERTIES LABELS unit RESOURCE_LOCK build_tree)
# The same flags are refused at configure time (CMakeLists.txt, janssen_refuse_value_changing_flags), naming the
# flag and where it was given: a throwaway configure each (seconds, no build). The control: flags that only look
# alike (-fno-fast-math) or keep the bits (README.md, "Building": -ffp-contract=fast is overridden, -march=native).
# name | the -D option | what the refusal must say (none: the configure must succeed)
foreach(case "fast_math|-DCMAKE_CXX_FLAGS=-O2 -ffast-math|CMAKE_CXX_FLAGS has -ffast-math: it changes the engine's floating-point results"
             "ofast_in_build_type|-DCMAKE_CXX_FLAGS_RELEASE=-Ofast|CMAKE_CXX_FLAGS_RELEASE has -Ofast: it changes"
             "x87|-DCMAKE_CXX_FLAGS=-m32|CMAKE_CXX_FLAGS has -m32: .*x87"
             "look_alikes_pass|-DCMAKE_CXX_FLAGS=-fno-fast-math -ffp-contract=fast -march=native|")
  string(REPLACE "|" ";" fields "${case}")
  list(GET fields 0 name)
  list(GET fields 1 option)
  list(GET fields 2 message)
  set(expect "")
  if(message)
    set(expect "-DEXPECT=${message}")
  endif()
  add_test(NAME configure.${name}
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DDIR=${CMAKE_CURRENT_BINARY_DIR}/configure-${name}
                   -DGENERATOR=${CMAKE_GENERATOR} -DCOMPILER=${CMAKE_CXX_COMPILER} "-DOPTION=${option}" ${expect}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/configure_with.cmake)
  set_tests_properties(configure.${name} PROPERTIES LABELS unit TIMEOUT 120)
endforeach()

add_test(NAME repo.no_outside_references
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/repo/no_outside_references.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(repo.no_outside_references PROPERTIES LABELS "unit")
# The docs name only source files that exist (a move must carry README.md and docs/ along); and the check
# fails on a tree whose README names a missing file (the fixture), so it is not vacuous.
add_test(NAME repo.doc_paths_exist
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/repo/doc_paths_exist.sh ${PROJECT_SOURCE_DIR})
add_test(NAME repo.doc_paths_exist_fails_on_a_missing_path
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/repo/doc_paths_exist.sh
                 ${CMAKE_CURRENT_SOURCE_DIR}/repo/missing_path_fixture)
set_tests_properties(repo.doc_paths_exist PROPERTIES LABELS "unit")
set_tests_properties(repo.doc_paths_exist_fails_on_a_missing_path PROPERTIES LABELS "unit"
                     PASS_REGULAR_EXPRESSION "FAIL: README.md names src/dem/step/no_such_file.cpp, which does not exist")

# Every section citation ("docs/physics.md §2.5", a bare "§5.8", 'docs/run-file.md, "The checkpoint"') in src/,
# tests/, bench/, study/, figures/, paper/, docs/ and README.md lands on a heading of the doc it names (the rules
# are in the script). The fixture holds one dangling citation of each kind, and resolving ones beside them: the
# check must report exactly its expected_failures.txt, so it can fail and does not cry wolf.
if(EXISTS /usr/bin/python3)
  add_test(NAME repo.section_citations_resolve
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/section_citations.py ${PROJECT_SOURCE_DIR})
  add_test(NAME repo.section_citations_check_fails_on_dangling_citations
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/section_citations.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/repo/section_citation_fixture
                   --expect ${CMAKE_CURRENT_SOURCE_DIR}/repo/section_citation_fixture/expected_failures.txt)
  set_tests_properties(repo.section_citations_resolve repo.section_citations_check_fails_on_dangling_citations
                       PROPERTIES LABELS "unit")
endif()

# Every Python source compiles with warnings as errors: an invalid escape in a LaTeX-building string passes
# silently on Debian 12's Python 3.11 and warns or fails on a newer one. The fixture holds one such string, which
# the check must name.
if(EXISTS /usr/bin/python3)
  add_test(NAME repo.python_sources_compile_without_warnings
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/python_compiles.py ${PROJECT_SOURCE_DIR})
  add_test(NAME repo.python_compile_check_fails_on_an_invalid_escape
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/python_compiles.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/repo/python_escape_fixture)
  set_tests_properties(repo.python_sources_compile_without_warnings PROPERTIES LABELS "unit")
  set_tests_properties(repo.python_compile_check_fails_on_an_invalid_escape PROPERTIES LABELS "unit"
    PASS_REGULAR_EXPRESSION "FAIL: latex_text.py:3: invalid escape sequence")
endif()

# The benchmark commands README.md, docs/, bench/BENCHMARKS.md and the Makefile quote name scripts that exist and
# options their --help names; every bench/ script answers --help and refuses an unknown option. The same check
# fails on a fixture whose README quotes a dropped option and a renamed script, so it is not vacuous.
if(EXISTS /usr/bin/python3)
  add_test(NAME repo.bench_commands_match_scripts
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/bench_commands_doc.py ${PROJECT_SOURCE_DIR})
  add_test(NAME repo.bench_commands_check_fails_on_a_dropped_option
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/bench_commands_doc.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/repo/bench_doc_fixture 3)
  add_test(NAME repo.bench_commands_check_fails_on_a_renamed_script
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/bench_commands_doc.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/repo/bench_doc_fixture 3)
  set_tests_properties(repo.bench_commands_match_scripts PROPERTIES LABELS "unit")
  # The bench programs are held to their --help only where they are built: with JANSSEN_BUILD_BENCHMARKS=OFF
  # (e.g. a Debug build for the tests alone) the check failed on "not built" for all three.
  if(JANSSEN_BUILD_BENCHMARKS)
    set_tests_properties(repo.bench_commands_match_scripts PROPERTIES ENVIRONMENT "BUILD_DIR=${CMAKE_BINARY_DIR}")
  endif()
  set_tests_properties(repo.bench_commands_check_fails_on_a_dropped_option PROPERTIES LABELS "unit"
    PASS_REGULAR_EXPRESSION "FAIL: README.md quotes `bench/tool.sh --kept 1 --gone 2`: bench/tool.sh --help names no option --gone")
  set_tests_properties(repo.bench_commands_check_fails_on_a_renamed_script PROPERTIES LABELS "unit"
    PASS_REGULAR_EXPRESSION "FAIL: README.md quotes `bench/renamed.sh RUN.h5`, but bench/renamed.sh does not exist")
endif()

# The tests README.md, docs/ and bench/BENCHMARKS.md name as evidence (`Suite.Name`, `Suite.*`, a name after its
# test file, CTest `name`) exist. The fixture names one missing test of each kind beside existing ones, and the
# check must report exactly its expected_failures.txt.
if(EXISTS /usr/bin/python3)
  add_test(NAME repo.doc_test_names_exist
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/doc_test_names.py ${PROJECT_SOURCE_DIR})
  add_test(NAME repo.doc_test_names_check_fails_on_missing_tests
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/doc_test_names.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/repo/test_names_fixture 5
                   --expect ${CMAKE_CURRENT_SOURCE_DIR}/repo/test_names_fixture/expected_failures.txt)
  set_tests_properties(repo.doc_test_names_exist repo.doc_test_names_check_fails_on_missing_tests
                       PROPERTIES LABELS "unit")
endif()

# The numbers docs/physics.md (§5.7's record table, §9) and docs/fit.md quote from the paper record are the
# record's (reproduction/paper/fits): a refit or a new record must carry them along. The fixture holds two
# quotations of an older state (D8's resolving repeats, D20's k_wall before the nineteenth session's refit),
# and the check must name them, so it is not vacuous.
if(EXISTS /usr/bin/python3)
  add_test(NAME repo.doc_record_numbers_match_the_record
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/doc_record_numbers.py ${PROJECT_SOURCE_DIR})
  add_test(NAME repo.doc_record_numbers_check_fails_on_a_stale_count
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/doc_record_numbers.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/repo/record_numbers_fixture ${PROJECT_SOURCE_DIR}/reproduction/paper)
  add_test(NAME repo.doc_record_numbers_check_fails_on_a_stale_table_cell
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/doc_record_numbers.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/repo/record_numbers_fixture ${PROJECT_SOURCE_DIR}/reproduction/paper)
  set_tests_properties(repo.doc_record_numbers_match_the_record PROPERTIES LABELS "unit")
  set_tests_properties(repo.doc_record_numbers_check_fails_on_a_stale_count PROPERTIES LABELS "unit"
    PASS_REGULAR_EXPRESSION "FAIL: docs/fit.md: D8's repeats resolving k_wall's decay: the doc says 'none', the record [^\n]* gives 'one'")
  set_tests_properties(repo.doc_record_numbers_check_fails_on_a_stale_table_cell PROPERTIES LABELS "unit"
    PASS_REGULAR_EXPRESSION "FAIL: docs/physics.md: §5.7 record table, D20, k_wall_inf: the doc says '0.633 ± 0.001', the record [^\n]* gives '0.639 ± 0.002'")
endif()

# docs/run-file.md names every dataset and attribute that `dem run` and `dem profile` write, with its unit and
# shape, and nothing they do not write (small runs: a cylinder, a periodic box, a plain run, a profile file).
if(EXISTS /usr/bin/python3)
  add_test(NAME repo.run_file_doc_matches_dem
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/run_file_doc.py $<TARGET_FILE:dem>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/run_file_doc)
  set_tests_properties(repo.run_file_doc_matches_dem PROPERTIES LABELS "program" ENVIRONMENT "OMP_NUM_THREADS=1")
  # The options README.md, docs/scene.md and docs/fit.md show are those of dem's and janssen-fit's --help
  # (README's table and fit.md's option table complete, fit.md's defaults those of --help).
  if(TARGET janssen-fit)
    add_test(NAME repo.cli_doc_matches_help
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/cli_doc.py $<TARGET_FILE:dem>
                     $<TARGET_FILE:janssen-fit> ${PROJECT_SOURCE_DIR})
    set_tests_properties(repo.cli_doc_matches_help PROPERTIES LABELS "program")
  endif()
endif()