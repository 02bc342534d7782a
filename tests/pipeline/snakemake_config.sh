# Sourced by the pipeline tests that give Snakemake the version of the tree they ran on (ci_profile.sh,
# check_reproduction.sh, paper_checks.sh); source_version.sh tests it.
#   source_version_config V
# prints the --config argument source_version='V'. Quoted, since Snakemake tries a --config value as an int, then
# a float, before YAML: unquoted, a commit hash of digits and one e (9702963e0848) became the float inf, one of
# digits only an int, and the configuration check refused either (study/rules/common.smk, git_version). A ' in V
# is doubled, as YAML writes it in a single-quoted string.
source_version_config() {
  local quote="'"
  printf "source_version='%s'" "${1//$quote/$quote$quote}"
}
