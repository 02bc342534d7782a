#!/usr/bin/env bash
# Every file a rule reads is one of its inputs, so that an edit of it reruns exactly the jobs that read it and
# those downstream of them, and nothing else. In a copy of the workflow (Snakefile, study/, figures/, paper/,
# src/) every output of the ci profile is made present as an empty file, newer than every source; then each
# probed source in turn is dated after the outputs, and a dry run must list exactly the rules written below.
# The expected sets come from what each script opens or imports, not from a run: e.g. texnumbers.py is imported
# by the six scripts that print numbers (table1, cases_table, study_info, claims, paper_numbers, trade_table),
# and trade.json (trade_table's) is what fig_trade draws. A fresh copy has no Snakemake metadata, so only
# dates count here (the code and params triggers need a finished run; ci_profile.sh's second run checks those
# do not fire without a change). About 40 s, no simulation.
set -uo pipefail
cd "$SOURCE_DIR"
work="$WORK_DIR/dependencies"
rm -rf "$work" && mkdir -p "$work"
cp -r Snakefile CMakeLists.txt study figures paper src "$work/"
cd "$work"
config=(--config profile=ci build_dir=build results_dir=results)
"$SNAKEMAKE" --summary "${config[@]}" > summary.tsv 2> summary.log ||
  { echo "snakemake --summary failed: $(tail -3 summary.log)"; exit 1; }
old=@1700000000; made=@1700001000; edited=@1700002000
find . -type f -exec touch -d "$old" {} +
awk -F'\t' 'NR > 1 {print $1}' summary.tsv > outputs.txt
[ "$(wc -l < outputs.txt)" -gt 50 ] || { echo "only $(wc -l < outputs.txt) outputs in the summary"; exit 1; }
while IFS= read -r f; do mkdir -p "$(dirname "$f")" && : > "$f" && touch -d "$made" "$f"; done < outputs.txt
fail=0

# The rules a dry run would run, sorted, one line.
would_run() {
  "$SNAKEMAKE" -n "${config[@]}" 2>&1 | awk '/^Job stats/ {s = 1} s && /^[a-z_0-9]+ +[0-9]+ / && $1 != "total" {print $1}
                                            /Nothing to be done/ {print "nothing"}' | sort -u | tr '\n' ' ' | sed 's/ $//'
}
[ "$(would_run)" = nothing ] || { echo "with every output present and newer, a dry run has work: $(would_run)"; exit 1; }

expect() {  # expect FILE RULE... : dating FILE after the outputs reruns exactly RULE... (and all)
  local file=$1; shift
  local want got was
  want=$(printf '%s\n' all "$@" | sort -u | tr '\n' ' ' | sed 's/ $//')
  was=$(stat -c %Y "$file")
  touch -d "$edited" "$file"
  got=$(would_run)
  touch -d "@$was" "$file"
  if [ "$got" != "$want" ]; then
    echo "an edit of $file:"; echo "  reruns   $got"; echo "  expected $want"; fail=1
  fi
}
unread() {  # unread FILE : dating FILE after the outputs reruns nothing
  local got was; was=$(stat -c %Y "$1")
  touch -d "$edited" "$1"
  got=$(would_run)
  touch -d "@$was" "$1"
  [ "$got" = nothing ] || { echo "an edit of $1 reruns $got; expected nothing"; fail=1; }
}
figures=(fig1_periodic fig2_bottom_diameter fig3_bottom_vs_internal fig4_bottom_friction fig5_saturation
         fig6_stress_ratio fig7_contacts fig8_packing fig_trade fig_apparent_mass fig_mobilisation)
expect study/scripts/texnumbers.py table1 cases_table study_info claims paper_numbers trade_table fig_trade paper
expect study/scripts/settling_text.py settling_report paper
expect study/scripts/slab_rules.py paper_numbers paper
expect study/scripts/bulk_structure.py paper_numbers paper
expect figures/common.py "${figures[@]}" paper
expect paper/paper.tex paper
expect paper/references.bib paper
expect paper/latexmkrc paper
# The periodic box: its runs, and what reads them (fig1, the hydrostatic claim, the text's numbers, the counts
# of runs and of unsettled batches); no profile of it is drawn.
expect study/scenes/periodic.yaml simulate fig1_periodic claims paper_numbers study_info settling_report paper manifest
# The manifest lists the fits, runs and trade runs (rule manifest): it follows any of them.
expect study/scripts/write_manifest.py manifest
# The fitter: every fit, and what reads a fit (the trade's table and figure included); not the runs.
fits=(fit_case fit_study trade_fit trade_table claims paper_numbers fig2_bottom_diameter fig4_bottom_friction
      fig5_saturation fig6_stress_ratio fig_apparent_mass fig_mobilisation fig_trade paper manifest)
expect build/src/fit/janssen-fit "${fits[@]}"
# A source of the fitter: its build, then the same jobs. A source of the HDF5 layer both programs link: both
# builds, then every job but the two tables made from the configuration and the scene alone.
expect src/fit/fit.cpp build_fit "${fits[@]}"
expect src/h5/h5file.cpp build_dem build_fit simulate profile trade_simulate trade_reslab settling_report study_info \
  fig1_periodic fig3_bottom_vs_internal fig7_contacts fig8_packing "${fits[@]}"
# The study's configuration reaches the rules as params (changed values rerun what they feed, by the params
# trigger), so the file itself is no rule's input: a comment or another profile's key reruns nothing.
unread study/config.yaml
# The configuration check's messages are read when the workflow is parsed, by no rule.
unread study/scripts/config_problems.py
[ $fail -eq 0 ] && echo "dependencies: each probed source reruns exactly the jobs that read it, and those after them"
exit $fail
