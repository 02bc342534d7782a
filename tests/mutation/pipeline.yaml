# The pipeline's audit (docs/physics.md §13, "The lists extended to the pipeline"): one-edit mutants of the Python
# and Snakemake code between the fits and the paper that the fifth and sixth rounds' lists left out: the wording
# rules of study/scripts/paper_numbers.py (N), what the figure scripts draw and say they leave out (G), the trade
# table's marks (M: n.r., the daggers, the section mark) and the study configuration's checks in
# study/rules/common.smk other than repeats against seeds (S; that one is io.yaml's I17).
# Replayed by tests/mutation/run.py (its docstring gives the keys).
audit: pipeline
mutants:
  # paper_numbers.py: the sentences the paper's prose takes from the data (tests/claims/test_paper_numbers.py).
  - id: N01
    file: study/scripts/paper_numbers.py
    original: "    if (summary.get(\"n\") or 0) < 2:\n"
    replacement: "    if (summary.get(\"n\") or 0) < 1:\n"
    python: tests/claims/test_paper_numbers.py
    k: RepeatText
    why: 'a one-repeat summary written as v +- e (an error from no repeats) instead of "v (one repeat)"'
  - id: N02
    file: study/scripts/paper_numbers.py
    original: "    if unresolved:\n        return f\"No case's overshoot"
    replacement: "    if False:\n        return f\"No case's overshoot"
    python: tests/claims/test_paper_numbers.py
    k: OvershootSentence
    why: 'cases whose overshoot the repeats do not resolve written as "No case showed an overshoot" (an absence claimed)'
  - id: N03
    file: study/scripts/paper_numbers.py
    original: 'if abs(value) > float(q) * error:'
    replacement: 'if abs(value) > error:'
    python: tests/claims/test_paper_numbers.py
    k: KTrendSentence
    why: 'k said to change with D or mu where the slope is 1 s.e. from zero, not outside its 95 % interval'
  - id: N04
    file: study/scripts/paper_numbers.py
    original: "sd = values.std(ddof=1)"
    replacement: "sd = values.std(ddof=0)"
    python: tests/claims/test_paper_numbers.py
    k: SlabMeanAndSd
    why: 'the deep k_wall''s sd over slabs the population sd (n), not the sample''s (n - 1)'
  - id: N05
    file: study/scripts/paper_numbers.py
    original: "    if len(deep) == 1:\n"
    replacement: "    if len(deep) < 1:\n"
    python: tests/claims/test_paper_numbers.py
    k: DeepKWallClauses
    why: 'one case with slabs deeper than D written as a range "between x and x across cases"'
  - id: N06
    file: study/scripts/paper_numbers.py
    original: "        shared = min(shared, k)\n"
    replacement: "        shared = max(shared, k)\n"
    python: tests/claims/test_paper_numbers.py
    k: DeepSharedBatches
    why: 'the batches the deep fill shares counted by the repeat that departs last, not first'
  - id: N07
    file: study/scripts/paper_numbers.py
    original: "    if shared >= base_batches:\n"
    replacement: "    if shared > base_batches:\n"
    python: tests/claims/test_paper_numbers.py
    k: DeepSharedBatches
    why: 'a deep fill that holds the base case''s whole fill said to share only its "first N batches" (survived until DeepSharedBatches.test_a_deep_fill_holding_the_whole_base_fill_says_so)'
  - id: N08
    file: study/scripts/paper_numbers.py
    original: 'if repeats < 2 else'
    replacement: 'if repeats < 1 else'
    python: tests/claims/test_paper_numbers.py
    k: TrendSentence
    why: 'one repeat per case: no trend explained as too few cases instead of the missing standard errors'
  - id: N09
    file: study/scripts/paper_numbers.py
    original: "{'above' if gap >= 0 else 'below'}"
    replacement: "{'above' if gap <= 0 else 'below'}"
    python: tests/claims/test_paper_numbers.py
    k: SatAgainstMeasured
    why: 'a Janssen sigma_sat above the largest measured stress said to lie below it'
  - id: N10
    file: study/scripts/paper_numbers.py
    original: 'return ((janssen or {}).get(key) or {}).get("status") == "one repeat"'
    replacement: 'return ((janssen or {}).get(key) or {}).get("status") != "one repeat"'
    python: tests/claims/test_paper_numbers.py
    k: SatClauses
    why: 'sigma_sat of one repeat written with a +- macro, and of several with "(one repeat)"'
  # The figure scripts: what is drawn, and the notes on what is not (tests/figures/test_figure_scripts.py).
  - id: G01
    file: figures/fig5_saturation.py
    original: 'xs = [c["diameter_d"] for c in snakemake.params.diameter_series if c["name"] in used]'
    replacement: 'xs = [c["diameter_d"] for c in snakemake.params.diameter_series]'
    python: tests/figures/test_figure_scripts.py
    k: Saturation
    why: 'Fig. 5''s trend against D drawn over the whole series, not over the cases it was fitted on (survived until Saturation.test_a_trend_is_drawn_over_the_cases_it_was_fitted_on)'
  - id: G02
    file: figures/fig5_saturation.py
    original: 'if p.get("resolved") and np.isfinite(v):'
    replacement: 'if np.isfinite(v):'
    python: tests/figures/test_figure_scripts.py
    k: Saturation
    equivalent: 'janssen-fit writes a plateau that is not resolved as not_resolved_json (src/fit/case_analysis.cpp, plateau_summary): value null, so np.isfinite(v) alone already leaves it out; resolved is a second guard on the same fact'
    why: 'Fig. 5''s measured plateau drawn where the case does not resolve it'
  - id: G03
    file: figures/fig5_saturation.py
    original: "    if src in drawn:\n"
    replacement: "    if True:\n"
    python: tests/figures/test_figure_scripts.py
    k: Saturation
    why: 'Fig. 5''s legend names trend lines that are not drawn (one repeat per case fits none)'
  - id: G04
    file: figures/fig5_saturation.py
    original: "            if not np.isfinite(v):\n"
    replacement: "            if False:\n"
    python: tests/figures/test_figure_scripts.py
    k: Saturation
    why: 'a case whose fit gave no sigma_sat left as a gap in Fig. 5 without a word'
  - id: G05
    file: figures/fig6_stress_ratio.py
    original: "    if summary.get(\"status\") != \"resolved\":\n        return None\n"
    replacement: "    if False:\n        return None\n"
    python: tests/figures/test_figure_scripts.py
    k: StressRatio
    why: 'Fig. 6 draws k(s) for a case whose repeats do not resolve the decay'
  - id: G06
    file: figures/fig6_stress_ratio.py
    original: "            if ((depth > 0) & ~keep).any():\n"
    replacement: "            if False:\n"
    python: tests/figures/test_figure_scripts.py
    k: StressRatio
    why: 'slabs without a ratio left out of Fig. 6 uncounted'
  - id: G07
    file: figures/fig_apparent_mass.py
    original: 'why = "" if ms is not None else'
    replacement: 'why = "" if True else'
    python: tests/figures/test_figure_scripts.py
    k: ApparentMass
    why: 'a case without a screening mass (no curve) not labelled as such'
  - id: G08
    file: figures/fig_bottom_series.py
    original: "    if missing:  # a fit without values"
    replacement: "    if False:  # a fit without values"
    python: tests/figures/test_figure_scripts.py
    k: BottomSeries
    why: 'a case without a Janssen or modified fit drawn without its curve and without a word'
  - id: G09
    file: figures/fig7_contacts.py
    original: "    if x.size < MIN_COUNT:\n"
    replacement: "    if x.size < 1:\n"
    python: tests/figures/test_figure_scripts.py
    k: Contacts
    why: 'Fig. 7 draws P(f) of a contact group too small for a histogram'
  # The trade table's marks (study/scripts/trade_table.py; tests/pipeline/trade_table.sh).
  - id: M01
    file: study/scripts/trade_table.py
    original: "        return \"n.r.\" + LOST_MARK\n"
    replacement: "        return \"n.r.\"\n"
    build: []
    ctest: '^pipeline_trade_table$'
    why: 'an output lost in a repeat printed as a plain n.r., without the mark that leads to its reason'
  - id: M02
    file: study/scripts/trade_table.py
    original: "mark = \"\" if c[\"converged\"] in (True, None) else"
    replacement: "mark = \"\" if c[\"converged\"] in (True, None, False) else"
    build: []
    ctest: '^pipeline_trade_table$'
    why: 'a case whose fits did not converge printed without its dagger (survived until trade_table.sh gave mur6e-6 an unconverged fit)'
  - id: M03
    file: study/scripts/trade_table.py
    original: "mark += r\"$^\\ddagger$\" if c[\"unsettled_batches\"] else \"\""
    replacement: "mark += r\"$^\\ddagger$\" if False else \"\""
    build: []
    ctest: '^pipeline_trade_table$'
    why: 'a case with unsettled batches printed without its double dagger'
  - id: M04
    file: study/scripts/trade_table.py
    original: "(r\"$^\\S$\" if c[\"resumed_runs\"] else \"\")"
    replacement: "(r\"$^\\S$\" if False else \"\")"
    build: []
    ctest: '^pipeline_trade_table$'
    why: 'the CPU time of a case with a resumed run printed without its section mark (a CPU time that is not one run''s)'
  - id: M05
    file: study/scripts/trade_table.py
    original: "        if reasons:\n"
    replacement: "        if False:\n"
    build: []
    ctest: '^pipeline_trade_table$'
    why: 'the footnote rows that say why a marked n.r. has no number left out'
  - id: M06
    file: study/scripts/trade_table.py
    original: '"not resolved": " n.r.",'
    replacement: '"not resolved": " safe",'
    build: []
    ctest: '^pipeline_trade_table$'
    why: 'a "not resolved" verdict printed as safe in its cell (survived until trade_table.sh counted each verdict''s cells: its n.r. check was met by the lost outputs'' cells)'
  # The study configuration's checks (study/rules/common.smk; tests/pipeline/bad_config.sh, scene_edits.sh).
  - id: S01
    file: study/rules/common.smk
    original: "if P[\"base_diameter_d\"] not in P[\"diameters_d\"]:\n"
    replacement: "if False:\n"
    build: []
    ctest: '^pipeline_bad_config$'
    why: 'a base diameter that is not in the diameter series accepted'
  - id: S02
    file: study/rules/common.smk
    original: "    if not math.isclose(D_PARTICLE, scene_d, rel_tol=1e-12):\n"
    replacement: "    if False:\n"
    build: []
    ctest: '^pipeline_bad_config$'
    why: 'a particle_diameter_m other than the scenes'' sphere diameter accepted (the cases'' D/d not what they are called)'
  - id: S03
    file: study/rules/common.smk
    original: "if not any(math.isclose(mu, BASE_FRICTION) for mu in P[\"frictions\"]):\n"
    replacement: "if False:\n"
    build: []
    ctest: '^pipeline_bad_config$'
    why: 'a friction series without the base friction accepted (the base case run in it unlisted)'
  - id: S04
    file: study/rules/common.smk
    original: "        if name in made_by:\n            raise ValueError(\n                f\"{SOURCES.prefix(key, made_by[name][1])}{entry} makes case"
    replacement: "        if False:\n            raise ValueError(\n                f\"{SOURCES.prefix(key, made_by[name][1])}{entry} makes case"
    build: []
    ctest: '^pipeline_bad_config$'
    why: 'two entries that print as one case name made one case, the second replacing the first'
  - id: S05
    file: study/rules/common.smk
    original: "        if fmt_mu(mu) == fmt_mu(BASE_FRICTION):\n"
    replacement: "        if False:\n"
    build: []
    ctest: '^pipeline_bad_config$'
    why: 'a friction that prints as the base''s run as a second base case under another name'
  - id: S06
    file: study/rules/common.smk
    original: "        if mu == BASE_FRICTION:\n"
    replacement: "        if math.isclose(mu, BASE_FRICTION):\n"
    build: []
    ctest: '^pipeline_bad_config$'
    why: 'a friction within 1e-9 of the base''s taken for the base case (its case ran the scene''s 0.3)'
  - id: S07
    file: study/rules/common.smk
    original: "    if deep_n <= base_n:\n"
    replacement: "    if deep_n < base_n:\n"
    build: []
    ctest: '^pipeline_bad_config$'
    why: 'a deep fill exactly as deep as the base case run and called deep'
  - id: S08
    file: study/rules/common.smk
    original: "if TP[\"repeats\"] > len(config[\"seeds\"]):\n"
    replacement: "if False:\n"
    build: []
    ctest: '^pipeline_bad_config$'
    why: 'more trade repeats than seeds run as fewer repeats without a word'
  - id: S09
    file: study/rules/common.smk
    original: "if not math.isclose(_scene_wall_friction, float(BASE_FRICTION)):\n"
    replacement: "if False:\n"
    build: []
    ctest: '^pipeline_scene_edits$'
    why: 'a scene wall friction apart from the particles'' accepted, and overridden by the case''s in every run'
  - id: S10
    file: study/rules/common.smk
    original: "        if kept < MIN_PROFILE_SLABS:\n"
    replacement: "        if kept < MIN_PROFILE_SLABS - 1:\n"
    build: []
    ctest: '^pipeline_bad_config$'
    why: 'a fill that leaves janssen-fit one slab fewer than it fits run to the end and refused by the fitter after every simulation'
  - id: S11
    file: study/rules/common.smk
    original: "if ref_v is not None and knob != \"repeats\" and ("
    replacement: "if False and ("
    build: []
    ctest: '^pipeline_bad_config$'
    why: 'a trade knob at the reference''s own value run as a case and judged "safe", saving nothing'
