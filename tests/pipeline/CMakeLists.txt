# Pipeline tests (label "pipeline"): they run Debian's Snakemake on the repository's Snakefile.
find_program(SNAKEMAKE snakemake)
if(NOT SNAKEMAKE)
  message(STATUS "snakemake not found: pipeline tests skipped (scripts/install-deps.sh pipeline installs it)")
  return()
endif()
set(PIPELINE_ENV "SNAKEMAKE=${SNAKEMAKE}" "SOURCE_DIR=${CMAKE_SOURCE_DIR}" "BUILD_DIR=${CMAKE_BINARY_DIR}"
    "WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}")
foreach(name lint paper_dry_run bad_config ci_profile)
  add_test(NAME pipeline_${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${name}.sh)
  set_tests_properties(pipeline_${name} PROPERTIES LABELS pipeline ENVIRONMENT "${PIPELINE_ENV}")
endforeach()
if(TARGET janssen-fit)
  add_test(NAME program_fit_real_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fit_real_run.sh)
  set_tests_properties(program_fit_real_run PROPERTIES LABELS program ENVIRONMENT "${PIPELINE_ENV}")
endif()
# The ci profile runs the programs: build them first, and give it the machine (it runs jobs on all cores).
set_tests_properties(pipeline_ci_profile PROPERTIES TIMEOUT 1500 RUN_SERIAL TRUE)
