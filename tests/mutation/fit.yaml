# The fitter and verdict audit (docs/fit.md's mutation audit): one-edit mutants of src/fit (criteria, the
# selection threshold, the profile interval's F level, the repeat summary, the trends' degrees of freedom,
# Welch quantile and chi2/nu scaling, the k(s) verdict, the majority, overshoot and agreement rules, the
# extrapolation mark) and of study/scripts/claims.py's verdict rules and thresholds. Replayed by
# tests/mutation/run.py (its docstring gives the keys).
audit: fit
mutants:
  - id: F01
    file: src/fit/fit.cpp
    original: 's.aicc = s.aic + 2.0 * k * (k + 1.0) / (n - k - 1.0);'
    replacement: 's.aicc = s.aic + 2.0 * k * (k + 1.0) / (n - k);'
    build: [fit_tests]
    ctest: 'FitStatistics\.AICcAddsTheSmallSampleTermWorkedOutByHand'
    why: 'AICc''s correction over n - K instead of n - K - 1'
  - id: F02
    file: src/fit/fit.cpp
    original: 'if (s.n_points > n_free) s.residual_variance = ssr / (n - static_cast<double>(n_free));'
    replacement: 'if (s.n_points > n_free) s.residual_variance = ssr / n;'
    build: [fit_tests]
    ctest: 'FitStatistics\.'
    why: 'the residual variance over n, not its degrees of freedom n - p'
  - id: F03
    file: src/fit/fit.cpp
    original: 's.aic = log_likelihood_term + 2.0 * k;'
    replacement: 's.aic = log_likelihood_term + k;'
    build: [fit_tests]
    ctest: 'FitStatistics\.KnownResidualsGiveTheTextbookCriteria'
    why: 'a factor 2 dropped from AIC''s penalty'
  - id: F04
    file: src/fit/fit.cpp
    original: 's.bic = log_likelihood_term + k * std::log(n);'
    replacement: 's.bic = log_likelihood_term + 2.0 * k;'
    build: [fit_tests]
    ctest: 'FitStatistics\.KnownResidualsGiveTheTextbookCriteria'
    why: 'BIC given AIC''s penalty'
  - id: F05
    file: src/fit/fit.cpp
    original: 'fit.extrapolated = fit.saturation_stress_Pa.value > (1.0 + extrapolation_margin) * fit.max_measured_stress_Pa;'
    replacement: 'fit.extrapolated = fit.saturation_stress_Pa.value > (1.0 + 2 * extrapolation_margin) * fit.max_measured_stress_Pa;'
    build: [fit_tests]
    ctest: 'Extrapolation\.TheMarkStartsTwentyPercentAboveTheDeepestStress'
    why: 'the 20 % extrapolation margin moved to 40 %'
  - id: F06
    file: src/fit/fit.cpp
    original: 'return gsl_cdf_fdist_Pinv(0.95, 1.0, static_cast<double>(n_points - n_free));'
    replacement: 'return gsl_cdf_fdist_Pinv(0.90, 1.0, static_cast<double>(n_points - n_free));'
    build: [fit_tests]
    ctest: 'ProfileInterval\.EndsSitOnTheThreshold'
    why: 'the profile interval''s F level 90 % instead of 95 %'
  - id: F07
    file: src/fit/fit.cpp
    original: 'ell > 2.0 * fit.decay_length_m.std_error;  // false when NaN'
    replacement: 'ell > 1.0 * fit.decay_length_m.std_error;  // false when NaN'
    build: [fit_tests]
    ctest: 'StressRatioResolved\.ADecayIsResolvedOnlyBeyondTwoStandardErrors'
    why: 'a k(s) decay resolved at 1 s.e. instead of 2'
  - id: F08
    file: src/fit/fit.cpp
    original: 'sel.modified_justified = sel.delta > threshold;  // false when NaN'
    replacement: 'sel.modified_justified = sel.delta >= threshold;  // false when NaN'
    build: [fit_tests]
    ctest: 'ModelSelection\.ADeltaEqualToTheThresholdIsNotMoreThanIt'
    why: '`>=` for `>`: a selection delta equal to the threshold counted as justified'
  - id: F09
    file: src/fit/fit.cpp
    original: 'fit.lambda_m.value < 1e3 * z_max && fit.lambda_determined;  // false when NaN'
    replacement: 'fit.lambda_determined;  // false when NaN'
    build: [fit_tests]
    ctest: 'LambdaUsable\.|LambdaDetermined\.|LambdaResolved\.|ProgramAnalyses\.ALambdaFarBeyondTheDataIsNotResolved'
    why: 'lambda_usable''s bound lambda < 10^3 z_max dropped'
    equivalent: 'lambda_determined already needs a deficit of at least 0.10, and every model''s deficit is at most z_max/lambda, so lambda <= 10 z_max (docs/fit.md''s mutation audit)'
  - id: F10
    file: src/fit/repeats.cpp
    original: 's.t_quantile = gsl_cdf_tdist_Pinv(0.975, static_cast<double>(s.n - 1));'
    replacement: 's.t_quantile = gsl_cdf_tdist_Pinv(0.975, static_cast<double>(s.n));'
    build: [fit_tests]
    ctest: 'RepeatSummary\.FourRepeatsGiveStudentsIntervalWithThreeDegreesOfFreedom'
    why: 'the repeats'' t quantile with n degrees of freedom instead of n - 1'
  - id: F11
    file: src/fit/repeats.cpp
    original: 's.std_error = s.sd / std::sqrt(static_cast<double>(s.n));'
    replacement: 's.std_error = s.sd / std::sqrt(static_cast<double>(s.n - 1));'
    build: [fit_tests]
    ctest: 'RepeatSummary\.FourRepeatsGiveStudentsIntervalWithThreeDegreesOfFreedom'
    why: 'the standard error over sqrt(n - 1)'
  - id: F12
    file: src/fit/repeats.cpp
    original: 'return s.has_error() && s.mean - s.half_width_95 > threshold;'
    replacement: 'return s.has_error() && s.mean > threshold;'
    build: [fit_tests]
    ctest: 'RepeatSummary\.SignificantlyAboveOrBelowNeedsTheWholeIntervalOnThatSide'
    why: 'a dropped term: "significantly above" (lambda and the k(s) decay against 0) judged on the mean, not its interval (survived the case-summary tests; killed by the test written for it)'
  - id: F13
    file: src/fit/case_analysis.cpp
    original: 'bool majority(std::size_t count, std::size_t n) { return 2 * count > n; }'
    replacement: 'bool majority(std::size_t count, std::size_t n) { return 2 * count >= n; }'
    build: [fit_tests]
    ctest: 'CaseSummary\.OneRepeatOfTwoIsNotAMajority|CaseSummary\.TwoRepeatsOfFourAreNoMajorityAndThreeAre'
    why: 'a tie counted as a majority'
  - id: F14
    file: src/fit/case_analysis.cpp
    original: 'const bool a = std::fabs(d) <= hw;'
    replacement: 'const bool a = std::fabs(d) <= 2 * hw;'
    build: [fit_tests]
    ctest: 'BottomVsInternal\.ABatchAgreesWhenItsIntervalContainsZero'
    why: 'a batch agreeing within twice its half-width'
  - id: F15
    file: src/fit/study.cpp
    original: 'sum_sq += v * v / static_cast<double>(n[i] - 1);'
    replacement: 'sum_sq += v * v / static_cast<double>(n[i]);'
    build: [fit_tests]
    ctest: 'TrendCoverage\.TwoCasesOfTwoRepeatsTakeStudentsTWithTwoDegreesOfFreedom'
    why: 'the Welch-Satterthwaite degrees of freedom with n_i instead of n_i - 1'
  - id: F16
    file: src/fit/study.cpp
    original: 'const double scale = std::isfinite(reduced) ? std::max(1.0, reduced) : 1.0;'
    replacement: 'const double scale = 1.0;'
    build: [fit_tests]
    ctest: 'ProgramStudy\.TrendCovarianceIsScaledByReducedChiSquare'
    why: 'the trend covariance never scaled by chi2/nu'
  - id: F17
    file: src/fit/study.cpp
    original: 'const std::size_t dof = x.size() - 2;'
    replacement: 'const std::size_t dof = x.size() - 1;'
    build: [fit_tests]
    ctest: 'TrendCoverage\.ThreeScatteredCasesLeaveOneDegreeOfFreedom'
    why: 'the trend''s degrees of freedom points - 1 instead of points - 2 (survived ProgramStudy.TrendCovarianceIsScaledByReducedChiSquare, which reads the scale it checks from the output; killed by the test written for it)'
  - id: F18
    file: src/fit/study.cpp
    original: 'p.y.std_error > 0.0 && p.repeats >= 2) {'
    replacement: 'p.y.std_error > 0.0) {'
    build: [fit_tests]
    ctest: 'TrendLeftOut\.NotResolvedAndOneRepeatCasesAreNamedAndNotFitted'
    why: 'a trend point''s "at least two repeats" dropped. Argued equivalent in session 28 (a case value with a finite standard error has n >= 2, repeats.cpp), but a case summary without its repeat count reads n = 0 (study.cpp, /over_repeats/n_repeats) with its error, and the test holds such a point out ("fewer than two repeats"): not equivalent'
  - id: F22
    file: src/fit/repeats.cpp
    original: '  const double u = std::hypot(s.std_error, u_q);'
    replacement: '  const double u = s.std_error + 0.0 * u_q;'
    build: [fit_tests]
    ctest: 'QuantitiesOnAGrid\.TheIntervalIsNeverNarrowerThanTheGridItIsReadOn|ProgramAnalyses\.TheHydrostaticExtentIsTheLawsToOneSlab'
    why: 'the hydrostatic extent''s slab resolution left out of its uncertainty: repeats that end in one slab get an interval a fraction of a slab wide (session 29, docs/fit.md "Quantities read on a grid")'
  - id: F23
    file: src/fit/study.cpp
    original: 'return lambda_usable ? p.at(q).at("value").raw() : json(nullptr);'
    replacement: 'return true ? p.at(q).at("value").raw() : json(nullptr);'
    build: [fit_tests]
    ctest: 'ProgramStudy\.APooledLambdaThatIsNotUsableGivesNoPooledEstimates'
    why: 'study.json''s pooled sigma_sat, lambda and k given where the pooled fit''s lambda is not usable (session 29)'
  - id: P01
    file: study/scripts/claims.py
    original: "AGREEMENT_MAX_WIDTH = 0.2\n"
    replacement: "AGREEMENT_MAX_WIDTH = 0.4\n"
    python: tests/claims/test_claims.py
    k: Agreement
    why: 'the agreement rule''s 20 % width limit doubled'
  - id: P02
    file: study/scripts/claims.py
    original: 'abs(bottom_ratio - 1) < 0.01'
    replacement: 'abs(bottom_ratio - 1) < 0.05'
    python: tests/claims/test_claims.py
    k: Validations
    why: 'the periodic check''s 1 % bottom tolerance widened to 5 %'
  - id: P03
    file: study/scripts/claims.py
    original: 'abs(slope_ratio - 1) < 0.05'
    replacement: 'abs(slope_ratio - 1) < 0.10'
    python: tests/claims/test_claims.py
    k: Validations
    why: 'the periodic check''s 5 % slope tolerance widened to 10 %'
  - id: P04
    file: study/scripts/claims.py
    original: "    if 2 * holding > n:\n"
    replacement: "    if 2 * holding >= n:\n"
    python: tests/claims/test_claims.py
    k: [Majority, Saturation]
    why: 'a tie of the cases counted as holding'
  - id: P05
    file: study/scripts/claims.py
    original: "    if 2 * (holding + unresolved) <= n:\n"
    replacement: "    if 2 * (holding + unresolved) < n:\n"
    python: tests/claims/test_claims.py
    k: [Majority, Saturation]
    why: '`<` for `<=`: a tie counted as not failing'
  - id: P06
    file: study/scripts/claims.py
    original: "SATURATION_GAIN = 0.10\n"
    replacement: "SATURATION_GAIN = 0.40\n"
    python: tests/claims/test_claims.py
    k: Saturation
    why: 'the saturation threshold 10 % moved to 40 % (a hydrostatic fill gains 33 %)'
  - id: P07
    file: study/scripts/claims.py
    original: 'if 2 * profile_summary[m]["repeats_justified"] > n_repeats]'
    replacement: 'if 2 * profile_summary[m]["repeats_justified"] >= n_repeats]'
    python: tests/claims/test_claims.py
    k: Hydrostatic
    why: 'half the repeats counted as most in the hydrostatic rule''s selection'
  - id: P08
    file: study/scripts/claims.py
    original: 'if any(2 * profile_summary[m]["repeats_resolved"] > n_repeats for m in justified_models):'
    replacement: 'if any(2 * profile_summary[m]["repeats_resolved"] >= n_repeats for m in justified_models):'
    python: tests/claims/test_claims.py
    k: Hydrostatic
    why: 'l resolved in half the repeats counted as most'
  - id: P09
    file: study/scripts/claims.py
    original: "DECAY_DEPTH_FRACTION = 1.0 / 3.0\n"
    replacement: "DECAY_DEPTH_FRACTION = 1.0 / 2.0\n"
    python: tests/claims/test_claims.py
    k: KDecrease
    why: 'the k(s) decay allowed to half the profile instead of a third'
  - id: P10
    file: study/scripts/claims.py
    original: 'better = 2 * k_summary["repeats_exponential_better_than_line"] > n_repeats'
    replacement: 'better = 2 * k_summary["repeats_exponential_better_than_line"] >= n_repeats'
    python: tests/claims/test_claims.py
    k: KDecrease
    why: 'half the repeats better than a line counted as most'
  - id: P11
    file: study/scripts/claims.py
    original: "TREND_SIGNIFICANCE = 2.0\n"
    replacement: "TREND_SIGNIFICANCE = 1.0\n"
    python: tests/claims/test_claims.py
    k: Trend
    why: 'a trend''s sign counted at 1 s.e. instead of 2'
  - id: P12
    file: study/scripts/claims.py
    original: "    if z < -threshold:\n"
    replacement: "    if z < threshold:\n"
    python: tests/claims/test_claims.py
    k: Trend
    why: 'a sign: a slope inside its interval judged as failing'
  - id: P13
    file: study/scripts/claims.py
    original: "FORCE_FRACTION_SPREAD = 0.05\n"
    replacement: "FORCE_FRACTION_SPREAD = 0.10\n"
    python: tests/claims/test_claims.py
    k: ContactForces
    why: 'the contact-force rule''s spread limit 0.05 doubled'
  # Session 29, second round: the Python verdict code the hand audit covered beside claims.py (the record's
  # Janssen checks, the trade's verdict rule, check_reproduction.py's calibration).
  - id: J01
    file: study/scripts/janssen_checks.py
    original: "SIGMAS = 2.0\n"
    replacement: "SIGMAS = 1.0\n"
    python: tests/reproduction/test_janssen_checks.py
    k: Proportional
    why: 'Janssen''s proportionality judged at 1 s.e. instead of 2'
  - id: J02
    file: study/scripts/janssen_checks.py
    original: "    if n < 3:\n"
    replacement: "    if n < 2:\n"
    python: tests/reproduction/test_janssen_checks.py
    k: Proportional
    why: 'a line through two cases taken as a test of its intercept'
  - id: J03
    file: study/scripts/janssen_checks.py
    original: "    if abs(intercept) > q_intercept * intercept_se:\n"
    replacement: "    if False:\n"
    python: tests/reproduction/test_janssen_checks.py
    k: Proportional
    why: 'a dropped condition: a line that misses the origin counted as proportional'
  - id: J04
    file: study/scripts/janssen_checks.py
    original: "return max(SIGMAS, q) if isinstance(q, (int, float))"
    replacement: "return SIGMAS if isinstance(q, (int, float))"
    python: tests/reproduction/test_janssen_checks.py
    k: Proportional
    why: 'the fit''s Student quantile ignored: a slope resolved at 2.1 s.e. where t(0.975, 2) = 4.30'
  - id: J05
    file: study/scripts/janssen_checks.py
    original: "HOLDS if all(v == HOLDS for v in verdicts)"
    replacement: "HOLDS if any(v == HOLDS for v in verdicts)"
    python: tests/reproduction/test_janssen_checks.py
    k: ProportionalOnEveryEstimate
    why: 'the proportionality held where one estimate holds and another cannot decide'
  - id: J06
    file: study/scripts/janssen_checks.py
    original: "        ok = abs(d) <= t95 * sd\n"
    replacement: "        ok = abs(d) <= 2 * t95 * sd\n"
    python: tests/reproduction/test_janssen_checks.py
    k: KAgreement
    why: 'k_fit and k_wall agreeing within twice their interval'
  - id: J07
    file: study/scripts/janssen_checks.py
    original: "    if agree > disagree:\n"
    replacement: "    if agree >= disagree:\n"
    python: tests/reproduction/test_janssen_checks.py
    k: KAgreement
    why: 'a tie of agreeing and disagreeing cases counted as holding'
  - id: C01
    file: study/scripts/check_reproduction.py
    original: 'row["t_crit"] = float(stats.t.ppf(1 - alpha / (2 * m), row["dof"]))'
    replacement: 'row["t_crit"] = float(stats.t.ppf(1 - alpha / 2, row["dof"]))'
    python: tests/pipeline/test_check_reproduction.py
    k: RuleCalibration
    why: 'the Bonferroni division by M dropped from the value test: a rerun of the same physics fails more often than alpha'
  - id: C02
    file: study/scripts/check_reproduction.py
    original: 'se = max(p["s"] * math.sqrt(1 / len(xs) + 1 / len(ys)), floor)'
    replacement: 'se = max(p["s"] * math.sqrt(1 / len(xs)), floor)'
    python: tests/pipeline/test_check_reproduction.py
    k: RuleCalibration
    why: 'a dropped term: the standard error of the difference without the new run''s 1/m'
  - id: C03
    file: study/scripts/check_reproduction.py
    original: "        dof += len(xs) - 1\n"
    replacement: "        dof += len(xs)\n"
    python: tests/pipeline/test_check_reproduction.py
    k: RuleCalibration
    why: 'the pooled scatter''s degrees of freedom n instead of n - 1 per case'
  - id: C04
    file: study/scripts/check_reproduction.py
    original: 'row["failed"] = not (row["f_low"] <= row["f"] <= row["f_high"])'
    replacement: 'row["failed"] = not (row["f"] <= row["f_high"])'
    python: tests/pipeline/test_check_reproduction.py
    k: RuleCalibration
    why: 'the scatter''s F test one-sided: a rerun whose repeats do not scatter (identical) passes'
  - id: T01
    file: study/scripts/trade_table.py
    original: "TAIL = (1 - CONFIDENCE) / 2\n"
    replacement: "TAIL = 1 - CONFIDENCE\n"
    build: []
    ctest: '^pipeline_trade_table$'
    why: 'each end of the trade''s 95 % interval a 95 % bound instead of 97.5 % (a 90 % interval)'
  - id: T02
    file: study/scripts/trade_table.py
    original: "(a ** 2 / (n_c - 1) + b ** 2 / (n_r - 1))"
    replacement: "(a ** 2 / n_c + b ** 2 / (n_r - 1))"
    build: []
    ctest: '^pipeline_trade_table$'
    why: 'Welch-Satterthwaite degrees of freedom with n_c instead of n_c - 1'
  - id: T03
    file: study/scripts/trade_table.py
    original: 'np.where(p > 1 - TAIL, "not safe", "not resolved")'
    replacement: 'np.where(p > 0.5, "not safe", "not resolved")'
    build: []
    ctest: '^pipeline_trade_table$'
    why: '"not safe" given where the interval still reaches below the threshold (the former point rule''s side)'
  - id: F19
    file: src/fit/case_analysis.cpp
    original: '  if (ci[0].get<double>() > line) return "detected";'
    replacement: '  if (ci[1].get<double>() > line) return "detected";'
    build: [fit_tests]
    ctest: 'OvershootVerdict\.|ProgramAnalyses\.Overshoot'
    why: 'an overshoot detected where the interval''s upper end passes the line, not its lower end'
  - id: F20
    file: src/fit/case_analysis.cpp
    original: '  const double line = 1.0 + overshoot_tolerance;'
    replacement: '  const double line = 1.0;'
    build: [fit_tests]
    ctest: 'OvershootVerdict\.|ProgramAnalyses\.Overshoot|ProgramAnalyses\.ScreeningMass'
    why: 'a dropped term: the overshoot line M_app/M_fill = 1 without its tolerance'
  - id: F21
    file: src/fit/case_analysis.cpp
    original: '  if (status == "ok") upper = number_or_nan(gain.at("ci95").at(1));'
    replacement: '  if (status == "ok") upper = number_or_nan(gain.at("ci95").at(0));'
    build: [fit_tests]
    ctest: 'PlateauSummary\.IsResolvedOnlyWhereTheGainsUpperEndIsBelowTheThreshold'
    why: 'the measured plateau judged on the lower end of the last-third gain''s interval, not its upper end (survived ProgramAnalyses.* and CaseSummary.*, whose gains lie wholly on one side of the threshold; killed by the test written for it)'
  # Session 30: the marks of janssen-fit study's tables (src/fit/study.cpp): n.r., (1), the extrapolation's dagger
  # and the double dagger of an l at a measured depth with its footnote.
  - id: F24
    file: src/fit/study.cpp
    original: '  if (status == "not resolved") return "n.r.";'
    replacement: '  if (status == "not resolved") return "--";'
    build: [fit_tests]
    ctest: 'ProgramStudy\.TrendsTablesAndMacros|ProgramStudy\.TheExtrapolationDaggerMarksOnlyAValue|CovarianceFailure\.'
    why: 'a summary the repeats do not resolve printed "--" (no estimate at all), not n.r.'
  - id: F25
    file: src/fit/study.cpp
    original: '  if (status == "one repeat") return latex::significant(e.value * scale, 3) + "\\,(1)";'
    replacement: '  if (status == "one repeat") return latex::significant(e.value * scale, 3);'
    build: [fit_tests]
    ctest: 'CovarianceFailure\.|ProgramStudy\.'
    why: 'a one-repeat value printed without its (1), as if it were a mean with no error'
  - id: F26
    file: src/fit/study.cpp
    original: '(has_value && f.at("extrapolated").flag() ? "$^\\dagger$" : "")'
    replacement: '(f.at("extrapolated").flag() ? "$^\\dagger$" : "")'
    build: [fit_tests]
    ctest: 'ProgramStudy\.TheExtrapolationDaggerMarksOnlyAValue'
    why: 'the extrapolation dagger set on a sigma_sat that is not resolved ("n.r.$^\dagger$")'
  - id: F27
    file: src/fit/study.cpp
    original: '(has_value && f.at("extrapolated").flag() ? "$^\\dagger$" : "")'
    replacement: '(has_value ? "$^\\dagger$" : "")'
    build: [fit_tests]
    ctest: 'ProgramStudy\.TheExtrapolationDaggerMarksOnlyAValue'
    why: 'every sigma_sat value marked as an extrapolation (survived ProgramStudy.*, none of which read an unmarked value''s cell, until TheExtrapolationDaggerMarksOnlyAValue read one)'
  - id: F28
    file: src/fit/study.cpp
    original: 'return "\\ensuremath{" + value_and_hull(s, scale) + pinned_mark + "}";'
    replacement: 'return "\\ensuremath{" + value_and_hull(s, scale) + "}";'
    build: [fit_tests]
    ctest: 'ProgramStudy\.AnLOnAMeasuredDepthIsMarkedInTheModifiedTableAndItsMacros'
    why: 'an l at a measured depth (mean and hull, no s.e.) printed without its double dagger'
  - id: F29
    file: src/fit/study.cpp
    original: "  if (any_pinned)\n"
    replacement: "  if (true)\n"
    build: [fit_tests]
    ctest: 'ProgramStudy\.AnLOnAMeasuredDepthIsMarkedInTheModifiedTableAndItsMacros'
    why: 'the double dagger''s footnote printed under a table where no cell carries the mark'
  # Session 31: the hand audit's rules that docs/fit.md named as not listed: the covariance's scaling and the
  # propagated errors of one fit, the k(s) fit's bounds, the surface slabs' drop, k_inf of an unresolved decay at
  # the slab bound and the case's l where any repeat resolves it.
  - id: F30
    file: src/fit/fit.cpp
    original: 'out.cov[i][j] = out.cov[j][i] = c * scaled_variance * params[i].scale * params[j].scale;'
    replacement: 'out.cov[i][j] = out.cov[j][i] = c * params[i].scale * params[j].scale;'
    build: [fit_tests]
    ctest: 'Coverage\.|DerivedCoverage\.'
    why: 'a fit''s covariance not scaled by the residual variance SSR / (n - p): (J^T J)^-1 of unit residuals, whatever the noise'
  - id: F31
    file: src/fit/fit.cpp
    original: 'for (std::size_t j = 0; j < max_parameters; ++j) var += gradient[i] * s.cov[i][j] * gradient[j];'
    replacement: 'for (std::size_t j = 0; j < max_parameters; ++j) var += i == j ? gradient[i] * s.cov[i][j] * gradient[j] : 0.0;'
    build: [fit_tests]
    ctest: 'DerivedCoverage\.'
    why: 'a propagated error without the covariances: sqrt(g^T diag(C) g) for sqrt(g^T C g)'
  - id: F32
    file: src/fit/fit.cpp
    original: 'const double ell_min = std::max(1e-4 * z_max, min_decay_length_m > 0.0 ? min_decay_length_m : 0.0);'
    replacement: 'const double ell_min = 1e-4 * z_max;'
    build: [fit_tests]
    ctest: 'StressRatioBound\.|StressRatioDecayShorterThanSpacing\.|ProgramAnalyses\.OffsetSurfaceHeightsKeepTheDecayBound'
    why: 'the k(s) decay length''s lower bound not the slab height: a decay shorter than a slab fitted as if measured'
  - id: F33
    file: src/fit/fit.cpp
    original: 'params[i_k_inf] = {start[i_k_inf], 0.0, HUGE_VAL, false, k_scale};'
    replacement: 'params[i_k_inf] = {start[i_k_inf], -HUGE_VAL, HUGE_VAL, false, k_scale};'
    build: [fit_tests]
    ctest: 'StressRatioBound\.KInfIsBoundedAtZeroAndFlagged'
    why: 'k_inf''s bound 0 dropped: a negative stress ratio fitted'
  - id: F34
    file: src/fit/case_analysis.cpp
    original: '    if (depth[k] <= min_depth || !std::isfinite(value[k]) || !slab_has_estimate(p, k)) continue;'
    replacement: '    if (!std::isfinite(value[k]) || !slab_has_estimate(p, k)) continue;'
    build: [fit_tests]
    ctest: 'ProgramAnalyses\.MinProfileDepthDefaultsToTwoDiameters'
    why: 'the surface slabs (depth <= --min-profile-depth) kept in the profile and k(s) fits'
  - id: F35
    file: src/fit/case_analysis.cpp
    original: '      if (at_slab_bound == n && k_inf_at_bound == 0) s["k_inf"]'
    replacement: '      if (2 * at_slab_bound > n && k_inf_at_bound == 0) s["k_inf"]'
    build: [fit_tests]
    ctest: 'CaseSummary\.KInfOfAnUnresolvedDecayNeedsEveryRepeatAtTheSlabBound'
    why: 'k_inf of an unresolved decay kept where most, not all, repeats'' decays sit at the slab bound'
  - id: F36
    file: src/fit/case_analysis.cpp
    original: '      s["hydrostatic_depth_m"] = majority(resolved, n) ? summary_over_repeats('
    replacement: '      s["hydrostatic_depth_m"] = resolved > 0 ? summary_over_repeats('
    build: [fit_tests]
    ctest: 'CaseSummary\.TwoRepeatsOfFourAreNoMajorityAndThreeAre'
    why: 'the case''s l given as a number where any repeat resolves it (its status still the majority''s)'
