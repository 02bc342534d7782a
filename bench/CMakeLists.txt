add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE janssen_dem benchmark::benchmark)
add_executable(bench_digest bench_digest.cpp)
target_link_libraries(bench_digest PRIVATE janssen_dem GSL::gsl)
# Side-by-side timing against LIGGGHTS on a settled packing (bench/liggghts/compare.sh)
add_executable(bench_packing liggghts/bench_packing.cpp)
target_link_libraries(bench_packing PRIVATE janssen_dem CLI11::CLI11)
# Memory bandwidth, clock and flop rate of the machine, for the floor estimate in BENCHMARKS.md
add_executable(bench_stream bench_stream.cpp)
target_link_libraries(bench_stream PRIVATE OpenMP::OpenMP_CXX)
# Every SIMD level this CPU offers gives bench_digest's bits (tests/simd/simd_levels.sh), and the script
# fails where a level differs (a stand-in digest program that differs at avx2).
if(JANSSEN_BUILD_TESTS)
  add_test(NAME simd_levels_give_the_same_digest
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/simd/simd_levels.sh $<TARGET_FILE:bench_digest>)
  add_test(NAME simd_levels_script_fails_on_a_differing_level
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/simd/simd_levels.sh ${PROJECT_SOURCE_DIR}/tests/simd/fake_digest.sh)
  set_tests_properties(simd_levels_script_fails_on_a_differing_level PROPERTIES
                       ENVIRONMENT "FAKE_DIGEST_DIFFERS_AT=avx2" LABELS unit
                       PASS_REGULAR_EXPRESSION "FAIL: avx2, 1 thread gives 00000000000000bb")
  set_tests_properties(simd_levels_give_the_same_digest PROPERTIES LABELS physics SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()
# The side wall's force through each batch of a fill (docs/physics.md §5.8, study/wall-rebound/)
add_executable(wall_trace wall_trace.cpp)
target_link_libraries(wall_trace PRIVATE janssen_dem CLI11::CLI11)
if(JANSSEN_BUILD_TESTS AND EXISTS /usr/bin/python3)
  # A physical law (study/wall-rebound/check_frictionless.py): with a frictionless side wall the cylinder
  # exerts no vertical force on the grains at any check, and the floor carries the weight at acceptance.
  foreach(mu 0 0.3)
    add_test(NAME wall_trace_fill_mu_w_${mu}
             COMMAND wall_trace ${PROJECT_SOURCE_DIR}/study/scenes/cylinder.yaml --set container.diameter=0.006
                     --set feeding.particles=150 --set feeding.batches=3 --set walls.material.sliding_friction=${mu}
                     --out wall-trace-mu${mu}.h5 --csv wall-trace-mu${mu}.csv)
    set_tests_properties(wall_trace_fill_mu_w_${mu} PROPERTIES LABELS physics ENVIRONMENT "OMP_NUM_THREADS=1"
                         FIXTURES_SETUP wall_trace_mu${mu})
  endforeach()
  add_test(NAME frictionless_wall_carries_no_weight
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/study/wall-rebound/check_frictionless.py wall-trace-mu0.h5
                   wall-trace-mu0.csv)
  set_tests_properties(frictionless_wall_carries_no_weight PROPERTIES LABELS physics FIXTURES_REQUIRED wall_trace_mu0)
  # The same check on the fill with mu_w = 0.3 must fail on the law itself (the wall's vertical force is not 0
  # there), or it tests nothing.
  add_test(NAME frictionless_wall_check_refuses_a_frictional_wall
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/study/wall-rebound/check_frictionless.py wall-trace-mu0.3.h5
                   wall-trace-mu0.3.csv)
  set_tests_properties(frictionless_wall_check_refuses_a_frictional_wall PROPERTIES LABELS physics
                       PASS_REGULAR_EXPRESSION "FAIL: batch 0: wall_force_z_N" FIXTURES_REQUIRED wall_trace_mu0.3)
endif()
# One whole feeding fill profiled by phase (bench/fill-profile.sh, BENCHMARKS.md "The whole fill")
add_executable(fill_profile fill_profile.cpp)
target_link_libraries(fill_profile PRIVATE janssen_dem CLI11::CLI11)
if(JANSSEN_BUILD_TESTS)
  # The program runs a small fill to the end and passes its own check that the replay of the settling checks
  # reproduces settle()'s verdict on every batch (it exits 3 otherwise); its analysis is tested in
  # tests/protocol/test_feeding_observer.cpp.
  add_test(NAME fill_profile_runs_a_small_fill
           COMMAND fill_profile ${PROJECT_SOURCE_DIR}/study/scenes/cylinder.yaml --set container.diameter=0.016
                   --set feeding.particles=120 --set feeding.batches=2 --out fill-profile-test.h5
                   --checks fill-profile-test-checks.csv)
  set_tests_properties(fill_profile_runs_a_small_fill PROPERTIES LABELS program ENVIRONMENT "OMP_NUM_THREADS=1"
                       FIXTURES_SETUP fill_profile_small_fill)
  if(EXISTS /usr/bin/python3)
    # Its --checks file carries what the criterion saw: checked against the run file and the criterion's
    # definition with the cylinder scene's settle settings (kinetic_energy, force_tolerance, window, min_time).
    add_test(NAME fill_profile_checks_agree_with_the_run_file
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_fill_checks.py fill-profile-test-checks.csv
                     fill-profile-test.h5 1e-4 1e-3 0.02 0.05)
    set_tests_properties(fill_profile_checks_agree_with_the_run_file PROPERTIES LABELS program
                         FIXTURES_REQUIRED fill_profile_small_fill)
    # The same check on a CSV whose floor forces were scaled by 1.01: it must fail, or it tests nothing.
    add_test(NAME fill_profile_checks_refuse_a_wrong_force
             COMMAND sh -c "/usr/bin/python3 -c \"import csv,sys; r=list(csv.reader(open('fill-profile-test-checks.csv'))); w=csv.writer(sys.stdout); w.writerow(r[0]); [w.writerow(x[:3]+[repr(float(x[3])*1.01)]+x[4:]) for x in r[1:]]\" > fill-profile-test-wrong.csv && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_fill_checks.py fill-profile-test-wrong.csv fill-profile-test.h5 1e-4 1e-3 0.02 0.05")
    set_tests_properties(fill_profile_checks_refuse_a_wrong_force PROPERTIES LABELS program
                         PASS_REGULAR_EXPRESSION "batch 1: last check.s floor force"
                         FIXTURES_REQUIRED fill_profile_small_fill)
  endif()
  add_test(NAME fill_profile_refuses_a_bad_thread_count
           COMMAND fill_profile ${PROJECT_SOURCE_DIR}/study/scenes/cylinder.yaml --threads 0)
  set_tests_properties(fill_profile_refuses_a_bad_thread_count PROPERTIES LABELS unit
                       PASS_REGULAR_EXPRESSION "--threads: Value 0 not in range 1 to")
endif()
# The contact kernel alone per contact and SIMD level, beside the divider's floor (BENCHMARKS.md)
add_executable(bench_contact_kernel bench_contact_kernel.cpp)
target_link_libraries(bench_contact_kernel PRIVATE janssen_dem benchmark::benchmark)
if(JANSSEN_BUILD_TESTS)
  # bench/ab-paired.sh on stand-in binaries whose times depend only on the core: the ratio it prints against the
  # one worked out by hand, and a crashed or mute binary, an odd --reps, a missing packing refused.
  add_test(NAME bench_ab_paired_on_stand_ins
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bench/ab_paired.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/ab-paired-test)
  set_tests_properties(bench_ab_paired_on_stand_ins PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
endif()
if(JANSSEN_BUILD_TESTS)
  # bench/callgrind-counts.sh with a stand-in valgrind: every benchmark it names exists and each count is
  # divided by its own divisor (its column filter once matched nothing and printed 0 instructions).
  add_test(NAME bench_callgrind_counts_name_real_benchmarks
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bench/callgrind_counts.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/callgrind-counts-test)
  set_tests_properties(bench_callgrind_counts_name_real_benchmarks PROPERTIES LABELS unit)
endif()
if(JANSSEN_BUILD_TESTS)
  # bench/common.sh (run-performance.sh's summary arithmetic, the machine line) on inputs worked out by hand.
  add_test(NAME bench_common_helpers
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bench/common_sh.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/common-test)
  set_tests_properties(bench_common_helpers PROPERTIES LABELS unit)
endif()
if(JANSSEN_BUILD_TESTS AND EXISTS /usr/bin/python3)
  # bench/issue19-avx2.sh with stand-ins for make, snakemake and pgrep and fake /proc/cpuinfo files (so not this
  # machine's flags): the refusals (no avx2, AVX-512 without --allow-avx512, DEM_SIMD=baseline, runs it did not
  # start, another machine or DEM_SIMD), the draft's verdicts both ways, a finished step not run again, an
  # unfinished one resumed, a SIGTERM reaching the whole step, the unlock after a kill, the stand-in label. ~20 s.
  add_test(NAME bench_issue19_command_on_stand_ins
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bench/issue19.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/issue19-test)
  set_tests_properties(bench_issue19_command_on_stand_ins PROPERTIES LABELS unit TIMEOUT 120)
endif()
if(JANSSEN_BUILD_TESTS)
  # bench/liggghts/compare.sh with paths that contain spaces, beside stand-ins: each reaches convert.py whole.
  add_test(NAME bench_compare_paths_with_spaces
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bench/compare_paths.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/compare-paths-test)
  set_tests_properties(bench_compare_paths_with_spaces PROPERTIES LABELS unit)
endif()
if(JANSSEN_BUILD_TESTS)
  # bench_packing refuses a count that is not one (std::atol read --steps abc as 0 and printed inf ns; CLI11 now).
  add_test(NAME bench_packing_refuses_a_bad_step_count
           COMMAND bench_packing ${PROJECT_SOURCE_DIR}/study/scenes/cylinder.yaml no-such.data --steps abc)
  set_tests_properties(bench_packing_refuses_a_bad_step_count PROPERTIES LABELS unit
                       PASS_REGULAR_EXPRESSION "--steps: Value abc not in range 1 to")
endif()
if(JANSSEN_BUILD_TESTS AND EXISTS /usr/bin/python3)
  # bench/liggghts/report.py's ratios (printed and in its ratios.tsv), lowest repetitions and agreement check,
  # floor_ringing.py's end_range, and the verdicts of bench/issue19_draft.py at and past each goal, on inputs
  # with hand-worked figures (tests/bench/test_*.py).
  add_test(NAME bench_python_tools_on_hand_worked_inputs
           COMMAND /usr/bin/python3 -m unittest discover -s ${PROJECT_SOURCE_DIR}/tests/bench -p "test_*.py" -v)
  set_tests_properties(bench_python_tools_on_hand_worked_inputs PROPERTIES LABELS unit)
endif()
if(JANSSEN_BUILD_TESTS AND TARGET janssen-fit AND EXISTS /usr/bin/python3)
  # The floor slab's dilution that docs/run-file.md, docs/fit.md and src/fit/case_analysis.cpp quote: the small
  # silo of tests/protocol run afresh and re-slabbed at h = 1, 2, 3 d; its floor slab's ratios must lie below every
  # slab above it, and counting it in k(s) must lower k_inf (bench/floor_slab_dilution.py --check). About 50 s.
  add_test(NAME floor_slab_dilution
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/floor_slab_dilution.py --build ${PROJECT_BINARY_DIR}
                   --check)
  set_tests_properties(floor_slab_dilution PROPERTIES LABELS physics ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 600)
endif()
if(JANSSEN_BUILD_TESTS)
  # Every program that reads DEM_SIMD refuses a value that is no level as dem does (exit 1, a message naming
  # DEM_SIMD, the value and the levels): bench_digest and bench_kernels terminated on the uncaught exception.
  set(bad_level_scene ${PROJECT_SOURCE_DIR}/study/scenes/cylinder.yaml --set container.diameter=0.006
      --set feeding.particles=150 --set feeding.batches=3)
  set(bad_level_script ${PROJECT_SOURCE_DIR}/tests/simd/refuses_unknown_level.sh)
  add_test(NAME bench_digest_refuses_an_unknown_simd_level COMMAND bash ${bad_level_script} $<TARGET_FILE:bench_digest> 1)
  add_test(NAME bench_kernels_refuses_an_unknown_simd_level
           COMMAND bash ${bad_level_script} $<TARGET_FILE:bench_kernels> --benchmark_filter=BM_TimeStepColumn/16/1)
  add_test(NAME bench_packing_refuses_an_unknown_simd_level
           COMMAND bash ${bad_level_script} $<TARGET_FILE:bench_packing> ${PROJECT_SOURCE_DIR}/study/scenes/cylinder.yaml
                   ${PROJECT_SOURCE_DIR}/tests/simd/two-grains.data --steps 2)
  add_test(NAME wall_trace_refuses_an_unknown_simd_level
           COMMAND bash ${bad_level_script} $<TARGET_FILE:wall_trace> ${bad_level_scene} --out bad-level-trace.h5
                   --csv bad-level-trace.csv)
  add_test(NAME fill_profile_refuses_an_unknown_simd_level
           COMMAND bash ${bad_level_script} $<TARGET_FILE:fill_profile> ${bad_level_scene} --out bad-level-fill.h5)
  set_tests_properties(bench_digest_refuses_an_unknown_simd_level bench_kernels_refuses_an_unknown_simd_level
                       bench_packing_refuses_an_unknown_simd_level wall_trace_refuses_an_unknown_simd_level
                       fill_profile_refuses_an_unknown_simd_level PROPERTIES LABELS unit TIMEOUT 60)
endif()
