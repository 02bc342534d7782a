# Pipeline tests (label "pipeline"): they run Debian's Snakemake on the repository's Snakefile.
find_program(SNAKEMAKE snakemake)
if(NOT SNAKEMAKE)
  message(STATUS "snakemake not found: pipeline tests skipped (scripts/install-deps.sh pipeline installs it)")
  return()
endif()
set(PIPELINE_ENV "SNAKEMAKE=${SNAKEMAKE}" "SOURCE_DIR=${CMAKE_SOURCE_DIR}" "BUILD_DIR=${CMAKE_BINARY_DIR}"
    "WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}")
foreach(name lint paper_dry_run bad_config slab_height ci_profile trade_table trade_scripts trade_pairing engine_version own_profile
             dependencies effective_config paths_with_spaces xdmf_rule scene_edits source_version interrupt_resume)
  add_test(NAME pipeline_${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${name}.sh)
  set_tests_properties(pipeline_${name} PROPERTIES LABELS pipeline ENVIRONMENT "${PIPELINE_ENV}")
endforeach()
if(TARGET janssen-fit)
  add_test(NAME program_fit_real_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fit_real_run.sh)
  set_tests_properties(program_fit_real_run PROPERTIES LABELS program ENVIRONMENT "${PIPELINE_ENV}")
endif()
add_test(NAME program_xdmf_paraview COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/xdmf_paraview.sh)
set_tests_properties(program_xdmf_paraview PROPERTIES LABELS program ENVIRONMENT "${PIPELINE_ENV}")
foreach(name full_disk corrupt_run_files kill_loop durable_outputs)
  add_test(NAME program_${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${name}.sh)
  set_tests_properties(program_${name} PROPERTIES LABELS program ENVIRONMENT "${PIPELINE_ENV}")
endforeach()
add_test(NAME program_ab_runs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ab_runs.sh)
set_tests_properties(program_ab_runs PROPERTIES LABELS program ENVIRONMENT "${PIPELINE_ENV}" SKIP_RETURN_CODE 77)
add_test(NAME program_sigterm_resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sigterm_resume.sh)
set_tests_properties(program_sigterm_resume PROPERTIES LABELS program ENVIRONMENT "${PIPELINE_ENV}")
# The tests that run Snakemake jobs with build_dir=${CMAKE_BINARY_DIR} beside other tests need dem and janssen-fit
# current there first (programs.sh: else rule build_fit reran and Snakemake deleted janssen-fit while the fitter's
# tests ran); shared_tree_builds.py checks that each such test runs alone or requires this fixture.
add_test(NAME pipeline_programs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/programs.sh)
set_tests_properties(pipeline_programs PROPERTIES LABELS pipeline ENVIRONMENT "${PIPELINE_ENV}" RUN_SERIAL TRUE
                     TIMEOUT 900 FIXTURES_SETUP pipeline_programs)
set_tests_properties(pipeline_paths_with_spaces pipeline_interrupt_resume pipeline_slab_height PROPERTIES FIXTURES_REQUIRED pipeline_programs)
add_test(NAME pipeline_shared_tree_builds
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/shared_tree_builds.py ${CMAKE_BINARY_DIR})
set_tests_properties(pipeline_shared_tree_builds PROPERTIES LABELS pipeline)
# The SLURM profile on a one-node SLURM cluster of this machine (root, Debian's slurm-wlm; about 10 minutes):
# only in builds configured with -DJANSSEN_SLURM_TEST=ON (then ctest -L slurm), not in the default make test.
option(JANSSEN_SLURM_TEST "register the one-node SLURM cluster test (label slurm)" OFF)
if(JANSSEN_SLURM_TEST)
  add_test(NAME pipeline_slurm_cluster COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster.sh)
  set_tests_properties(pipeline_slurm_cluster PROPERTIES LABELS slurm ENVIRONMENT "${PIPELINE_ENV}"
                       TIMEOUT 2400 RUN_SERIAL TRUE)
endif()
# The ci profile runs the programs: build them first, and give it the machine (it runs jobs on all cores).
# Its results are the fixture of the reproduction check, which compares them with reproduction/ci/.
set_tests_properties(pipeline_ci_profile PROPERTIES TIMEOUT 1500 RUN_SERIAL TRUE FIXTURES_SETUP "ci_results;ci_paper")
add_test(NAME pipeline_check_reproduction COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_reproduction.sh)
set_tests_properties(pipeline_check_reproduction PROPERTIES LABELS pipeline ENVIRONMENT "${PIPELINE_ENV}"
                     FIXTURES_REQUIRED "ci_results;pipeline_programs")
# The check's rule (synthetic studies) and its verdicts on the committed record, numbers moved and not.
add_test(NAME pipeline_check_reproduction_rule
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_check_reproduction.py -v)
set_tests_properties(pipeline_check_reproduction_rule PROPERTIES LABELS pipeline ENVIRONMENT "${PIPELINE_ENV}")
# Checks of the paper the ci profile built (they need its output: fixture ci_paper), and the checks' own
# tests (each passes on good input and fails on bad), and the number formatter's Python twin.
add_test(NAME pipeline_paper_checks COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paper_checks.sh)
set_tests_properties(pipeline_paper_checks PROPERTIES LABELS pipeline ENVIRONMENT "${PIPELINE_ENV}"
                     FIXTURES_REQUIRED ci_paper RUN_SERIAL TRUE TIMEOUT 600)
add_test(NAME pipeline_paper_checks_selftest COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/paper_checks_selftest.py)
set_tests_properties(pipeline_paper_checks_selftest PROPERTIES LABELS pipeline)
# The rule's latexmk call (paper/latexmkrc) settles a document whose label moves at the same .aux size when two
# passes fall into one second; the old call stopped a pass early there (about 10 s, two short LaTeX builds).
add_test(NAME pipeline_latexmk_settles COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/latexmk_settles.py)
set_tests_properties(pipeline_latexmk_settles PROPERTIES LABELS pipeline)
# The paper's layout at the recorded profiles' sizes (the paper profile's claims table ran into the page number,
# which the ci paper above cannot show): LaTeX on paper.tex with each record's generated files.
add_test(NAME pipeline_paper_record_layout COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/paper_record_layout.py)
set_tests_properties(pipeline_paper_record_layout PROPERTIES LABELS pipeline)
add_test(NAME pipeline_number_format COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/study/scripts/texnumbers.py
         ${CMAKE_SOURCE_DIR}/tests/fit/number_format_cases.tsv)
set_tests_properties(pipeline_number_format PROPERTIES LABELS pipeline)
# The records' run tables: only the runs the configuration made (manifest.json), unfinished runs refused.
add_test(NAME pipeline_export_runs COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_export_runs.py -v)
set_tests_properties(pipeline_export_runs PROPERTIES LABELS pipeline ENVIRONMENT "${PIPELINE_ENV}")
# The configuration check's messages (study/scripts/config_problems.py), a missing required key among them (which
# bad_config.sh cannot make: a --config merge adds or changes keys, never removes one).
add_test(NAME pipeline_config_problems COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_config_problems.py -v)
set_tests_properties(pipeline_config_problems PROPERTIES LABELS pipeline)
# The paper's slab rules (study/scripts/slab_rules.py): deep k_wall leaves out the floor layer as janssen-fit does.
add_test(NAME pipeline_slab_rules COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_slab_rules.py -v)
set_tests_properties(pipeline_slab_rules PROPERTIES LABELS pipeline)
# The selection threshold's study (study/scripts/selection_sensitivity.py): its mirror of the case rule for the
# preferred model, the flips a threshold makes, and its check that it reproduces the records at their threshold.
add_test(NAME pipeline_selection_sensitivity
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_selection_sensitivity.py -v)
set_tests_properties(pipeline_selection_sensitivity PROPERTIES LABELS pipeline)
