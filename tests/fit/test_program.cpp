// The janssen-fit program on synthetic run files written with janssen_h5 exactly as docs/run-file.md
// describes them: good files are fitted, bad ones give exit code 1 and a message naming the file and the
// missing item. Then the study step on several cases.
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <tuple>

#include <gsl/gsl_cdf.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "h5file.hpp"
#include "latex.hpp"
#include "repeats.hpp"
#include "run_file.hpp"
#include "study.hpp"
#include "synthetic.hpp"

namespace {

using nlohmann::json;
using synthetic::RunFileSpec;

json read_json(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

std::string write_run(const std::string& dir, const std::string& name, const RunFileSpec& spec) {
  const std::string path = dir + "/" + name + ".h5";
  synthetic::write_run_file(path, spec);
  return path;
}

// Three repeats of one silo (seeds 1 to 3, files NAME1.h5 to NAME3.h5 in dir): `janssen-fit case`'s arguments for them.
std::vector<std::string> three_repeat_case_args(const std::string& dir, const std::string& name, RunFileSpec spec) {
  std::vector<std::string> args{"case", "--name", name, "--out", dir + "/out"};
  for (unsigned long seed = 1; seed <= 3; ++seed) {
    spec.seed = seed;
    args.push_back(write_run(dir, name + std::to_string(seed), spec));
  }
  return args;
}

// |estimate - truth| <= 4 standard errors: a correct fit fails this with probability 6e-5 per check.
void expect_within_errors(const json& estimate, double truth, const std::string& what) {
  const double value = estimate.at("value").get<double>(), se = estimate.at("std_error").get<double>();
  EXPECT_GT(se, 0.0) << what;
  EXPECT_LE(std::fabs(value - truth), 4.0 * se) << what << ": " << value << " +- " << se << ", truth " << truth;
}

class ProgramCase : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = synthetic::temporary_directory("case");
    spec.hydrostatic_depth_m = 0.75 * spec.silo.diameter_m;  // docs/physics.md §5.2: l ~ 0.5-1 D
    for (unsigned long seed = 1; seed <= 3; ++seed) {
      spec.seed = seed;
      runs.push_back(write_run(dir, "repeat" + std::to_string(seed), spec));
    }
  }
  std::vector<std::string> case_args(const std::string& name, std::vector<std::string> extra = {}) const {
    std::vector<std::string> args{"case", "--name", name, "--out", dir + "/out"};
    args.insert(args.end(), extra.begin(), extra.end());
    args.insert(args.end(), runs.begin(), runs.end());
    return args;
  }
  // runs[0] beside a run of gravity 9.5 m/s^2 (runs[0]: 9.81) under `seed`: exit 1, the message naming the
  // attribute, both values and both files. Returns the program's standard error.
  std::string refused_other_gravity(unsigned long seed, const std::string& name) const {
    RunFileSpec other = spec;
    other.seed = seed;
    other.silo.gravity_m_s2 = 9.5;
    const std::string path = write_run(dir, name, other);
    const auto r = synthetic::run_program({"case", "--name", name, "--out", dir + "/out", runs[0], path});
    EXPECT_EQ(r.exit_code, 1) << r.standard_error;
    EXPECT_NE(r.standard_error.find(path + ": attribute 'gravity_m_s2' on '/material' is 9.5, but 9.81 in " + runs[0]),
              std::string::npos)
        << r.standard_error;
    return r.standard_error;
  }
  std::string dir;
  RunFileSpec spec;
  std::vector<std::string> runs;
};

TEST_F(ProgramCase, FitsSchemaConformingRunFiles) {
  const auto r = synthetic::run_program(case_args("D20_mu0.3"));
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  const json j = read_json(dir + "/out/D20_mu0.3.json");
  EXPECT_EQ(j.at("schema"), "janssen-fit/case/1");
  EXPECT_EQ(j.at("repeats").size(), 3u);
  EXPECT_EQ(j.at("settings").at("profile_assignment"), "branch");
  EXPECT_TRUE(j.at("converged").get<bool>());
  const double l = spec.hydrostatic_depth_m, lambda = spec.silo.lambda();
  for (const char* source : {"bottom", "profile"}) {
    const json& fits = j.at("pooled").at("fits").at(source);
    const json& hydro = fits.at("modified_hydrostatic").at("estimates");
    expect_within_errors(hydro.at("hydrostatic_depth_m"), l, std::string(source) + " l");
    expect_within_errors(hydro.at("lambda_m"), lambda, std::string(source) + " lambda");
    expect_within_errors(hydro.at("janssen_k"), spec.silo.janssen_k, std::string(source) + " k");
    expect_within_errors(hydro.at("saturation_stress_Pa"), spec.silo.gamma() * lambda, std::string(source) + " sigma_sat");
    // The profile-likelihood interval of l (docs/fit.md, "Profile-likelihood interval of l"): each modified model's,
    // beside its estimates, with each end a number inside [0, z_max] that brackets l's estimate, or null where it
    // reaches the bound; l resolved exactly where the lower end closes above 0 (and l lies below the first depth).
    for (const char* model : {"modified_hydrostatic", "modified_slope"}) {
    const std::string where = std::string(source) + " " + model;
    const json& m = fits.at(model);
    const json& profile = m.at("profile_interval_95").at("hydrostatic_depth_m");
    EXPECT_EQ(profile.at("method"), "profile likelihood: (n-p)(SSR_p/SSR_min - 1) <= F(1, n-p; 0.95)") << where;
    const json& statistics = m.at("statistics");
    const double dof = statistics.at("n_points").get<double>() - statistics.at("n_free_parameters").get<double>();
    EXPECT_NEAR(profile.at("threshold").get<double>(), gsl_cdf_fdist_Pinv(0.95, 1.0, dof), 1e-9) << where;
    const double l_hat = m.at("estimates").at("hydrostatic_depth_m").at("value").get<double>();
    const double z_max = profile.at("bounds").at(1).get<double>();
    EXPECT_EQ(profile.at("bounds").at(0).get<double>(), 0.0) << where;
    EXPECT_EQ(profile.at("unconverged_solves"), 0) << where;
    EXPECT_GT(profile.at("profile_solves").get<int>(), 0) << where;
    for (const char* end : {"lower", "upper"}) {
      const std::string status = profile.at(std::string(end) + "_status");
      if (status == "reaches the bound") {
        EXPECT_TRUE(profile.at(end).is_null()) << where << " " << end;
        continue;
      }
      ASSERT_EQ(status, "closed") << where << " " << end;
      const double v = profile.at(end).get<double>();
      EXPECT_GE(v, 0.0) << where << " " << end;
      EXPECT_LE(v, z_max) << where << " " << end;
      if (std::string(end) == "lower") EXPECT_LT(v, l_hat) << where;
      else EXPECT_GT(v, l_hat) << where;
    }
    const bool lower_above_zero = profile.at("lower_status") == "closed" && profile.at("lower").get<double>() > 0.0;
    EXPECT_EQ(m.at("hydrostatic_depth_resolved").get<bool>(),
              lower_above_zero && l_hat > m.at("first_depth_m").get<double>()) << where;
    EXPECT_TRUE(m.at("hydrostatic_depth_beyond_two_se").is_boolean()) << where;
    // l on a measured depth: the flag agrees with the offset and the tolerance (fit.hpp measured_depth_tolerance).
    EXPECT_EQ(m.at("hydrostatic_depth_at_measured_depth").get<bool>(),
              m.at("hydrostatic_depth_offset_over_spacing").get<double>() <= janssen::fit::measured_depth_tolerance)
        << where;
    EXPECT_LE(std::fabs(m.at("hydrostatic_depth_nearest_measured_depth_m").get<double>() - l_hat), z_max) << where;
    }
    EXPECT_FALSE(fits.at("janssen").contains("profile_interval_95")) << source;
    EXPECT_FALSE(fits.at("janssen").contains("hydrostatic_depth_beyond_two_se")) << source;
    EXPECT_FALSE(fits.at("janssen").contains("hydrostatic_depth_at_measured_depth")) << source;
    EXPECT_EQ(hydro.at("hydrostatic_depth_m").size(), 2u) << source << ": estimates keep {value, std_error}";
    EXPECT_NE(fits.at("selection").at("preferred"), "janssen") << source;
    EXPECT_TRUE(fits.at("selection").at("modified_hydrostatic").at("justified").get<bool>()) << source;
  }
  const json& k_wall = j.at("pooled").at("fits").at("stress_ratio").at("k_wall").at("estimates");
  expect_within_errors(k_wall.at("k_inf"), synthetic::k_wall_inf, "k_wall k_inf");
  expect_within_errors(k_wall.at("k_0"), synthetic::k_wall_0, "k_wall k_0");
  expect_within_errors(k_wall.at("decay_length_m"), synthetic::k_wall_decay_m, "k_wall decay length");
  // Mean and sd over repeats: three repeats, sd from GSL with n - 1.
  const json& rep = j.at("over_repeats").at("bottom").at("modified_hydrostatic").at("lambda_m");
  EXPECT_EQ(rep.at("n"), 3);
  EXPECT_GT(rep.at("sd").get<double>(), 0.0);
  // The fixed density comes from the measured packing fraction: rho_p phi g.
  EXPECT_NEAR(j.at("pooled").at("measured_weight_density_Pa_m").get<double>(), spec.silo.gamma(), 1e-9 * spec.silo.gamma());
}

TEST_F(ProgramCase, CentreAssignmentAndFreeDensityAreOptions) {
  const auto r = synthetic::run_program(case_args("centre", {"--assignment", "centre", "--density", "free"}));
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  const json j = read_json(dir + "/out/centre.json");
  EXPECT_EQ(j.at("settings").at("profile_assignment"), "centre");
  const json& bottom = j.at("pooled").at("fits").at("bottom").at("modified_hydrostatic");
  EXPECT_EQ(bottom.at("density"), "free");
  expect_within_errors(bottom.at("estimates").at("bulk_density_kg_m3"),
                       spec.silo.particle_density_kg_m3 * spec.silo.packing_fraction, "free rho_b");
}

TEST_F(ProgramCase, NonConvergenceIsReportedWithExitCode3) {
  const auto r = synthetic::run_program(case_args("capped", {"--max-iterations", "1"}));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.standard_error.find("did not converge"), std::string::npos) << r.standard_error;
  EXPECT_FALSE(read_json(dir + "/out/capped.json").at("converged").get<bool>());
}

// What `case` prints (docs/fit.md "What case prints"): every number on stdout is the case file's, to the 6
// significant digits it is printed with (relative 1e-5 covers the rounding; lambda in d = lambda_m / particle
// diameter).
void expect_printed(const std::string& text, const json& value, double scale, const std::string& what) {
  ASSERT_TRUE(value.is_number()) << what << ": the case file has no number";
  const double printed = std::stod(text), expected = value.get<double>() / scale;
  EXPECT_NEAR(printed, expected, 1e-5 * std::fabs(expected)) << what << ": printed " << text << ", the case file " << expected;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

const std::string number_re = "([-+0-9.eE]+|nan|inf)";

TEST_F(ProgramCase, CasePrintsTheFitsOfItsCaseFile) {
  spec.seed = 4;
  runs.push_back(write_run(dir, "repeat4", spec));
  const auto r = synthetic::run_program(case_args("printed"));
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  const json j = read_json(dir + "/out/printed.json");
  const double d = j.at("geometry").at("particle_diameter_m").get<double>();
  const auto lines = lines_of(r.standard_output);
  EXPECT_LE(lines.size(), 15u) << r.standard_output;
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back(), "janssen-fit: wrote " + dir + "/out/printed.json");
  const std::regex repeat_line("  repeat ([0-9]+) \\(([^,]+), seed ([0-9]+)\\): Janssen sigma_sat = " + number_re + " \\+- " +
                               number_re + " Pa(?: \\(extrapolated: [^)]*\\))?, lambda = " + number_re + " \\+- " + number_re +
                               " d.*; preferred ([a-z_]+)");
  std::size_t seen = 0;
  for (const std::string& line : lines) {
    std::smatch m;
    if (!std::regex_match(line, m, repeat_line)) continue;
    const std::size_t i = std::stoul(m[1]) - 1;
    ASSERT_LT(i, j.at("repeats").size()) << line;
    const json& rep = j.at("repeats")[i];
    EXPECT_EQ(m[2].str(), std::filesystem::path(rep.at("file").get<std::string>()).filename().string()) << line;
    EXPECT_EQ(std::stoul(m[3]), rep.at("seed").get<unsigned long>()) << line;
    const json& est = rep.at("fits").at("bottom").at("janssen").at("estimates");
    expect_printed(m[4], est.at("saturation_stress_Pa").at("value"), 1.0, line);
    expect_printed(m[5], est.at("saturation_stress_Pa").at("std_error"), 1.0, line);
    expect_printed(m[6], est.at("lambda_m").at("value"), d, line);
    expect_printed(m[7], est.at("lambda_m").at("std_error"), d, line);
    EXPECT_EQ(m[8].str(), rep.at("fits").at("bottom").at("selection").at("preferred").get<std::string>()) << line;
    ++seen;
  }
  EXPECT_EQ(seen, 4u) << r.standard_output;
  // The case's values, S over the four repeats: value +- std_error and the 95 % interval.
  const json& bottom = j.at("summary").at("bottom");
  const std::regex case_line("  case Janssen (sigma_sat|lambda): " + number_re + " \\+- " + number_re + " (Pa|d) \\(95 % CI \\[" +
                             number_re + ", " + number_re + "\\], 4 repeats\\)");
  std::size_t case_values = 0;
  for (const std::string& line : lines) {
    std::smatch m;
    if (!std::regex_match(line, m, case_line)) continue;
    const bool lambda = m[1] == "lambda";
    const json& s = bottom.at("janssen").at(lambda ? "lambda_m" : "saturation_stress_Pa");
    ASSERT_EQ(s.at("status"), "ok") << line;
    const double scale = lambda ? d : 1.0;
    expect_printed(m[2], s.at("value"), scale, line);
    expect_printed(m[3], s.at("std_error"), scale, line);
    expect_printed(m[5], s.at("ci95")[0], scale, line);
    expect_printed(m[6], s.at("ci95")[1], scale, line);
    ++case_values;
  }
  EXPECT_EQ(case_values, 2u) << r.standard_output;
  EXPECT_NE(r.standard_output.find("  case preferred model: " + bottom.at("preferred").get<std::string>() + "\n"), std::string::npos)
      << r.standard_output;
}

// A printed percentage (case_analysis.cpp percent_text: 3 significant digits) is the case file's share to its
// rounding: within half a unit of its third digit.
void expect_percent(const std::string& text, double fraction, const std::string& what) {
  const double printed = std::stod(text), expected = 100.0 * fraction;
  ASSERT_TRUE(std::isfinite(expected)) << what;
  const double unit = std::pow(10.0, std::floor(std::log10(std::fabs(printed))) - 2.0);
  EXPECT_LE(std::fabs(printed - expected), 0.5 * unit * (1.0 + 1e-9)) << what << ": printed " << text << " %, the case file "
                                                                       << expected << " %";
}

// A sigma_sat beyond the data is said to be so where it is printed (docs/fit.md "What case prints"): each repeat's
// extrapolated Janssen sigma_sat with how far it lies above that curve's largest measured stress (the mark's rule,
// fit.hpp extrapolation_margin) and that stress, and the case's with the repeats it holds in and how far it lies from
// the measured plateau (summary/saturation_estimates/janssen_over_plateau, paired by repeat) and the plateau, under
// the case's Janssen sigma_sat line. The data are the make demo silo's shape: hydrostatic down to l = 0.4 H, then
// flat (the law with l = lambda), whose Janssen fit puts sigma_sat some 38 % above the plateau it never reaches; the
// modified models fit the corner, so the preferred model's sigma_sat is the plateau and carries no mark.
TEST(ProgramCasePrints, AnExtrapolatedSigmaSatIsMarkedWithTheLargestStressAndThePlateau) {
  const std::string dir = synthetic::temporary_directory("extrapolated");
  RunFileSpec spec;
  spec.silo.janssen_k = spec.silo.diameter_m / (4.0 * spec.silo.wall_friction * 0.4 * spec.max_fill_m);  // lambda = 0.4 H
  spec.hydrostatic_depth_m = spec.silo.lambda();
  const auto r = synthetic::run_program(three_repeat_case_args(dir, "corner", spec));
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  const json j = read_json(dir + "/out/corner.json");
  const json& bottom = j.at("summary").at("bottom");
  const json& estimates = j.at("summary").at("saturation_estimates");
  // What the data must make of it (else the test shows nothing): every repeat's Janssen sigma_sat extrapolated, the
  // plateau resolved, a modified model preferred whose sigma_sat is not.
  ASSERT_EQ(bottom.at("janssen").at("repeats_extrapolated"), 3) << r.standard_output;
  ASSERT_EQ(estimates.at("plateau_stress_Pa").at("status"), "ok");
  ASSERT_EQ(estimates.at("janssen_over_plateau").at("status"), "ok");
  const std::string preferred = bottom.at("preferred").get<std::string>();
  ASSERT_NE(preferred, "janssen");
  ASSERT_EQ(bottom.at(preferred).at("repeats_extrapolated"), 0);
  ASSERT_EQ(bottom.at("preferred_saturation_stress_Pa").at("status"), "ok");

  const auto lines = lines_of(r.standard_output);
  const std::regex repeat_line("  repeat ([0-9]+) \\([^)]*\\): Janssen sigma_sat = " + number_re + " \\+- " + number_re +
                               " Pa \\(extrapolated: " + number_re + " % above the largest measured stress, " + number_re +
                               " Pa\\), lambda = .*");
  std::size_t repeats_marked = 0;
  for (const std::string& line : lines) {
    std::smatch m;
    if (!std::regex_match(line, m, repeat_line)) continue;
    const json& fit = j.at("repeats").at(std::stoul(m[1]) - 1).at("fits").at("bottom").at("janssen");
    const double sat = fit.at("estimates").at("saturation_stress_Pa").at("value").get<double>();
    const double measured = fit.at("saturation").at("max_measured_stress_Pa").get<double>();
    expect_printed(m[2], fit.at("estimates").at("saturation_stress_Pa").at("value"), 1.0, line);
    expect_percent(m[4], sat / measured - 1.0, line);
    EXPECT_GT(std::stod(m[4]), 20.0) << line << ": the mark's rule is sigma_sat more than 20 % above that stress";
    expect_printed(m[5], fit.at("saturation").at("max_measured_stress_Pa"), 1.0, line);
    ++repeats_marked;
  }
  EXPECT_EQ(repeats_marked, 3u) << r.standard_output;

  // The case's note: the line right under the case's Janssen sigma_sat, and the only one (the preferred model's
  // sigma_sat is no extrapolation).
  const std::regex note("    extrapolated in 3 of 3 repeats: " + number_re + " \\+- " + number_re +
                        " % above the measured plateau, " + number_re + " \\+- " + number_re + " Pa");
  std::size_t notes = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].find("extrapolated in") == std::string::npos) continue;
    ++notes;
    ASSERT_GT(i, 0u);
    EXPECT_EQ(lines[i - 1].rfind("  case Janssen sigma_sat: ", 0), 0u) << r.standard_output;
    std::smatch m;
    ASSERT_TRUE(std::regex_match(lines[i], m, note)) << lines[i];
    const json& over = estimates.at("janssen_over_plateau");
    expect_percent(m[1], over.at("value").get<double>(), lines[i]);
    expect_percent(m[2], over.at("std_error").get<double>(), lines[i]);
    expect_printed(m[3], estimates.at("plateau_stress_Pa").at("value"), 1.0, lines[i]);
    expect_printed(m[4], estimates.at("plateau_stress_Pa").at("std_error"), 1.0, lines[i]);
  }
  EXPECT_EQ(notes, 1u) << r.standard_output;
}

// A saturated fill (the Janssen law to 7.5 lambda: sigma_sat 0.06 % above the deepest stress, the last third's gain
// 0.6 %) carries no mark: nothing on stdout says "extrapolated", where the case file marks no repeat of any model.
TEST(ProgramCasePrints, ASaturatedFillCarriesNoExtrapolationMark) {
  const std::string dir = synthetic::temporary_directory("saturated");
  RunFileSpec spec;
  spec.max_fill_m = 7.5 * spec.silo.lambda();
  const auto r = synthetic::run_program(three_repeat_case_args(dir, "saturated", spec));
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  const json j = read_json(dir + "/out/saturated.json");
  const json& bottom = j.at("summary").at("bottom");
  for (const char* model : {"janssen", "modified_hydrostatic", "modified_slope"})
    ASSERT_EQ(bottom.at(model).at("repeats_extrapolated"), 0) << model;
  ASSERT_EQ(j.at("summary").at("saturation_estimates").at("plateau_stress_Pa").at("status"), "ok");
  ASSERT_GE(bottom.at("janssen").at("repeats_saturated"), 2);  // the fitter's own word: saturated
  EXPECT_EQ(r.standard_output.find("extrapolated"), std::string::npos) << r.standard_output;
  EXPECT_NE(r.standard_output.find("  case Janssen sigma_sat: "), std::string::npos) << r.standard_output;
}

// A fill far shallower than lambda (H = 0.05 lambda: hydrostatic throughout) leaves each repeat's Janssen lambda
// unusable, and with it sigma_sat = gamma lambda: the repeat line says both are not resolved before the fit's numbers
// (it printed "Janssen sigma_sat = 3.08778e+06 +- 1.79151e+09 Pa (extrapolated: 9.28e+05 % ...)" with only lambda
// marked, on a 600-sphere fill of D = 8 d), and never starts with the unresolved sigma_sat.
TEST(ProgramCasePrints, AnUnresolvedLambdaLeavesTheRepeatsSigmaSatNotResolvedToo) {
  const std::string dir = synthetic::temporary_directory("hydrostatic-fill");
  RunFileSpec spec;
  spec.max_fill_m = 0.05 * spec.silo.lambda();
  spec.noise_Pa = 0.02;  // the stresses of so shallow a fill are small: noise of 2 Pa made them negative
  const auto r = synthetic::run_program(three_repeat_case_args(dir, "shallow", spec));
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  const json j = read_json(dir + "/out/shallow.json");
  std::size_t unresolved = 0;
  for (const std::string& line : lines_of(r.standard_output)) {
    if (line.rfind("  repeat ", 0) != 0) continue;
    const json& fit = j.at("repeats").at(std::stoul(line.substr(9)) - 1).at("fits").at("bottom").at("janssen");
    ASSERT_FALSE(fit.at("lambda_usable").get<bool>()) << line << ": the data must leave lambda unresolved";
    EXPECT_NE(line.find("): Janssen sigma_sat and lambda not resolved (lambda not resolved; the fit's sigma_sat = "),
              std::string::npos)
        << line;
    EXPECT_EQ(line.find("): Janssen sigma_sat = "), std::string::npos) << line;
    ++unresolved;
  }
  EXPECT_EQ(unresolved, 3u) << r.standard_output;
}

// One repeat: the case's errors are not resolved (repeat-level uncertainties need two repeats), and it says so.
TEST_F(ProgramCase, CaseOfOneRepeatPrintsNotResolvedWithTheReason) {
  const auto r = synthetic::run_program({"case", "--name", "single", "--out", dir + "/out", runs[0]});
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  const json j = read_json(dir + "/out/single.json");
  const json& s = j.at("summary").at("bottom").at("janssen").at("saturation_stress_Pa");
  ASSERT_EQ(s.at("status"), "one repeat");
  std::smatch m;
  const std::regex line("  case Janssen sigma_sat: " + number_re +
                        " Pa \\(error not resolved: one repeat; repeat-level errors need two repeats\\)\n");
  ASSERT_TRUE(std::regex_search(r.standard_output, m, line)) << r.standard_output;
  expect_printed(m[1], s.at("value"), 1.0, m[0]);
  EXPECT_EQ(r.standard_output.find("+- nan"), std::string::npos) << r.standard_output;
  EXPECT_NE(r.standard_output.find("  case Janssen lambda: "), std::string::npos) << r.standard_output;
  for (const std::string& l : lines_of(r.standard_output)) {
    if (l.rfind("  case Janssen lambda: ", 0) == 0) {
      EXPECT_NE(l.find("not resolved"), std::string::npos) << l;
    }
  }
}

TEST_F(ProgramCase, QuietCasePrintsNothing) {
  const auto r = synthetic::run_program(case_args("quiet", {"--quiet"}));
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  EXPECT_EQ(r.standard_output, "");
  EXPECT_EQ(r.standard_error, "");
  EXPECT_EQ(read_json(dir + "/out/quiet.json").at("case"), "quiet");
}

// One run counted as two repeats would give sd = 0 and a zero-width interval: the same file given twice, or a
// copy of it (the same seed under another name), is refused, naming the files (and the seed).
TEST_F(ProgramCase, RepeatedRunIsRefused) {
  auto r = synthetic::run_program({"case", "--name", "dup", "--out", dir + "/out", runs[0], runs[1], runs[0]});
  EXPECT_EQ(r.exit_code, 1) << r.standard_error;
  EXPECT_NE(r.standard_error.find(runs[0] + ": given twice (run files 1 and 3"), std::string::npos) << r.standard_error;
  const std::string copy = dir + "/copy-of-repeat1.h5";
  std::filesystem::copy_file(runs[0], copy);
  r = synthetic::run_program({"case", "--name", "dup", "--out", dir + "/out", runs[0], copy});
  EXPECT_EQ(r.exit_code, 1) << r.standard_error;
  EXPECT_NE(r.standard_error.find(copy + ": seed 1 is also the seed of " + runs[0]), std::string::npos) << r.standard_error;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/dup.json"));
}

// Repeats that disagree: the message names the attribute that differs, both values and both files.
TEST_F(ProgramCase, DisagreeingRepeatsNameTheAttributeAndBothValues) { refused_other_gravity(4, "other_gravity"); }

// Runs of two cases under one seed are told apart by the parameter that differs, not by the seed: a repeat of
// another gravity with the first run's seed was refused as "the repeats of one case must have distinct seeds".
TEST_F(ProgramCase, RunsOfAnotherCaseUnderTheSameSeedNameTheParameterNotTheSeed) {
  const std::string err = refused_other_gravity(1, "other_gravity_same_seed");  // runs[0]'s seed
  EXPECT_EQ(err.find("distinct seeds"), std::string::npos) << err;
}

// The case's lengths are in units of the particle diameter d (lambda/d, D/d): repeats of another d are
// refused like any other parameter, naming it (they were pooled and reported in the first run's d).
TEST_F(ProgramCase, RepeatsOfAnotherParticleDiameterAreRefused) {
  RunFileSpec other = spec;
  other.seed = 5;
  other.silo.particle_diameter_m = 1e-3;
  const std::string path = write_run(dir, "other_diameter", other);
  const auto r = synthetic::run_program({"case", "--name", "mixed_d", "--out", dir + "/out", runs[0], path});
  EXPECT_EQ(r.exit_code, 1) << r.standard_error;
  EXPECT_NE(r.standard_error.find(path + ": attribute 'particle_diameter_m' on '/material' is 0.001, but 0.002 in " +
                                  runs[0]),
            std::string::npos)
      << r.standard_error;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/mixed_d.json"));
}

// A polydisperse packing, d(1 +- spread), is another case than a monodisperse one of the same nominal d
// (another packing, another lambda): repeats of another spread are refused, naming it (the spread was not in
// the run file's attributes, and such repeats were pooled).
TEST_F(ProgramCase, RepeatsOfAnotherDiameterSpreadAreRefused) {
  RunFileSpec other = spec;
  other.seed = 6;
  other.silo.diameter_spread = 0.2;
  const std::string path = write_run(dir, "other_spread", other);
  const auto r = synthetic::run_program({"case", "--name", "mixed_spread", "--out", dir + "/out", runs[0], path});
  EXPECT_EQ(r.exit_code, 1) << r.standard_error;
  EXPECT_NE(r.standard_error.find(path + ": attribute 'particle_diameter_spread' on '/material' is 0.2, but 0 in " +
                                  runs[0]),
            std::string::npos)
      << r.standard_error;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/mixed_spread.json"));
}

// A run file written before /material had particle_diameter_spread has the spread in its scene_yaml
// (particles.diameter_spread, which dem has always written): it is read from there. A monodisperse one pools
// with the newer files; a polydisperse one is not taken for monodisperse. One with neither is refused.
TEST_F(ProgramCase, AnOlderRunFileGivesItsSpreadFromItsScene) {
  RunFileSpec older = spec;
  older.seed = 7;
  older.spread_attribute = false;
  const std::string mono = write_run(dir, "older_mono", older);
  auto r = synthetic::run_program({"case", "--name", "older_mono", "--out", dir + "/out", runs[0], runs[1], mono});
  EXPECT_EQ(r.exit_code, 0) << r.standard_error;

  older.seed = 8;
  older.silo.diameter_spread = 0.3;
  const std::string poly = write_run(dir, "older_poly", older);
  r = synthetic::run_program({"case", "--name", "older_poly", "--out", dir + "/out", runs[0], poly});
  EXPECT_EQ(r.exit_code, 1) << r.standard_error;
  EXPECT_NE(r.standard_error.find(poly + ": attribute 'particle_diameter_spread' on '/material' is 0.3, but 0 in " +
                                  runs[0]),
            std::string::npos)
      << r.standard_error;

  older.seed = 9;
  older.scene_yaml_spread = false;
  const std::string unknown = write_run(dir, "older_unknown", older);
  r = synthetic::run_program({"case", "--name", "older_unknown", "--out", dir + "/out", runs[0], unknown});
  EXPECT_EQ(r.exit_code, 1) << r.standard_error;
  EXPECT_NE(r.standard_error.find(unknown + ": has no attribute 'particle_diameter_spread' on '/material' and no "
                                            "particles.diameter_spread in its scene_yaml"),
            std::string::npos)
      << r.standard_error;
}

// A bad number for an option is a usage error (exit 2) saying what was expected, with its unit; not CLI11's
// "not in range 0.000000 to 1797693..." (DBL_MAX in full), and "nan" is not taken for the default.
TEST_F(ProgramCase, BadNumericOptionsSayWhatIsExpected) {
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"--min-profile-depth", "-1"}, "--min-profile-depth: expected a depth >= 0 m, got '-1'"},
      {{"--min-profile-depth", "nan"}, "--min-profile-depth: expected a depth >= 0 m, got 'nan'"},
      {{"--selection-threshold", "-0.5"}, "--selection-threshold: expected a number >= 0, got '-0.5'"},
      {{"--max-iterations", "0"}, "--max-iterations: expected an integer >= 1 (at most 2147483647), got '0'"},
      {{"--saturation-depth-ratio", "0"}, "--saturation-depth-ratio: expected a ratio > 0, got '0'"},
      {{"--saturation-max-rel-error", "-1"}, "--saturation-max-rel-error: expected a relative error > 0, got '-1'"}};
  for (const auto& [option, message] : cases) {
    const auto r = synthetic::run_program(case_args("opt", option));
    EXPECT_EQ(r.exit_code, 2) << option[0] << ": " << r.standard_error;
    EXPECT_NE(r.standard_error.find(message), std::string::npos) << r.standard_error;
    EXPECT_EQ(r.standard_error.find("179769"), std::string::npos) << r.standard_error;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/opt.json"));
}

// --criterion and --density take their names only. CLI11's CheckedTransformer took the enums' numbers as well
// (--criterion 2 ran as bic and --density 0 as fixed, exit 0) and showed them in --help and its messages
// ("value in {aic->0,aicc->1,bic->2} OR {0,1,2}").
TEST_F(ProgramCase, CriterionAndDensityTakeTheirNamesOnly) {
  const std::pair<std::vector<std::string>, std::string> refused[] = {
      {{"--criterion", "2"}, "--criterion: 2 not in {aic,aicc,bic}"},
      {{"--criterion", "AICc"}, "--criterion: AICc not in {aic,aicc,bic}"},
      {{"--density", "0"}, "--density: 0 not in {fixed,free}"}};
  for (const auto& [option, message] : refused) {
    const auto r = synthetic::run_program(case_args("opt", option));
    EXPECT_EQ(r.exit_code, 2) << option[1] << ": " << r.standard_error;
    EXPECT_NE(r.standard_error.find(message), std::string::npos) << r.standard_error;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/opt.json"));
  const auto help = synthetic::run_program({"case", "--help"});
  EXPECT_EQ(help.standard_output.find("->"), std::string::npos) << help.standard_output;
  EXPECT_NE(help.standard_output.find("--criterion TEXT:{aic,aicc,bic}=aicc"), std::string::npos) << help.standard_output;
  EXPECT_NE(help.standard_output.find("--density TEXT:{fixed,free}=fixed"), std::string::npos) << help.standard_output;
  const auto r = synthetic::run_program(case_args("bic", {"--criterion", "bic", "--density", "fixed"}));
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  const json settings = read_json(dir + "/out/bic.json").at("settings");
  EXPECT_EQ(settings.at("criterion"), "bic");
  EXPECT_EQ(settings.at("density"), "fixed");
}

// --out '' was taken after the fits and failed as "cannot create output directory : Invalid argument" with exit 4
// (an output error): a usage error now (exit 2), for case and study, before any file is read.
TEST_F(ProgramCase, AnEmptyOutIsAUsageError) {
  auto r = synthetic::run_program({"case", "--name", "empty", "--out", "", runs[0]});
  EXPECT_EQ(r.exit_code, 2) << r.standard_error;
  EXPECT_NE(r.standard_error.find("--out: got '', expected the output directory"), std::string::npos)
      << r.standard_error;
  r = synthetic::run_program({"study", "--out", "", dir + "/none.json"});  // refused before the file is looked for
  EXPECT_EQ(r.exit_code, 2) << r.standard_error;
  EXPECT_NE(r.standard_error.find("--out: got '', expected the output directory"), std::string::npos)
      << r.standard_error;
}

// A case name that cannot be a file name and a macro spelling is a usage error (exit 2, the option named), not bad
// input (exit 1, which says a run file is at fault), and nothing is written.
TEST_F(ProgramCase, ACaseNameWithASlashIsAUsageError) {
  const auto r = synthetic::run_program({"case", "--name", "deep/fill", "--out", dir + "/slash", runs[0]});
  EXPECT_EQ(r.exit_code, 2) << r.standard_error;
  EXPECT_NE(r.standard_error.find("--name"), std::string::npos) << r.standard_error;
  EXPECT_NE(r.standard_error.find("a case name may not contain '/'"), std::string::npos) << r.standard_error;
  EXPECT_FALSE(std::filesystem::exists(dir + "/slash")) << "a refused case wrote its output directory";
}

// An output directory that cannot be made (--out below a regular file) is an output error, exit 4 (docs/fit.md),
// not bad input: the run files were read and fitted (the mutation audit, docs/physics.md §13: exit 1 there went
// unseen, exit 4 being tested only for a directory in an output's place).
TEST_F(ProgramCase, AnOutputDirectoryThatCannotBeMadeIsExit4) {
  const std::string blocker = dir + "/a-file";
  std::ofstream(blocker) << "not a directory\n";
  const auto r = synthetic::run_program({"case", "--name", "blocked", "--out", blocker + "/out", runs[0]});
  EXPECT_EQ(r.exit_code, 4) << r.standard_error;
  EXPECT_NE(r.standard_error.find("cannot create output directory " + blocker + "/out"), std::string::npos)
      << r.standard_error;
}

// janssen-fit --version prints the version its case JSON records as program_version (dem had --version,
// janssen-fit said "A subcommand is required", exit 2).
TEST_F(ProgramCase, VersionIsTheOneTheCaseFileRecords) {
  const auto version = synthetic::run_program({"--version"});
  EXPECT_EQ(version.exit_code, 0) << version.standard_error;
  const auto r = synthetic::run_program(case_args("version"));
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  const std::string recorded = read_json(dir + "/out/version.json").at("program_version").get<std::string>();
  EXPECT_FALSE(recorded.empty());
  EXPECT_EQ(version.standard_output, recorded + "\n");
}

// The --name help lists every character a name may have (latex::letters_only spells them; docs/fit.md), and a
// name with them all is accepted.
TEST_F(ProgramCase, NameHelpListsTheAcceptedCharacters) {
  const auto help = synthetic::run_program({"case", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  const auto line = help.standard_output.find("--name");
  ASSERT_NE(line, std::string::npos) << help.standard_output;
  const std::string text = help.standard_output.substr(line, help.standard_output.find("--out", line) - line);
  for (const char* accepted : {"letters", "digits", "'.'", "'+'", "'-'", "'_'", "','", "'='", "space"})
    EXPECT_NE(text.find(accepted), std::string::npos) << accepted << " in " << text;
  const auto r = synthetic::run_program(case_args("D20 mu=0.3,k+1_a-b"));
  EXPECT_EQ(r.exit_code, 0) << r.standard_error;
}

// ---- bad input: exit code 1, stderr names the file and what is wrong ----
struct BadInput {
  const char* label;
  RunFileSpec spec;
  const char* expected_message;
};

void PrintTo(const BadInput& b, std::ostream* os) { *os << b.label; }

RunFileSpec with(void (*change)(RunFileSpec&)) {
  RunFileSpec s;
  change(s);
  return s;
}

class ProgramBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(ProgramBadInput, ExitsWithCode1NamingFileAndItem) {
  const std::string dir = synthetic::temporary_directory(GetParam().label);
  const std::string path = write_run(dir, GetParam().label, GetParam().spec);
  const auto r = synthetic::run_program({"case", "--name", "bad", "--out", dir + "/out", path});
  EXPECT_EQ(r.exit_code, 1) << r.standard_error;
  EXPECT_NE(r.standard_error.find(path), std::string::npos) << r.standard_error;
  EXPECT_NE(r.standard_error.find(GetParam().expected_message), std::string::npos) << r.standard_error;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/bad.json"));
}

INSTANTIATE_TEST_SUITE_P(
    Files, ProgramBadInput,
    ::testing::Values(BadInput{"no_batches", with([](RunFileSpec& s) { s.with_batches = false; }), "missing group '/batches'"},
                      BadInput{"no_profile", with([](RunFileSpec& s) { s.with_profile = false; }), "missing group '/profile'"},
                      BadInput{"running", with([](RunFileSpec& s) { s.status = "running"; }), "status = 'running'"},
                      BadInput{"failed", with([](RunFileSpec& s) { s.status = "failed"; }), "synthetic failure"},
                      BadInput{"schema2", with([](RunFileSpec& s) { s.schema_version = 2; }), "schema_version is 2"},
                      BadInput{"three_batches", with([](RunFileSpec& s) { s.n_batches = 3; }), "too few points"},
                      // (A profile of 3 slabs is not refused: its stress fits are "not resolved" and the case is
                      // kept, test_analyses.cpp ProgramAnalyses.AProfileWhoseSurfaceLiesLowerKeepsTooFewSlabs...)
                      BadInput{"no_units", with([](RunFileSpec& s) { s.with_units = false; }), "no 'unit' attribute"},
                      // A `dem profile --out` file given as a run: said so, naming the run it came from (it
                      // has no scene_yaml, which was all the message said).
                      BadInput{"profile_file", with([](RunFileSpec& s) { s.kind = "profile"; s.program = "dem profile"; }),
                               "is a profile file written by dem profile --out, not a run file: janssen-fit reads the "
                               "run file itself (source_run: runs/seed1.h5)"},
                      // One written before the kind attribute existed: known by its program.
                      BadInput{"old_profile_file", with([](RunFileSpec& s) { s.program = "dem profile"; }),
                               "is a profile file written by dem profile --out, not a run file"},
                      BadInput{"other_kind", with([](RunFileSpec& s) { s.kind = "checkpoint"; }),
                               "root attribute kind is 'checkpoint', expected 'run'"}),
    [](const ::testing::TestParamInfo<BadInput>& param_info) { return std::string(param_info.param.label); });

// Run files with the root attribute kind = "run" (dem writes it) and without it (older run files) are both read.
TEST_F(ProgramCase, RunFilesWithAndWithoutTheKindAttributeAreRead) {
  RunFileSpec marked = spec;
  marked.kind = "run";
  const std::string with_kind = write_run(dir, "with-kind", marked);
  const auto r = synthetic::run_program({"case", "--name", "kinds", "--out", dir + "/out", with_kind, runs.at(0)});
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  EXPECT_EQ(read_json(dir + "/out/kinds.json").at("repeats").size(), 2u);
}

TEST(ProgramBadInputFiles, MissingFileIsNamed) {
  const std::string dir = synthetic::temporary_directory("missing");
  const std::string path = dir + "/does-not-exist.h5";
  const auto r = synthetic::run_program({"case", "--name", "bad", "--out", dir, path});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.standard_error.find(path + ": no such file"), std::string::npos) << r.standard_error;
  EXPECT_EQ(r.standard_error.find("HDF5"), std::string::npos) << r.standard_error;  // not "or not an HDF5 file"
  const auto d = synthetic::run_program({"case", "--name", "bad", "--out", dir, dir});
  EXPECT_EQ(d.exit_code, 1);
  EXPECT_NE(d.standard_error.find(dir + ": is a directory, not a run file"), std::string::npos) << d.standard_error;
}

TEST(ProgramBadInputFiles, MissingRootAttributeIsNamed) {
  const std::string dir = synthetic::temporary_directory("noscene");
  const std::string path = write_run(dir, "run", RunFileSpec{});
  {
    h5::File f(path, h5::Mode::ReadWrite);
    H5Adelete(f.root().id(), "scene_yaml");
  }
  const auto r = synthetic::run_program({"case", "--name", "bad", "--out", dir, path});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.standard_error.find("missing attribute 'scene_yaml'"), std::string::npos) << r.standard_error;
  // Without schema_version (and not a checkpoint, which is named as one: ACheckpointIsNamedAsOne).
  const std::string unversioned = write_run(dir, "unversioned", RunFileSpec{});
  {
    h5::File f(unversioned, h5::Mode::ReadWrite);
    H5Adelete(f.root().id(), "schema_version");
  }
  const auto u = synthetic::run_program({"case", "--name", "bad", "--out", dir, unversioned});
  EXPECT_EQ(u.exit_code, 1) << u.standard_error;
  EXPECT_NE(u.standard_error.find(unversioned + ": missing attribute 'schema_version' on '/'"), std::string::npos)
      << u.standard_error;
}

// A negative bottom stress (a broken file: the fits ran to their bounds on it, sigma_sat ~ 0, with exit 0) is
// refused, naming the dataset, the row and batch index, the value and what was expected.
TEST(ProgramBadInputFiles, NegativeBottomStressIsNamed) {
  const std::string dir = synthetic::temporary_directory("negative");
  RunFileSpec spec;
  spec.negative_stress_batch = 7;
  const std::string path = write_run(dir, "run", spec);
  const auto r = synthetic::run_program({"case", "--name", "bad", "--out", dir, path});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.standard_error.find(path + ": dataset '/batches/bottom_stress_Pa' is -"), std::string::npos) << r.standard_error;
  EXPECT_TRUE(std::regex_search(r.standard_error,
                                std::regex(R"(is -[0-9.]+ Pa at row 7 \(batch index 7\), expected >= 0 Pa)")))
      << r.standard_error;
}

// Every batch at one fill height: the fits cannot tell l from lambda (they reported a sigma_sat with exit 0).
// Fixed density: the modified models have 2 free parameters, so 2 distinct fill heights are needed; free: 3.
TEST(ProgramBadInputFiles, OneFillHeightIsRefused) {
  const std::string dir = synthetic::temporary_directory("onefill");
  RunFileSpec spec;
  spec.one_fill_height = true;
  const std::string path = write_run(dir, "run", spec);
  auto r = synthetic::run_program({"case", "--name", "bad", "--out", dir, path});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.standard_error.find(path + ": /batches/fill_height_m has 1 distinct value (0.25 m) in 20 points; expected "
                                         "at least 2 distinct fill heights"),
            std::string::npos)
      << r.standard_error;
  r = synthetic::run_program({"case", "--name", "bad", "--out", dir, "--density", "free", path});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.standard_error.find("expected at least 3 distinct fill heights"), std::string::npos) << r.standard_error;
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad.json"));
}

// A curve the fits refuse (here a bottom stress of 0 at every batch: "identically zero") is bad input naming the
// file and the dataset; it was an uncaught std::invalid_argument (abort, rc 134).
TEST(ProgramBadInputFiles, ZeroBottomStressIsNamed) {
  const std::string dir = synthetic::temporary_directory("zero");
  RunFileSpec spec;
  spec.zero_bottom_stress = true;
  const std::string path = write_run(dir, "run", spec);
  const auto r = synthetic::run_program({"case", "--name", "bad", "--out", dir, path});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.standard_error.find(path + ": /batches/bottom_stress_Pa: stress curve is identically zero"),
            std::string::npos)
      << r.standard_error;
}

// A run with frictionless walls (walls.material.sliding_friction: 0, a control a user runs) has no Janssen fit
// (k = D/(4 mu_w lambda)); it was refused as "must be positive, is 0.000000", which did not say why. The message
// names the attribute, its value, what was expected and the reason.
TEST(ProgramBadInputFiles, FrictionlessWallSaysWhyItCannotBeFitted) {
  const std::string dir = synthetic::temporary_directory("frictionless");
  const std::string path = write_run(dir, "run", RunFileSpec{});
  {
    h5::File f(path, h5::Mode::ReadWrite);
    h5::Group m = f.root().open_group("material");
    H5Adelete(m.id(), "wall_sliding_friction");
    m.set_attribute("wall_sliding_friction", 0.0);
  }
  const auto r = synthetic::run_program({"case", "--name", "bad", "--out", dir, path});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.standard_error.find(path + ": attribute 'wall_sliding_friction' on '/material' is 0, expected a wall "
                                         "friction mu_w > 0: a frictionless wall carries none of the weight"),
            std::string::npos)
      << r.standard_error;
  EXPECT_NE(r.standard_error.find("no Janssen saturation to fit"), std::string::npos) << r.standard_error;
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad.json"));
}

TEST(ProgramBadInputFiles, NotAnHdf5FileIsNamed) {
  const std::string dir = synthetic::temporary_directory("text");
  const std::string path = dir + "/notes.h5";
  std::ofstream(path) << "not hdf5\n";
  const auto r = synthetic::run_program({"case", "--name", "bad", "--out", dir, path});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.standard_error.find(path + ": not an HDF5 file"), std::string::npos) << r.standard_error;
  EXPECT_EQ(r.standard_error.find("missing"), std::string::npos) << r.standard_error;  // it exists
}

// The study given what is not a case file: a directory aborted it ("terminate called after throwing an instance
// of 'std::__ios_failure' ... Is a directory", exit 134), and a run file was "not valid JSON (... last read:
// '\x89')". Each is bad input (exit 1) that says what the file is and what the study reads.
TEST(ProgramStudyBadInput, ADirectoryOrARunFileIsNotACaseFile) {
  const std::string dir = synthetic::temporary_directory("study_bad_input");
  auto r = synthetic::run_program({"study", "--out", dir + "/out", dir});
  EXPECT_EQ(r.exit_code, 1) << r.standard_error;
  EXPECT_NE(r.standard_error.find(dir + ": is a directory, not a case file"), std::string::npos) << r.standard_error;
  const std::string run = write_run(dir, "run", RunFileSpec{});
  r = synthetic::run_program({"study", "--out", dir + "/out", run});
  EXPECT_EQ(r.exit_code, 1) << r.standard_error;
  EXPECT_NE(r.standard_error.find(run + ": is an HDF5 file (a run file of dem run?), not a case file: janssen-fit "
                                  "study reads the case JSON files that janssen-fit case"),
            std::string::npos)
      << r.standard_error;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/study.json"));
}

// dem's checkpoint of an unfinished feeding run (RUN.h5.ckpt: root attributes batches_done, time_s, steps,
// wall_time_s, scene_yaml and no schema_version, docs/run-file.md) was refused as "missing attribute
// 'schema_version' on '/'": it is named as a checkpoint, with how to finish the run.
TEST(ProgramBadInputFiles, ACheckpointIsNamedAsOne) {
  const std::string dir = synthetic::temporary_directory("checkpoint");
  const std::string path = dir + "/run.h5.ckpt";
  {
    h5::File f(path, h5::Mode::Truncate);
    h5::Group root = f.root();
    root.set_attribute("batches_done", std::int64_t{3});
    root.set_attribute("time_s", 0.6);
    root.set_attribute("steps", std::int64_t{35990});
    root.set_attribute("wall_time_s", 1.0);
    root.set_attribute("scene_yaml", "seed: 7\n");
  }
  // The whole message, dem's words too (src/h5/run_file_kind.hpp; dem profile's test is
  // KillAndResume.ACheckpointGivenToProfileIsNamedAsOne): the file, that it is a checkpoint, and the run to finish and
  // give instead, here the run beside it (dem names a run's checkpoint RUN.h5.ckpt).
  const auto r = synthetic::run_program({"case", "--name", "ckpt", "--out", dir, path});
  EXPECT_EQ(r.exit_code, 1) << r.standard_error;
  EXPECT_EQ(r.standard_error, "janssen-fit: error: " + path + ": is the checkpoint of an unfinished feeding run (after "
                              "batch 3), not a run file: finish the run with dem run SCENE --out " + dir + "/run.h5 "
                              "--resume, then give " + dir + "/run.h5\n");
  // Renamed (no .ckpt at the end), the run's name is not known: the placeholder RUN.h5.
  const std::string renamed = dir + "/renamed.h5";
  std::filesystem::copy_file(path, renamed);
  const auto g = synthetic::run_program({"case", "--name", "ckpt", "--out", dir, renamed});
  EXPECT_EQ(g.exit_code, 1) << g.standard_error;
  EXPECT_EQ(g.standard_error, "janssen-fit: error: " + renamed + ": is the checkpoint of an unfinished feeding run "
                              "(after batch 3), not a run file: finish the run with dem run SCENE --out RUN.h5 "
                              "--resume, then give RUN.h5\n");
}

// ---- the study across cases ----
class ProgramStudy : public ::testing::Test {
 protected:
  // Janssen-law cases (l = 0) at D = 16, 20, 24 d (mu_w = 0.3) and mu_w = 0.25, 0.4, 0.5 (D = 20 d).
  void SetUp() override {
    dir = synthetic::temporary_directory("study");
    add_case(16, 0.3);
    add_case(20, 0.3);
    add_case(24, 0.3);
    add_case(20, 0.25);
    add_case(20, 0.4);
    add_case(20, 0.5);
  }
  void add_case(int diameter_in_d, double mu, double fill_over_lambda = 5.0, unsigned long n_repeats = 2) {
    RunFileSpec s;
    s.silo.diameter_m = diameter_in_d * s.silo.particle_diameter_m;
    s.silo.wall_friction = mu;
    s.max_fill_m = fill_over_lambda * s.silo.lambda();
    std::vector<std::string> args{"case", "--name", "D" + std::to_string(diameter_in_d) + "_mu" + synthetic_label(mu), "--out",
                                  dir + "/cases"};
    for (unsigned long seed = 1; seed <= n_repeats; ++seed) {
      s.seed = seed + 10 * case_files.size();  // independent noise in every case
      args.push_back(write_run(dir, args[2] + "_" + std::to_string(seed), s));
    }
    const auto r = synthetic::run_program(args);
    ASSERT_EQ(r.exit_code, 0) << r.standard_error;
    case_files.push_back(dir + "/cases/" + args[2] + ".json");
  }
  static std::string synthetic_label(double mu) {
    std::ostringstream s;
    s << mu;
    return s.str();
  }
  std::string dir;
  std::vector<std::string> case_files;
};

TEST_F(ProgramStudy, TrendsTablesAndMacros) {
  std::vector<std::string> args{"study", "--out", dir + "/study"};
  args.insert(args.end(), case_files.begin(), case_files.end());
  const auto r = synthetic::run_program(args);
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  const json j = read_json(dir + "/study/study.json");
  ASSERT_EQ(j.at("cases").size(), 6u);
  const synthetic::Silo silo;  // gamma and k shared by all cases
  bool saw_d_trend = false, saw_mu_trend = false;
  for (const json& t : j.at("trends")) {
    if (t.at("source") != "bottom") continue;
    if (t.at("relation") == "saturation_stress_vs_diameter" && t.at("group") == "0.3") {
      saw_d_trend = true;
      // sigma_sat = gamma D / (4 mu_w k): slope gamma / (4 mu_w k), intercept 0 (docs/physics.md §5.1, §5.7).
      expect_within_errors(t.at("fit").at("slope"), silo.gamma() / (4.0 * 0.3 * silo.janssen_k), "slope in D");
      expect_within_errors(t.at("fit").at("intercept"), 0.0, "intercept in D");
      EXPECT_EQ(t.at("fit").at("n_points"), 3);
    }
    if (t.at("relation") == "saturation_stress_vs_inverse_wall_friction" && t.at("group") == "20") {
      saw_mu_trend = true;
      expect_within_errors(t.at("fit").at("slope"), silo.gamma() * silo.diameter_m / (4.0 * silo.janssen_k), "slope in 1/mu");
      EXPECT_EQ(t.at("fit").at("n_points"), 4);
    }
  }
  EXPECT_TRUE(saw_d_trend);
  EXPECT_TRUE(saw_mu_trend);
  // Filled to 5 lambda, the curves still gain 2.9 % over their last third (> 2 %): no case has a measured plateau,
  // so its trends are not fitted, each case left out as not resolved (never entered as 0).
  std::set<std::string> not_fitted;
  for (const json& t : j.at("trends_not_fitted")) {
    const std::string rel = t.at("relation");
    if (rel.rfind("plateau_stress_vs_", 0) != 0) continue;
    not_fitted.insert(rel);
    EXPECT_EQ(t.at("source"), "bottom");
    EXPECT_FALSE(t.at("fit").at("cases_left_out").empty());
    for (const json& c : t.at("fit").at("cases_left_out")) EXPECT_EQ(c.at("reason"), "not resolved") << c.dump();
  }
  EXPECT_TRUE(not_fitted.count("plateau_stress_vs_diameter"));
  EXPECT_TRUE(not_fitted.count("plateau_stress_vs_inverse_wall_friction"));
  std::ifstream table_in(dir + "/study/table-saturation-estimates.tex");
  std::stringstream table;
  table << table_in.rdbuf();
  EXPECT_NE(table.str().find("n.r.", table.str().find("\\begin{tabular}")), std::string::npos);  // plateau: not resolved

  std::ifstream macros_in(dir + "/study/macros.tex");
  std::stringstream macros;
  macros << macros_in.rdbuf();
  const std::string text = macros.str();
  EXPECT_NE(text.find("\\newcommand{\\BottomJanssenSatStressCaseDTwoZeroMuZeroPointThree}{"), std::string::npos);
  EXPECT_NE(text.find("\\newcommand{\\TrendBottomSatStressVsDiameterSlopeGroupMuZeroPointThree}{"), std::string::npos);
  EXPECT_NE(text.find("\\newcommand{\\KWallInfPMCaseDTwoFourMuZeroPointThree}{"), std::string::npos);
  // Every macro name is letters only, and none is defined twice.
  const std::regex definition(R"(\\newcommand\{\\([^}]*)\})");
  std::set<std::string> names;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), definition); it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[1];
    EXPECT_TRUE(std::regex_match(name, std::regex("[A-Za-z]+"))) << name;
    EXPECT_TRUE(names.insert(name).second) << name;
  }
  EXPECT_GT(names.size(), 100u);
  for (const char* name : {"table-saturation.tex", "table-saturation-estimates.tex", "table-modified.tex",
                            "table-stress-ratio.tex", "table-trends.tex", "table-analyses.tex", "table-three-k.tex"}) {
    ASSERT_TRUE(std::filesystem::exists(dir + "/study/" + name)) << name;
    // Every row has as many cells as the tabular's column spec (one more made LaTeX stop: "Extra alignment tab").
    std::ifstream in(dir + "/study/" + name);
    std::string line;
    std::size_t columns = 0;
    while (std::getline(in, line)) {
      const std::size_t spec = line.find("\\begin{tabular}{");
      if (spec != std::string::npos) {
        for (char ch : line.substr(spec + 16)) columns += (ch == 'l' || ch == 'r' || ch == 'c') ? 1 : 0;
        continue;
      }
      if (line.find("\\multicolumn") != std::string::npos || line.size() < 2 || line.substr(line.size() - 2) != "\\\\")
        continue;
      EXPECT_EQ(static_cast<std::size_t>(std::count(line.begin(), line.end(), '&')) + 1, columns) << name << ": " << line;
    }
    EXPECT_GT(columns, 0u) << name;
  }
  // The trends table gives the intercept's 95 % interval (c0 +- quantile_95 se) for sigma_sat and lambda, which a
  // constant k puts through the origin (claims.py rule_proportional), and none for k.
  std::ifstream trends_in(dir + "/study/table-trends.tex");
  std::stringstream trends;
  trends << trends_in.rdbuf();
  const std::string trends_table = trends.str();
  EXPECT_NE(trends_table.find("$c_0$ (95\\,\\%)"), std::string::npos) << trends_table;
  std::size_t intervals = 0, dashes = 0;
  std::istringstream lines(trends_table);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("bottom &", 0) != 0 && line.rfind("profile &", 0) != 0) continue;
    const bool k_row = line.find("$k(") != std::string::npos;
    const bool has_interval = std::regex_search(line, std::regex(R"(\$\[[^\]]+, [^\]]+\]\$)"));
    EXPECT_EQ(has_interval, !k_row) << line;
    intervals += has_interval ? 1 : 0;
    dashes += k_row ? 1 : 0;
  }
  EXPECT_GT(intervals, 0u);
  EXPECT_GT(dashes, 0u);
}

// The same cases filled to 8 lambda (last-third gain 0.45 %) with three repeats: every case has a measured plateau
// (the upper end of the gain's 95 % interval, t = 4.30, about 1.2 %; with two repeats, t = 12.7, the 2 Pa noise
// alone puts it near 3 %), c gamma lambda with c = 0.9986 the sampled law's mean over the last third (the batches at
// 14/20 .. 20/20 of H, the same in units of lambda for every case), so its trends are Janssen's slopes times c. The
// preferred model's sigma_sat (Janssen data: gamma lambda whichever model the criterion picks) gives Janssen's.
// A case whose repeats' profiles keep too few slabs (docs/fit.md "Too few slabs": 5 slabs, the measured surface so
// low that the top slab's centre lies 1.5 d below it, inside the 2 d cut) goes through the study: exit 0, its
// profile values not resolved (null, never a number from a fit of 4 points), its bottom values and the trends kept.
TEST_F(ProgramStudy, ACaseWhoseProfileKeepsTooFewSlabsIsTabulatedNotResolved) {
  RunFileSpec s;
  s.silo.diameter_m = 20 * s.silo.particle_diameter_m;
  s.silo.wall_friction = 0.3;
  s.max_fill_m = 5.0 * s.silo.lambda();
  s.n_slabs = 5;
  const double slab = s.max_fill_m / 5.0, d = s.silo.particle_diameter_m;
  s.surface_offset_m = -(0.5 * slab - 1.5 * d);
  std::vector<std::string> args{"case", "--name", "shallow", "--out", dir + "/cases"};
  for (unsigned long seed = 1; seed <= 2; ++seed) {
    s.seed = 900 + seed;
    args.push_back(write_run(dir, "shallow_" + std::to_string(seed), s));
  }
  const auto c = synthetic::run_program(args);
  ASSERT_EQ(c.exit_code, 0) << c.standard_error;
  std::vector<std::string> study{"study", "--out", dir + "/study", "--trend-exclude", "shallow"};
  study.insert(study.end(), case_files.begin(), case_files.end());
  study.push_back(dir + "/cases/shallow.json");
  const auto r = synthetic::run_program(study);
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  const json j = read_json(dir + "/study/study.json");
  ASSERT_EQ(j.at("cases").size(), 7u);
  bool seen = false;
  for (const json& k : j.at("cases")) {
    if (k.at("case") != "shallow") continue;
    seen = true;
    EXPECT_EQ(k.at("summary").at("profile").at("repeats_too_few_slabs"), 2);
    EXPECT_TRUE(k.at("profile").at("janssen").at("saturation_stress_Pa").at("value").is_null()) << k.dump();
    EXPECT_TRUE(k.at("pooled").at("profile").at("janssen").at("saturation_stress_Pa").is_null()) << k.dump();
    EXPECT_TRUE(k.at("bottom").at("janssen").at("saturation_stress_Pa").at("value").is_number()) << k.dump();
  }
  EXPECT_TRUE(seen);
  EXPECT_FALSE(j.at("trends").empty());
}

class ProgramStudySaturated : public ProgramStudy {
 protected:
  void SetUp() override {
    dir = synthetic::temporary_directory("study_saturated");
    add_case(16, 0.3, 8.0, 3);
    add_case(20, 0.3, 8.0, 3);
    add_case(24, 0.3, 8.0, 3);
    add_case(20, 0.25, 8.0, 3);
    add_case(20, 0.4, 8.0, 3);
    add_case(20, 0.5, 8.0, 3);
  }
};

TEST_F(ProgramStudySaturated, ThePlateauAndThePreferredModelHaveTheirOwnTrends) {
  std::vector<std::string> args{"study", "--out", dir + "/study"};
  args.insert(args.end(), case_files.begin(), case_files.end());
  const auto r = synthetic::run_program(args);
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  const json j = read_json(dir + "/study/study.json");
  const synthetic::Silo silo;
  double c = 0.0;
  for (int b = 14; b <= 20; ++b) c += (1.0 - std::exp(-8.0 * b / 20.0)) / 7.0;
  const double d_slope = silo.gamma() / (4.0 * 0.3 * silo.janssen_k);
  const double mu_slope = silo.gamma() * silo.diameter_m / (4.0 * silo.janssen_k);
  std::set<std::string> seen;
  for (const json& t : j.at("trends")) {
    const std::string rel = t.at("relation"), group = t.at("group");
    const json& fit = t.at("fit");
    if (rel.rfind("plateau_", 0) == 0 || rel.rfind("preferred_", 0) == 0) {
      EXPECT_EQ(t.at("source"), "bottom") << rel;
    }
    const double factor = rel.rfind("plateau_", 0) == 0 ? c : 1.0;
    if ((rel == "plateau_stress_vs_diameter" || rel == "preferred_saturation_stress_vs_diameter") && group == "0.3") {
      seen.insert(rel);
      expect_within_errors(fit.at("slope"), factor * d_slope, rel);
      EXPECT_EQ(fit.at("n_points"), 3);
    }
    if ((rel == "plateau_stress_vs_inverse_wall_friction" || rel == "preferred_saturation_stress_vs_inverse_wall_friction") &&
        group == "20") {
      seen.insert(rel);
      expect_within_errors(fit.at("slope"), factor * mu_slope, rel);
      EXPECT_EQ(fit.at("n_points"), 4);
    }
  }
  EXPECT_EQ(seen.size(), 4u);
  // One case's plateau: the noise (2 Pa per batch, 7 batches x 3 repeats: 0.44 Pa on the mean) well inside 1.5 Pa.
  const json& row = j.at("cases")[1];  // D20_mu0.3
  const json& p = row.at("summary").at("saturation_model_free").at("plateau_stress_Pa");
  EXPECT_NEAR(p.at("value").get<double>(), c * silo.gamma() * silo.lambda(), 1.5);
  std::ifstream macros_in(dir + "/study/macros.tex");
  std::stringstream macros;
  macros << macros_in.rdbuf();
  const std::string text = macros.str();
  for (const char* name : {"TrendBottomPlateauStressVsDiameterSlopeGroupMuZeroPointThree",
                           "TrendBottomPreferredSatStressVsInverseFrictionSlopeGroupDTwoZero",
                           "PlateauStressPMCaseDTwoZeroMuZeroPointThree", "BottomPreferredSatStressPMCaseDTwoZeroMuZeroPointThree",
                           "JanssenOverPlateauPercentPMCaseDTwoZeroMuZeroPointThree",
                           "PreferredOverPlateauPercentPMCaseDTwoZeroMuZeroPointThree"})
    EXPECT_NE(text.find(std::string("\\newcommand{\\") + name + "}{"), std::string::npos) << name;
  EXPECT_EQ(text.find("TrendProfilePlateau"), std::string::npos);  // the plateau is the bottom curve's
  // The table of the three estimates: every case's plateau and both ratios given (no n.r.), and 5 lambda's would not be.
  std::ifstream table_in(dir + "/study/table-saturation-estimates.tex");
  std::stringstream table;
  table << table_in.rdbuf();
  const std::string rows = table.str();
  EXPECT_NE(rows.find("D20\\_mu0.3 & 3 & "), std::string::npos) << rows;
  EXPECT_EQ(rows.find("n.r.", rows.find("\\begin{tabular}")), std::string::npos) << rows;  // past the comment's key
}

// Table 10 (table-modified.tex) and the macros of an l on a measured depth in most repeats (docs/fit.md "l at a
// measured depth"): the case's cell gives the mean and the hull of the repeats' profile intervals with the double
// dagger, no +-, and the table's footnote says what the mark is; the Depth macros say "at a measured depth". The
// fixture's own cases (no such l) give neither mark nor footnote.
TEST_F(ProgramStudy, AnLOnAMeasuredDepthIsMarkedInTheModifiedTableAndItsMacros) {
  using janssen::fit::CaseFile;
  std::vector<CaseFile> cases;
  for (const std::string& path : case_files) cases.push_back({path, read_json(path)});
  const janssen::fit::StudyOutput plain = janssen::fit::analyse_study(cases);
  const std::string plain_table = plain.tables.at("table-modified.tex");
  const std::size_t body = plain_table.find("\\begin{tabular}");
  EXPECT_EQ(plain_table.find("\\ddagger", body), std::string::npos) << plain_table;
  EXPECT_EQ(plain_table.find("at a measured depth", body), std::string::npos);
  EXPECT_EQ(plain.macros.find("at a measured depth"), std::string::npos);

  // Case 0's bottom l: 31.23 d in every repeat, the hull of their profile intervals 26.6 ... 32.5 d.
  const double d = cases[0].json.at("geometry").at("particle_diameter_m").get<double>();
  json& l = cases[0].json["summary"]["bottom"]["modified_hydrostatic"];
  l["hydrostatic_depth_status"] = "resolved";
  l["hydrostatic_depth_at_measured_depth"] = true;
  l["hydrostatic_depth_m"] = {{"n", 2}, {"value", 31.23 * d}, {"std_error", nullptr}, {"sd", nullptr},
                              {"ci95", {26.6 * d, 32.5 * d}}, {"status", "at a measured depth"}};
  const janssen::fit::StudyOutput marked = janssen::fit::analyse_study(cases);
  const std::string table = marked.tables.at("table-modified.tex");
  const std::string name = cases[0].json.at("case").get<std::string>();
  std::string escaped;
  for (char ch : name) escaped += ch == '_' ? std::string("\\_") : std::string(1, ch);
  const std::size_t row = table.find(escaped + " & bottom & ");
  ASSERT_NE(row, std::string::npos) << table;
  const std::string line = table.substr(row, table.find('\n', row) - row);
  EXPECT_NE(line.find("\\ensuremath{31.2\\,[26.6,\\,32.5]^\\ddagger}"), std::string::npos) << line;
  EXPECT_EQ(line.find("31.2 \\pm"), std::string::npos) << line;
  const std::size_t footnote = table.find("$^\\ddagger$\\,$l$ at a measured depth: mean [hull of the repeats' profile intervals]}");
  EXPECT_NE(footnote, std::string::npos) << table;
  EXPECT_GT(footnote, table.rfind("\\hline")) << "the footnote follows the last rule";
  const std::string letters = janssen::fit::latex::letters_only(name);
  EXPECT_NE(marked.macros.find("\\newcommand{\\BottomModHydroDepthPMCase" + letters +
                               "}{\\ensuremath{31.2\\,[26.6,\\,32.5]}~(at a measured depth)}"),
            std::string::npos)
      << marked.macros;
}

// The value of \NAME in macros.tex ("" where there is no such macro).
std::string macro_value(const std::string& macros, const std::string& name) {
  const std::string head = "\\newcommand{\\" + name + "}{";
  const std::size_t at = macros.find(head);
  if (at == std::string::npos) return "";
  const std::size_t from = at + head.size(), end = macros.find('\n', from);
  return macros.substr(from, end - from - 1);  // without the closing brace
}

// The cells of a table row that starts with `head` ("" where there is none).
std::vector<std::string> row_cells(const std::string& table, const std::string& head) {
  const std::size_t row = table.find(head);
  if (row == std::string::npos) return {};
  std::string line = table.substr(row, table.find('\n', row) - row);
  if (line.size() > 3 && line.compare(line.size() - 3, 3, " \\\\") == 0) line.resize(line.size() - 3);
  std::vector<std::string> cells;
  for (std::size_t from = 0;;) {
    const std::size_t amp = line.find(" & ", from);
    cells.push_back(line.substr(from, amp == std::string::npos ? std::string::npos : amp - from));
    if (amp == std::string::npos) break;
    from = amp + 3;
  }
  return cells;
}

// A fit whose covariance failed (docs/fit.md "Standard errors": rank-deficient, standard errors null) with a resolved
// l (the profile-likelihood interval needs no covariance: "Resolved l"). The data: hydrostatic to l = lambda, then flat
// (2 Pa noise), where the continuous-slope model's turn is sharper than the fill heights' spacing, so that only l +
// lambda enters the points below l and its Jacobian has rank 1 in (l, lambda) for some fills (the ci record's
// D6_deep bottom fit, repeat 1, is one). What each output must then say, of such a fit and of a case that has it:
// * the fit: l, lambda, sigma_sat and k with null standard errors (a fixed gamma's is 0, as documented), lambda not
//   usable, l resolved on its closed profile interval (lower end above 0, l inside it), the linearised l > 2 s.e.
//   verdict false;
// * the case of eight repeats, some of them such fits: l resolved, its S the mean and sd/sqrt(n) of every repeat's l;
//   sigma_sat, lambda and k "not resolved" (null, never 0 +- something), with the repeats whose lambda is usable;
// * one such repeat alone: l "one repeat" (its value, no error), the rest "not resolved";
// * the study: table-modified's l cell a value (+- for eight repeats, (1) for one) and lambda's n.r.; the macros of l
//   numbers, those of sigma_sat, lambda and k "not resolved", no nan; the claims' hydrostatic rule (claims.py
//   case_hydrostatic) holds on this summary, and the forces claim's depth (hydrostatic_depth_bound) is l's interval's
//   upper end, as for any resolved l.
TEST(CovarianceFailure, LIsResolvedOnItsProfileIntervalAndTheRestIsNotResolved) {
  const std::string dir = synthetic::temporary_directory("covariance");
  RunFileSpec spec;
  spec.hydrostatic_depth_m = spec.silo.lambda();
  std::vector<std::string> runs;
  for (unsigned long seed = 1; seed <= 8; ++seed) {
    spec.seed = seed;
    runs.push_back(write_run(dir, "corner" + std::to_string(seed), spec));
  }
  auto run_case = [&](const std::string& name, const std::vector<std::string>& files) {
    std::vector<std::string> args{"case", "--name", name, "--out", dir + "/out"};
    args.insert(args.end(), files.begin(), files.end());
    const auto r = synthetic::run_program(args);
    EXPECT_EQ(r.exit_code, 0) << r.standard_error;
    return read_json(dir + "/out/" + name + ".json");
  };
  const json mixed = run_case("mixed", runs);
  const std::string slope = "/fits/bottom/modified_slope";
  std::vector<std::size_t> failed;
  std::size_t usable = 0;
  std::vector<double> depths;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const json& f = mixed.at("repeats")[i].at(json::json_pointer(slope));
    depths.push_back(f.at("estimates").at("hydrostatic_depth_m").at("value").get<double>());
    usable += f.at("lambda_usable").get<bool>() ? 1 : 0;
    ASSERT_TRUE(f.at("solver").at("converged").get<bool>()) << i;
    if (f.at("solver").at("covariance_ok").get<bool>()) continue;
    failed.push_back(i);
    const std::string where = "repeat " + std::to_string(i + 1);
    for (const char* q : {"hydrostatic_depth_m", "lambda_m", "saturation_stress_Pa", "janssen_k"}) {
      EXPECT_TRUE(f.at("estimates").at(q).at("value").is_number()) << where << " " << q;
      EXPECT_TRUE(f.at("estimates").at(q).at("std_error").is_null()) << where << " " << q;
    }
    EXPECT_EQ(f.at("estimates").at("weight_density_Pa_m").at("std_error").get<double>(), 0.0) << where << ": gamma is fixed";
    EXPECT_FALSE(f.at("lambda_usable").get<bool>()) << where;
    EXPECT_EQ(f.at("lambda_status"), "not resolved") << where;
    EXPECT_FALSE(f.at("hydrostatic_depth_beyond_two_se").get<bool>()) << where;
    const json& interval = f.at("profile_interval_95").at("hydrostatic_depth_m");
    ASSERT_EQ(interval.at("lower_status"), "closed") << where;
    ASSERT_EQ(interval.at("upper_status"), "closed") << where;
    EXPECT_GT(interval.at("lower").get<double>(), 0.0) << where;
    EXPECT_LT(interval.at("lower").get<double>(), depths.back()) << where;
    EXPECT_GT(interval.at("upper").get<double>(), depths.back()) << where;
    EXPECT_TRUE(f.at("hydrostatic_depth_resolved").get<bool>()) << where;
  }
  // Some fills of each kind (seeds 1, 2, 4, 8 of these eight had the rank-1 Jacobian when written): else the case
  // below is not the one this test is about.
  ASSERT_GE(failed.size(), 2u);
  ASSERT_LT(failed.size(), runs.size());
  ASSERT_EQ(mixed.at("summary").at("bottom").at("modified_slope").at("repeats_resolved"), runs.size());

  const json& s = mixed.at("summary").at("bottom").at("modified_slope");
  EXPECT_EQ(s.at("hydrostatic_depth_status"), "resolved");
  const json& l = s.at("hydrostatic_depth_m");
  ASSERT_EQ(l.at("status"), "ok") << l.dump();
  const janssen::fit::RepeatSummary expected = janssen::fit::summarise_repeats(depths);
  EXPECT_NEAR(l.at("value").get<double>(), expected.mean, 1e-12 * expected.mean);
  EXPECT_NEAR(l.at("std_error").get<double>(), expected.std_error, 1e-9 * expected.std_error);
  EXPECT_GT(l.at("std_error").get<double>(), 0.0);
  for (const char* q : {"saturation_stress_Pa", "lambda_m", "janssen_k"}) {
    EXPECT_EQ(s.at(q).at("status"), "not resolved") << q;
    EXPECT_TRUE(s.at(q).at("value").is_null()) << q;
    EXPECT_TRUE(s.at(q).at("std_error").is_null()) << q;
    EXPECT_EQ(s.at(q).at("repeats_lambda_usable"), usable) << q;
  }

  const json single = run_case("single", {runs[failed.front()]});
  const json& one = single.at("summary").at("bottom").at("modified_slope");
  EXPECT_EQ(one.at("hydrostatic_depth_status"), "resolved");
  EXPECT_EQ(one.at("hydrostatic_depth_m").at("status"), "one repeat");
  EXPECT_DOUBLE_EQ(one.at("hydrostatic_depth_m").at("value").get<double>(), depths[failed.front()]);
  EXPECT_TRUE(one.at("hydrostatic_depth_m").at("std_error").is_null());
  for (const char* q : {"saturation_stress_Pa", "lambda_m", "janssen_k"}) {
    EXPECT_EQ(one.at(q).at("status"), "not resolved") << q;
    EXPECT_TRUE(one.at(q).at("value").is_null()) << q;
  }

  const janssen::fit::StudyOutput study =
      janssen::fit::analyse_study({{dir + "/out/mixed.json", mixed}, {dir + "/out/single.json", single}});
  const std::string table = study.tables.at("table-modified.tex");
  // case, data, then l/d, lambda/d and J of the hydrostatic top and of the continuous slope, then the preferred model
  const std::vector<std::string> mixed_row = row_cells(table, "mixed & bottom & "), single_row = row_cells(table, "single & bottom & ");
  ASSERT_EQ(mixed_row.size(), 9u) << table;
  ASSERT_EQ(single_row.size(), 9u) << table;
  EXPECT_NE(mixed_row[5].find("\\pm"), std::string::npos) << mixed_row[5];
  EXPECT_EQ(mixed_row[6], "n.r.");
  EXPECT_NE(single_row[5].find("\\,(1)"), std::string::npos) << single_row[5];
  EXPECT_EQ(single_row[6], "n.r.");
  EXPECT_EQ(study.macros.find("nan"), std::string::npos);
  for (const char* c : {"Mixed", "Single"}) {
    const std::string depth = macro_value(study.macros, std::string("BottomModSlopeDepthPMCase") + c);
    EXPECT_NE(depth.find(std::string(c) == "Mixed" ? "\\pm" : "(one repeat)"), std::string::npos) << c << ": " << depth;
    EXPECT_EQ(macro_value(study.macros, std::string("BottomModSlopeDepthStatusCase") + c), "resolved") << c;
    for (const char* q : {"SatStress", "Lambda", "K"})
      EXPECT_EQ(macro_value(study.macros, std::string("BottomModSlope") + q + "Case" + c), "not resolved") << c << " " << q;
  }

  // The claims read the same summary (study/scripts/claims.py), fed it as the pipeline feeds them summary/profile.
  const std::string script = dir + "/claims_check.py", out = dir + "/claims_check.txt";
  std::ofstream(script) << "import importlib.util, json, sys\n"
                           "spec = importlib.util.spec_from_file_location('claims', sys.argv[1])\n"
                           "claims = importlib.util.module_from_spec(spec)\n"
                           "spec.loader.exec_module(claims)\n"
                           "summary = json.load(open(sys.argv[2]))['summary']['bottom']\n"
                           "summary['preferred'] = 'modified_slope'\n"
                           "print(claims.case_hydrostatic(summary, 8), repr(claims.hydrostatic_depth_bound(summary)), "
                           "file=open(sys.argv[3], 'w'))\n";
  ASSERT_EQ(std::system(("/usr/bin/python3 '" + script + "' '" + JANSSEN_CLAIMS_PY + "' '" + dir + "/out/mixed.json' '" + out + "'")
                            .c_str()),
            0);
  std::ifstream in(out);
  std::string verdict, bound;
  in >> verdict >> bound;
  EXPECT_EQ(verdict, "holds");
  EXPECT_NEAR(std::stod(bound), l.at("ci95")[1].get<double>(), 1e-12) << bound;
}

// The saturation table's dagger marks an extrapolated sigma_sat value (table_note); a sigma_sat the case does not
// resolve is "n.r." and carries none, even where most repeats' fits extrapolate (the summary's `extrapolated` counts
// repeats whatever the case resolves). Case 0's bottom sigma_sat as resolved and not extrapolated (no mark: a
// dagger on every value went unseen, the mutation audit, docs/fit.md), resolved and extrapolated (marked), then not
// resolved (not marked). A mutant that dropped the value check printed "n.r.$^\dagger$".
TEST_F(ProgramStudy, TheExtrapolationDaggerMarksOnlyAValue) {
  using janssen::fit::CaseFile;
  std::vector<CaseFile> cases;
  for (const std::string& path : case_files) cases.push_back({path, read_json(path)});
  json& janssen = cases[0].json["summary"]["bottom"]["janssen"];
  const std::string name = cases[0].json.at("case").get<std::string>();
  std::string escaped;
  for (char ch : name) escaped += ch == '_' ? std::string("\\_") : std::string(1, ch);
  auto bottom_sat_cell = [&](const std::vector<CaseFile>& c) {
    const std::string table = janssen::fit::analyse_study(c).tables.at("table-saturation.tex");
    const std::vector<std::string> cells = row_cells(table, escaped + " & ");
    EXPECT_GE(cells.size(), 6u) << table;
    return cells.size() > 5 ? cells[5] : std::string();  // case, D/d, mu_w, phi, n, bottom sigma_sat
  };
  janssen["extrapolated"] = false;
  const std::string plain = bottom_sat_cell(cases);
  EXPECT_NE(plain.find("\\pm"), std::string::npos) << plain;
  EXPECT_EQ(plain.find("dagger"), std::string::npos) << plain;
  janssen["extrapolated"] = true;
  const std::string marked = bottom_sat_cell(cases);
  EXPECT_NE(marked.find("\\pm"), std::string::npos) << marked;
  EXPECT_NE(marked.find("$^\\dagger$"), std::string::npos) << marked;
  janssen["saturation_stress_Pa"] = {{"n", 2}, {"value", nullptr}, {"std_error", nullptr}, {"sd", nullptr},
                                     {"t_quantile_95", nullptr}, {"ci95", nullptr}, {"status", "not resolved"}};
  EXPECT_EQ(bottom_sat_cell(cases), "n.r.");
}

// The per-case tables print a case's configured D/d and mu_w with the digits they were given ("16", "0.25"), as the
// cases table does: three significant digits printed "16.0" and "0.250" beside it (the paper's Tables 5, 8 and 11).
// A mutant back to latex::significant(x, 3) gives "16.0" and fails.
TEST_F(ProgramStudy, TheTablesPrintTheConfiguredDiameterAndFrictionAsGiven) {
  using janssen::fit::CaseFile;
  std::vector<CaseFile> cases;
  for (const std::string& path : case_files) cases.push_back({path, read_json(path)});
  const auto tables = janssen::fit::analyse_study(cases).tables;
  for (const char* name : {"table-saturation.tex", "table-stress-ratio.tex", "table-three-k.tex"}) {
    const std::string& table = tables.at(name);
    for (const auto& [head, d_over_d, mu] : {std::tuple<std::string, std::string, std::string>{"D16\\_mu0.3 & ", "16", "0.3"},
                                             {"D20\\_mu0.25 & ", "20", "0.25"}}) {
      const std::vector<std::string> cells = row_cells(table, head);
      ASSERT_GE(cells.size(), 3u) << name << "\n" << table;
      EXPECT_EQ(cells[1], d_over_d) << name;
      EXPECT_EQ(cells[2], mu) << name;
    }
  }
}

// The paired differences (docs/fit.md "Paired differences") through the program: every case's
// summary/paired_differences entry is the difference of the two case values it names (the mean of the repeats'
// differences is the difference of their means) with an error from the repeats' differences, k_fit - k_wall resolved
// in every case of this fixture; their relations are
// fitted to the bottom data only and stay out of the trend table and the macros. Where the case's preferred model
// is Janssen's, Janssen minus preferred is 0 in every repeat (error 0), and its trends leave that case out as one
// without scatter, never with infinite weight. Then, on case files edited to equal errors within each estimate
// (equal weights: the weighted line is linear in y), the difference's slope and intercept are the differences of the
// two estimates' own, in every group, and its error is the difference's own (here 4 Pa per case against 30 Pa).
TEST_F(ProgramStudySaturated, APairedDifferencesSlopeIsTheDifferenceOfTheSlopes) {
  using janssen::fit::CaseFile;
  std::vector<CaseFile> cases;
  for (const std::string& path : case_files) cases.push_back({path, read_json(path)});
  const std::map<std::string, std::pair<std::string, std::string>> keys = {
      {"saturation_stress_janssen_minus_preferred_Pa", {"/bottom/janssen/saturation_stress_Pa", "/bottom/preferred_saturation_stress_Pa"}},
      {"saturation_stress_janssen_minus_plateau_Pa", {"/bottom/janssen/saturation_stress_Pa", "/saturation_model_free/plateau_stress_Pa"}},
      {"saturation_stress_preferred_minus_plateau_Pa", {"/bottom/preferred_saturation_stress_Pa", "/saturation_model_free/plateau_stress_Pa"}},
      {"lambda_janssen_minus_preferred_m", {"/bottom/janssen/lambda_m", "/bottom/preferred_lambda_m"}},
      {"k_from_bottom_fit_minus_k_wall_measured", {"/stress_ratios/k_from_bottom_fit", "/stress_ratios/k_wall_measured"}}};
  std::size_t compared = 0, k_compared = 0;
  std::set<std::string> janssen_preferred;
  for (const CaseFile& c : cases) {
    const json& s = c.json.at("summary");
    const json& p = s.at("paired_differences");
    for (const auto& [key, ab] : keys) {
      SCOPED_TRACE(c.path + ": " + key);
      const json& d = p.at(key);
      const json &a = s.at(json::json_pointer(ab.first)), &b = s.at(json::json_pointer(ab.second));
      EXPECT_EQ(d.at("of"), json({ab.first.substr(1), ab.second.substr(1)}));
      if (a.at("status") != "ok" || b.at("status") != "ok") {
        EXPECT_EQ(d.at("status"), "not resolved");
        continue;
      }
      ASSERT_EQ(d.at("status"), "ok");
      const double av = a.at("value"), bv = b.at("value");
      EXPECT_NEAR(d.at("value").get<double>(), av - bv, 1e-9 * std::fabs(av));
      ++compared;
      k_compared += key.rfind("k_", 0) == 0 ? 1 : 0;
    }
    if (s.at("bottom").at("preferred") == "janssen") {
      janssen_preferred.insert(c.json.at("case").get<std::string>());
      EXPECT_EQ(p.at("saturation_stress_janssen_minus_preferred_Pa").at("value").get<double>(), 0.0);
      EXPECT_EQ(p.at("saturation_stress_janssen_minus_preferred_Pa").at("std_error").get<double>(), 0.0);
    }
  }
  EXPECT_GE(compared, 12u);  // the plateau resolved in every case (8 lambda, three repeats)
  EXPECT_EQ(k_compared, cases.size()) << "k_fit - k_wall resolved in " << k_compared << " of " << cases.size();
  const janssen::fit::StudyOutput as_run = janssen::fit::analyse_study(cases);
  std::size_t paired = 0;
  for (const char* list : {"trends", "trends_not_fitted"})
    for (const json& t : as_run.json.at(list)) {
      const std::string rel = t.at("relation");
      if (rel.find("_minus_") == std::string::npos) continue;
      ++paired;
      EXPECT_EQ(t.at("source"), "bottom") << rel;
      if (rel.rfind("saturation_stress_janssen_minus_preferred", 0) == 0)
        for (const json& left : t.at("fit").at("cases_left_out")) {
          if (janssen_preferred.count(left.at("case"))) {
            EXPECT_EQ(left.at("reason"), "no scatter over the repeats (error 0)") << rel;
          }
        }
    }
  EXPECT_EQ(paired, 8u);  // 4 differences x 2 series (mu_w = 0.3 in D, D/d = 20 in 1/mu_w)
  EXPECT_EQ(as_run.tables.at("table-trends.tex").find("-\\sigma"), std::string::npos);
  EXPECT_EQ(as_run.macros.find("Minus"), std::string::npos);

  // Equal errors within each estimate: A_i, B_i +- 30 Pa, A_i - B_i +- 4 Pa (case i in file order).
  auto summary = [](double value, double se) {
    return json{{"n", 3}, {"value", value}, {"std_error", se}, {"sd", se * std::sqrt(3.0)}, {"status", "ok"}};
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const double a = 1000.0 + 55.0 * static_cast<double>(i) + 9.0 * static_cast<double>(i % 2),
                 b = 900.0 + 20.0 * static_cast<double>(i) - 6.0 * static_cast<double>(i % 3);
    json& s = cases[i].json["summary"];
    s["bottom"]["janssen"]["saturation_stress_Pa"] = summary(a, 30.0);
    s["bottom"]["preferred_saturation_stress_Pa"] = summary(b, 30.0);
    s["paired_differences"]["saturation_stress_janssen_minus_preferred_Pa"] = summary(a - b, 4.0);
  }
  const json j = janssen::fit::analyse_study(cases).json;
  auto line = [&](const std::string& relation, const std::string& group) {
    for (const json& t : j.at("trends"))
      if (t.at("relation") == relation && t.at("group") == group && t.at("source") == "bottom") return t.at("fit");
    ADD_FAILURE() << relation << " " << group << " not fitted";
    return json();
  };
  for (const auto& [x, group] : {std::pair<std::string, std::string>{"diameter", "0.3"}, {"inverse_wall_friction", "20"}}) {
    SCOPED_TRACE(x);
    const json fa = line("saturation_stress_vs_" + x, group), fb = line("preferred_saturation_stress_vs_" + x, group),
               fd = line("saturation_stress_janssen_minus_preferred_vs_" + x, group);
    if (fd.is_null() || fa.is_null() || fb.is_null()) continue;
    EXPECT_EQ(fd.at("cases"), fa.at("cases"));
    for (const char* coef : {"slope", "intercept"}) {
      const double va = fa.at(coef).at("value"), vb = fb.at(coef).at("value"), vd = fd.at(coef).at("value");
      EXPECT_NEAR(vd, va - vb, 1e-9 * (std::fabs(va) + std::fabs(vb))) << coef;
    }
    const double se_a = fa.at("slope").at("std_error"), se_b = fb.at("slope").at("std_error"),
                 se_d = fd.at("slope").at("std_error");
    // The difference's own error: 4/30 of an estimate's where the weights' covariance stands (the friction series'
    // four cases may scatter beyond their errors and scale it up; never to the independent sqrt(se_a^2 + se_b^2)).
    EXPECT_LT(se_d, std::hypot(se_a, se_b)) << x;
  }
}

// The preferred model's lambda (summary/bottom/preferred_lambda_m) has its trends, bottom data only, fitted as
// every trend is: a case whose preferred model is Janssen enters Janssen's lambda, so with every case's preferred
// lambda Janssen's the line is Janssen's to the last digit; a case whose preferred lambda is not resolved is left
// out of the line (named, with the reason), never entered as 0; and with fewer than two cases left the relation
// has no line and is in trends_not_fitted. The case files are edited here (the fixture's fits may prefer either
// model in a case of two repeats) and given to the study in-process.
TEST_F(ProgramStudy, ThePreferredLambdasTrendsLeaveOutWhatIsNotResolved) {
  using janssen::fit::CaseFile;
  std::vector<CaseFile> cases;
  for (const std::string& path : case_files) {
    cases.push_back({path, read_json(path)});
    json& bottom = cases.back().json["summary"]["bottom"];
    bottom["preferred"] = "janssen";
    bottom["preferred_lambda_m"] = bottom["janssen"]["lambda_m"];
    bottom["preferred_lambda_m"]["model"] = "janssen";
    ASSERT_EQ(bottom["preferred_lambda_m"].value("status", ""), "ok") << path;
  }
  auto series = [](const json& study, const char* list, const std::string& relation, const std::string& group) {
    for (const json& t : study.at(list))
      if (t.at("relation") == relation && t.at("group") == group && t.at("source") == "bottom") return t;
    return json();
  };
  const json all = janssen::fit::analyse_study(cases).json;
  for (const auto& [relation, group] : {std::pair<std::string, std::string>{"lambda_vs_diameter", "0.3"},
                                        {"lambda_vs_inverse_wall_friction", "20"}}) {
    const json janssen = series(all, "trends", relation, group), preferred = series(all, "trends", "preferred_" + relation, group);
    ASSERT_TRUE(preferred.is_object()) << relation;
    EXPECT_EQ(preferred.at("fit").at("slope"), janssen.at("fit").at("slope")) << relation;
    EXPECT_EQ(preferred.at("fit").at("intercept"), janssen.at("fit").at("intercept")) << relation;
  }
  for (const json& t : all.at("trends")) {  // the claims' trends, of the bottom data only
    if (t.at("relation").get<std::string>().rfind("preferred_lambda", 0) == 0) {
      EXPECT_EQ(t.at("source"), "bottom");
    }
  }

  // D16's preferred lambda not resolved (as the 10 % rule leaves it): the D line has D20 and D24 alone.
  const json not_resolved = {{"n", 2}, {"value", nullptr}, {"std_error", nullptr}, {"sd", nullptr},
                             {"t_quantile_95", nullptr}, {"ci95", nullptr}, {"status", "not resolved"},
                             {"repeats_lambda_usable", 1}, {"model", "modified_hydrostatic"}};
  cases[0].json["summary"]["bottom"]["preferred_lambda_m"] = not_resolved;
  const json one_out = janssen::fit::analyse_study(cases).json;
  const json line = series(one_out, "trends", "preferred_lambda_vs_diameter", "0.3");
  ASSERT_TRUE(line.is_object());
  EXPECT_EQ(line.at("fit").at("n_points"), 2);
  EXPECT_EQ(line.at("fit").at("cases"), json({"D20_mu0.3", "D24_mu0.3"}));
  EXPECT_EQ(line.at("fit").at("cases_left_out"), json::array({{{"case", "D16_mu0.3"}, {"reason", "not resolved"}}}));
  // Janssen's own line keeps its three cases.
  EXPECT_EQ(series(one_out, "trends", "lambda_vs_diameter", "0.3").at("fit").at("n_points"), 3);

  // D20's too: one case left, no line; the relation is named in trends_not_fitted with both cases left out.
  cases[1].json["summary"]["bottom"]["preferred_lambda_m"] = not_resolved;
  const json two_out = janssen::fit::analyse_study(cases).json;
  EXPECT_TRUE(series(two_out, "trends", "preferred_lambda_vs_diameter", "0.3").is_null());
  const json missing = series(two_out, "trends_not_fitted", "preferred_lambda_vs_diameter", "0.3");
  ASSERT_TRUE(missing.is_object()) << two_out.at("trends_not_fitted").dump();
  EXPECT_EQ(missing.at("fit").at("n_points"), 1);
  EXPECT_EQ(missing.at("fit").at("cases_left_out").size(), 2u);
  EXPECT_FALSE(missing.at("fit").contains("slope"));
  // The friction series (D/d = 20) loses D20_mu0.3 and keeps its three other cases.
  EXPECT_EQ(series(two_out, "trends", "preferred_lambda_vs_inverse_wall_friction", "20").at("fit").at("n_points"), 3);
}

// study.json's cases[].pooled: the pooled fit's point estimates of sigma_sat, lambda and k follow the repeats'
// rule (docs/fit.md "Study outputs"): where the pooled fit's lambda is not usable (lambda_usable false: at the
// solver's bound, or a curve too close to the hydrostatic line) all three are null with lambda_status "not
// resolved"; the other models and cases keep the case file's numbers with "usable". A pooled fit without
// lambda_usable is not janssen-fit's: bad input naming the key.
TEST_F(ProgramStudy, APooledLambdaThatIsNotUsableGivesNoPooledEstimates) {
  using janssen::fit::CaseFile;
  std::vector<CaseFile> cases;
  for (const std::string& path : case_files) cases.push_back({path, read_json(path)});
  json& slope = cases[0].json["pooled"]["fits"]["bottom"]["modified_slope"];
  ASSERT_TRUE(slope.at("lambda_usable").get<bool>());
  ASSERT_TRUE(slope.at("estimates").at("lambda_m").at("value").is_number());
  slope["lambda_usable"] = false;
  const json study = janssen::fit::analyse_study(cases).json;
  const std::string name = cases[0].json.at("case").get<std::string>();
  std::size_t seen = 0, unusable = 0;
  for (const json& c : study.at("cases")) {
    const CaseFile* file = nullptr;
    for (const CaseFile& f : cases)
      if (f.json.at("case") == c.at("case")) file = &f;
    ASSERT_NE(file, nullptr) << c.at("case");
    for (const char* source : {"bottom", "profile"})
      for (const char* model : {"janssen", "modified_hydrostatic", "modified_slope"}) {
        const json& p = c.at("pooled").at(source).at(model);
        const json& fit = file->json.at("pooled").at("fits").at(source).at(model);
        const bool edited = c.at("case") == name && std::string(source) == "bottom" && std::string(model) == "modified_slope";
        const bool off = !fit.at("lambda_usable").get<bool>();  // the edited fit, and any the fixture's data give
        EXPECT_TRUE(!edited || off);
        unusable += off ? 1 : 0;
        EXPECT_EQ(p.at("lambda_status"), off ? "not resolved" : "usable") << c.at("case") << " " << source << " " << model;
        for (const char* q : {"saturation_stress_Pa", "lambda_m", "janssen_k"}) {
          if (off) {
            EXPECT_TRUE(p.at(q).is_null()) << q << ": " << p.at(q);
          } else {
            EXPECT_EQ(p.at(q), fit.at("estimates").at(q).at("value"))
                << c.at("case") << " " << source << " " << model << " " << q;
          }
        }
        ++seen;
      }
  }
  EXPECT_EQ(seen, 6 * cases.size());
  EXPECT_LT(unusable, seen);  // both kinds are checked

  cases[0].json["pooled"]["fits"]["bottom"]["modified_slope"].erase("lambda_usable");
  try {
    janssen::fit::analyse_study(cases);
    ADD_FAILURE() << "a pooled fit without lambda_usable was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("missing '/pooled/fits/bottom/modified_slope/lambda_usable'"), std::string::npos)
        << e.what();
  }
}

// The preferred model's hydrostatic depth l (preferred_depth_vs_*, bottom data only): where every case prefers the
// continuous-slope model and its l is an exact l = a D + b/mu_w, the D line (mu_w = 0.3) has slope a and intercept
// b/0.3 and the friction line (D = 20 d) slope b and intercept 20 d a, to round-off (the points lie on the line:
// chi^2 = 0, so nothing scales the covariance). A case whose l is not resolved, whose l lies at a measured depth
// (no repeat error) or whose preferred model is Janssen's (no l) is left out of the line and named with the reason;
// the lines are in study.json only (no \Trend macro). The case files are edited here and given to the study
// in-process.
TEST_F(ProgramStudy, ThePreferredModelsDepthHasItsTrendsAndLeavesOutWhatIsNotResolved) {
  using janssen::fit::CaseFile;
  const double a = 0.4, b = 0.006;  // l = 0.4 D + 0.006 m / mu_w
  std::vector<CaseFile> cases;
  for (const std::string& path : case_files) {
    cases.push_back({path, read_json(path)});
    json& c = cases.back().json;
    const double diameter = c["geometry"]["diameter_m"], mu = c["geometry"]["wall_friction"];
    json& bottom = c["summary"]["bottom"];
    bottom["preferred"] = "modified_slope";
    const double l = a * diameter + b / mu, se = 1e-4;
    bottom["modified_slope"]["hydrostatic_depth_m"] = {{"n", 2}, {"value", l}, {"std_error", se},
                                                       {"sd", se * std::sqrt(2.0)}, {"t_quantile_95", 12.7},
                                                       {"ci95", {l - 12.7 * se, l + 12.7 * se}}, {"status", "ok"}};
  }
  auto series = [](const json& study, const char* list, const std::string& relation, const std::string& group) {
    for (const json& t : study.at(list))
      if (t.at("relation") == relation && t.at("group") == group && t.at("source") == "bottom") return t;
    return json();
  };
  const auto all = janssen::fit::analyse_study(cases);
  const json d_line = series(all.json, "trends", "preferred_depth_vs_diameter", "0.3");
  const json mu_line = series(all.json, "trends", "preferred_depth_vs_inverse_wall_friction", "20");
  ASSERT_TRUE(d_line.is_object() && mu_line.is_object()) << all.json.at("trends_not_fitted").dump();
  const double d20 = cases[1].json["geometry"]["diameter_m"];
  EXPECT_NEAR(d_line.at("fit").at("slope").at("value").get<double>(), a, 1e-9);
  EXPECT_NEAR(d_line.at("fit").at("intercept").at("value").get<double>(), b / 0.3, 1e-9);
  EXPECT_NEAR(mu_line.at("fit").at("slope").at("value").get<double>(), b, 1e-9);
  EXPECT_NEAR(mu_line.at("fit").at("intercept").at("value").get<double>(), a * d20, 1e-9);
  EXPECT_EQ(d_line.at("fit").at("n_points"), 3);
  EXPECT_EQ(mu_line.at("fit").at("n_points"), 4);
  for (const json& t : all.json.at("trends"))
    if (t.at("relation").get<std::string>().rfind("preferred_depth", 0) == 0) {
      EXPECT_EQ(t.at("source"), "bottom");
    }
  EXPECT_EQ(all.macros.find("PreferredDepth"), std::string::npos);  // study.json only

  // D16's l not resolved, D24 at a measured depth (no repeat error), a friction case preferring Janssen's model.
  cases[0].json["summary"]["bottom"]["modified_slope"]["hydrostatic_depth_m"] = {
      {"n", 2}, {"value", nullptr}, {"std_error", nullptr}, {"status", "not resolved"}};
  json& pinned = cases[2].json["summary"]["bottom"]["modified_slope"]["hydrostatic_depth_m"];
  pinned["std_error"] = nullptr;
  pinned["status"] = "at a measured depth";
  cases[3].json["summary"]["bottom"]["preferred"] = "janssen";
  const json left = janssen::fit::analyse_study(cases).json;
  EXPECT_TRUE(series(left, "trends", "preferred_depth_vs_diameter", "0.3").is_null());
  const json missing = series(left, "trends_not_fitted", "preferred_depth_vs_diameter", "0.3");
  ASSERT_TRUE(missing.is_object());
  EXPECT_EQ(missing.at("fit").at("cases_left_out"),
            json::array({{{"case", cases[0].json["case"]}, {"reason", "not resolved"}},
                         {{"case", cases[2].json["case"]}, {"reason", "at a measured depth (no repeat error)"}}}));
  const json mu_left = series(left, "trends", "preferred_depth_vs_inverse_wall_friction", "20");
  ASSERT_TRUE(mu_left.is_object());
  EXPECT_EQ(mu_left.at("fit").at("n_points"), 3);
  EXPECT_EQ(mu_left.at("fit").at("cases_left_out"),
            json::array({{{"case", cases[3].json["case"]}, {"reason", "preferred model Janssen's (no l)"}}}));
  EXPECT_NEAR(mu_left.at("fit").at("slope").at("value").get<double>(), b, 1e-9);
}

// --trend-exclude leaves a case out of the trends but keeps it in the tables and macros; an unknown name is
// bad input.
TEST_F(ProgramStudy, TrendExcludeDropsACaseFromTheTrendsOnly) {
  std::vector<std::string> args{"study", "--out", dir + "/excluded", "--trend-exclude", "D24_mu0.3"};
  args.insert(args.end(), case_files.begin(), case_files.end());
  const auto r = synthetic::run_program(args);
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  const json j = read_json(dir + "/excluded/study.json");
  EXPECT_EQ(j.at("cases").size(), 6u);
  bool saw_d_trend = false;
  for (const json& t : j.at("trends"))
    if (t.at("relation") == "saturation_stress_vs_diameter" && t.at("group") == "0.3") {
      saw_d_trend = true;
      EXPECT_EQ(t.at("fit").at("n_points"), 2);  // D = 16 and 20 d; 24 d excluded
    }
  EXPECT_TRUE(saw_d_trend);
  std::ifstream macros_in(dir + "/excluded/macros.tex");
  std::stringstream macros;
  macros << macros_in.rdbuf();
  EXPECT_NE(macros.str().find("CaseDTwoFourMuZeroPointThree}{"), std::string::npos);
  std::vector<std::string> bad{"study", "--out", dir + "/bad", "--trend-exclude", "nonexistent"};
  bad.insert(bad.end(), case_files.begin(), case_files.end());
  const auto rb = synthetic::run_program(bad);
  EXPECT_EQ(rb.exit_code, 1);
  EXPECT_NE(rb.standard_error.find("nonexistent"), std::string::npos) << rb.standard_error;
}

// The study's outputs are one set: study.json, macros.tex and the tables must come from one study. They were
// written and renamed one by one, so an output that failed after the first (a directory in its place, or in
// the place of its .part) left this study's study.json and macros.tex beside an older study's tables, exit 4.
// Now a failure leaves the older set as it was and no .part behind (the sandbox runs as root, so a directory
// stands in for an unwritable file: permission bits would not stop root).
TEST_F(ProgramStudy, AFailedOutputLeavesTheOlderSetWhole) {
  namespace fs = std::filesystem;
  const std::string out = dir + "/consistent";
  std::vector<std::string> args{"study", "--out", out};
  args.insert(args.end(), case_files.begin(), case_files.end());
  const std::vector<std::string> names = {"study.json", "macros.tex", "table-analyses.tex", "table-modified.tex",
                                          "table-saturation.tex", "table-saturation-estimates.tex",
                                          "table-stress-ratio.tex", "table-three-k.tex"};
  const auto read = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  };
  // table-trends.tex sorts last among the tables, so it is written after every other output.
  for (const std::string& blocked : {out + "/table-trends.tex", out + "/table-trends.tex.part"}) {
    SCOPED_TRACE(blocked);
    fs::remove_all(out);
    fs::create_directories(out);
    for (const std::string& name : names) std::ofstream(out + "/" + name) << "older " << name << "\n";
    fs::create_directory(blocked);
    const auto r = synthetic::run_program(args);
    EXPECT_EQ(r.exit_code, 4) << r.standard_error;
    EXPECT_NE(r.standard_error.find("cannot write " + blocked), std::string::npos) << r.standard_error;
    for (const std::string& name : names) {
      EXPECT_EQ(read(out + "/" + name), "older " + name + "\n") << name << " was replaced by a failed study";
      EXPECT_FALSE(fs::exists(out + "/" + name + ".part")) << name;
    }
    EXPECT_TRUE(fs::is_directory(blocked));
  }
  // Unblocked, the whole set is replaced.
  fs::remove_all(out + "/table-trends.tex.part");
  const auto r = synthetic::run_program(args);
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  for (const std::string& name : names) EXPECT_EQ(read(out + "/" + name).rfind("older ", 0), std::string::npos) << name;
  EXPECT_TRUE(fs::is_regular_file(out + "/table-trends.tex"));
}

TEST_F(ProgramStudy, MissingOrClashingCaseFilesAreErrors) {
  const std::string missing = dir + "/cases/none.json";
  auto r = synthetic::run_program({"study", "--out", dir + "/s1", case_files[0], missing});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.standard_error.find(missing), std::string::npos) << r.standard_error;

  // "D2_0" and "D20" spell the same macro letters (DTwoZero): the study refuses the pair.
  json a = read_json(case_files[0]), b = a;
  a["case"] = "D2_0";
  b["case"] = "D20";
  std::ofstream(dir + "/a.json") << a.dump();
  std::ofstream(dir + "/b.json") << b.dump();
  r = synthetic::run_program({"study", "--out", dir + "/s2", dir + "/a.json", dir + "/b.json"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.standard_error.find("DTwoZero"), std::string::npos) << r.standard_error;

  json truncated = read_json(case_files[0]);
  truncated["pooled"]["fits"].erase("profile");
  std::ofstream(dir + "/t.json") << truncated.dump();
  r = synthetic::run_program({"study", "--out", dir + "/s3", dir + "/t.json"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.standard_error.find("/pooled/fits/profile"), std::string::npos) << r.standard_error;
}

// Every read of a case file fails cleanly: with any one key of a case file removed, or its value replaced by a
// string, the study either runs or throws InputError naming the file and that key's JSON pointer; never an
// nlohmann exception (a case without /summary/bottom/modified_slope aborted the study, rc 134, naming no file).
// In-process (analyse_study) for speed: every key of the case except the repeats' own fits, which the study does
// not read, on a case of the mu_w = 0.3 diameter series so that the scaling collapse reads its repeats too.
TEST_F(ProgramStudy, EveryMissingOrMistypedFieldIsNamed) {
  using janssen::fit::CaseFile;
  using janssen::fit::InputError;
  const CaseFile good{case_files[0], read_json(case_files[0])}, other{case_files[1], read_json(case_files[1])};
  ASSERT_NO_THROW(janssen::fit::analyse_study({good, other}));
  std::vector<std::string> pointers;
  auto collect = [&](auto&& self, const json& j, const std::string& at) -> void {
    if (j.is_object()) {
      for (const auto& [key, value] : j.items()) {
        const std::string p = at + "/" + key;
        if (p.starts_with("/repeats/0/") && !p.starts_with("/repeats/0/analyses/scaling")) continue;
        pointers.push_back(p);
        self(self, value, p);
      }
    } else if (j.is_array() && !j.empty()) {
      if (at == "/repeats") pointers.push_back(at + "/0");
      self(self, j.front(), at + "/0");
    }
  };
  collect(collect, good.json, "");
  EXPECT_GT(pointers.size(), 1000u);
  std::size_t refused = 0;
  for (const std::string& p : pointers) {
    const json::json_pointer ptr(p);
    for (const bool erase : {true, false}) {
      CaseFile bad = good;
      if (erase && ptr.back() != "0")
        bad.json.at(ptr.parent_pointer()).erase(ptr.back());
      else if (erase)
        bad.json.at(ptr.parent_pointer()).clear();  // the repeats array emptied
      else
        bad.json.at(ptr) = "not a number";
      try {
        // The second case (another D at the same mu_w) only where the scaling collapse needs it: half the time.
        if (p.starts_with("/repeats") || p.starts_with("/geometry"))
          janssen::fit::analyse_study({bad, other});
        else
          janssen::fit::analyse_study({bad});
      } catch (const InputError& e) {
        ++refused;
        const std::string message = e.what();
        EXPECT_EQ(message.rfind(good.path + ": ", 0), 0u) << p << ": " << message;
        EXPECT_NE(message.find("'" + p), std::string::npos) << (erase ? "erased " : "string at ") << p << ": " << message;
      } catch (const std::exception& e) {
        ADD_FAILURE() << (erase ? "erased " : "string at ") << p << ": not an InputError: " << e.what();
      }
    }
  }
  EXPECT_GT(refused, 300u);  // 361 when written: most of /pooled and /over_repeats is not read
  // Through the program: exit 1, naming the file and the pointer.
  json truncated = good.json;
  truncated["summary"]["bottom"].erase("modified_slope");
  std::ofstream(dir + "/no-slope.json") << truncated.dump();
  const auto r = synthetic::run_program({"study", "--out", dir + "/s4", dir + "/no-slope.json"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.standard_error.find(dir + "/no-slope.json: missing '/summary/bottom/modified_slope"), std::string::npos)
      << r.standard_error;
}

}  // namespace

namespace {
// The trend fits use each case's repeat-level error (summary, sd/sqrt(n)) as weight and scale the covariance by
// max(1, chi^2/nu). Checked against the weighted least-squares formulas written out here: with w = 1/se^2,
// var(slope) = S / (S Sxx - Sx^2) (S = sum w, Sx = sum w x, Sxx = sum w x^2). One case's sigma_sat is moved by
// 10 of its errors, so that the cases scatter beyond their errors and the scale must exceed 1.
// Repeats that all give one value (a fraction of wall contacts at the Coulomb limit that is 0 in both) have no spread
// to round to: the macros read "0 (s.e.\ n/a)" there, as if an error were missing. They say the value is the same
// in every repeat, and the table gives its spread, 0. A k = D/(4 mu_w lambda) whose lambda no repeat resolves is
// "not resolved" in the macros and "n.r." in the table (it was "n/a (no estimate)", after "D/(4 mu_w lambda) =").
TEST_F(ProgramStudy, IdenticalRepeatsAndAnUnresolvedKAreSaidInWords) {
  std::vector<std::string> files = case_files;
  json edited = read_json(case_files[1]);  // D20_mu0.3
  edited["summary"]["wall"]["coulomb_fraction"] = {{"n", 2}, {"value", 0.0}, {"std_error", 0.0}, {"sd", 0.0},
                                                   {"t_quantile_95", 12.706}, {"ci95", {0.0, 0.0}}, {"status", "ok"}};
  edited["summary"]["stress_ratios"]["k_from_bottom_fit"] = {
      {"n", 2}, {"value", nullptr}, {"std_error", nullptr}, {"sd", nullptr}, {"t_quantile_95", nullptr},
      {"ci95", nullptr}, {"status", "not resolved"}, {"repeats_with_value", 0}, {"reason", "lambda not resolved in any repeat"}};
  files[1] = dir + "/edited.json";
  std::ofstream(files[1]) << edited.dump();
  std::vector<std::string> args{"study", "--out", dir + "/edited-study"};
  args.insert(args.end(), files.begin(), files.end());
  const auto r = synthetic::run_program(args);
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  std::stringstream macros, table;
  macros << std::ifstream(dir + "/edited-study/macros.tex").rdbuf();
  table << std::ifstream(dir + "/edited-study/table-analyses.tex").rdbuf();
  const std::string text = macros.str(), rows = table.str();
  EXPECT_EQ(text.find("s.e.\\ n/a"), std::string::npos) << text;
  EXPECT_NE(text.find("\\newcommand{\\CoulombFractionPMCaseDTwoZeroMuZeroPointThree}{\\ensuremath{0}~(the same in all 2 "
                      "repeats)}"), std::string::npos) << text;
  EXPECT_NE(text.find("\\newcommand{\\CoulombFractionErrCaseDTwoZeroMuZeroPointThree}{0 (identical repeats)}"),
            std::string::npos);
  EXPECT_NE(text.find("\\newcommand{\\CoulombFractionCaseDTwoZeroMuZeroPointThree}{0}"), std::string::npos);
  EXPECT_NE(text.find("\\newcommand{\\KFromBottomFitPMCaseDTwoZeroMuZeroPointThree}{not resolved}"), std::string::npos);
  const std::size_t row = rows.find("D20\\_mu0.3 &");
  ASSERT_NE(row, std::string::npos) << rows;
  EXPECT_NE(rows.find("\\ensuremath{0 \\pm 0}", row), std::string::npos) << rows;
  EXPECT_LT(rows.find("\\ensuremath{0 \\pm 0}", row), rows.find("\\\\", row)) << rows;  // in that row
  EXPECT_EQ(rows.find("s.e.\\ n/a"), std::string::npos) << rows;
}

TEST_F(ProgramStudy, TrendCovarianceIsScaledByReducedChiSquare) {
  std::vector<std::string> moved_files = case_files;
  json moved = read_json(case_files[1]);  // D20_mu0.3, the middle of the D series
  json& sat = moved["summary"]["bottom"]["janssen"]["saturation_stress_Pa"];
  sat["value"] = sat["value"].get<double>() + 10.0 * sat["std_error"].get<double>();
  moved_files[1] = dir + "/moved.json";
  std::ofstream(moved_files[1]) << moved.dump();
  std::vector<std::string> args{"study", "--out", dir + "/moved-study"};
  args.insert(args.end(), moved_files.begin(), moved_files.end());
  const auto r = synthetic::run_program(args);
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  const json j = read_json(dir + "/moved-study/study.json");
  double s = 0, sx = 0, sxx = 0;
  for (int k : {0, 1, 2}) {  // D = 16, 20, 24 d at mu_w = 0.3
    const json c = k == 1 ? moved : read_json(case_files[k]);
    const double se = c["summary"]["bottom"]["janssen"]["saturation_stress_Pa"]["std_error"].get<double>();
    const double x = c["geometry"]["diameter_m"].get<double>(), w = 1.0 / (se * se);
    s += w;
    sx += w * x;
    sxx += w * x * x;
  }
  bool seen = false;
  for (const json& t : j.at("trends")) {
    if (t.at("source") != "bottom" || t.at("relation") != "saturation_stress_vs_diameter" || t.at("group") != "0.3") continue;
    seen = true;
    const json& fit = t.at("fit");
    const double reduced = fit.at("reduced_chi2").get<double>();
    EXPECT_GT(reduced, 1.0);
    EXPECT_DOUBLE_EQ(fit.at("covariance_scale").get<double>(), reduced);
    const double expected_se = std::sqrt(s / (s * sxx - sx * sx) * reduced);
    EXPECT_NEAR(fit.at("slope").at("std_error").get<double>(), expected_se, 1e-6 * expected_se);
  }
  EXPECT_TRUE(seen);
  // Lambda and k have their own trends, so that phi cannot make them.
  std::set<std::string> relations;
  for (const json& t : j.at("trends")) relations.insert(t.at("relation").get<std::string>());
  for (const char* rel : {"lambda_vs_diameter", "lambda_vs_inverse_wall_friction", "janssen_k_vs_diameter",
                          "janssen_k_vs_wall_friction"})
    EXPECT_TRUE(relations.count(rel)) << rel;
}
}  // namespace

namespace {
// Scaling collapse (study.json scaling_collapse): Janssen's law in sigma_zz/(rho_b g D) against s/D is
// (lambda/D)(1 - exp(-(s/D)/(lambda/D))) with lambda/D = 1/(4 mu_w k), the same for every D at one k. The three
// mu_w = 0.3 cases (D = 16, 20, 24 d, k = 0.5) must collapse to within noise: 2 Pa on stresses of 50-1000 Pa and
// linear interpolation between slabs, a few per cent at most (10 % allowed at the shallowest grid point, 3 % on
// average). A fourth case at D = 28 d with k = 0.25 (lambda/D doubled) must not: its curve lies up to twice
// as high, a spread of tens of per cent.
TEST_F(ProgramStudy, ScalingCollapseAcrossDiameters) {
  std::vector<std::string> args{"study", "--out", dir + "/collapse"};
  args.insert(args.end(), case_files.begin(), case_files.end());
  auto r = synthetic::run_program(args);
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  auto group_of = [](const json& study) {
    for (const json& g : study.at("scaling_collapse"))
      if (g.at("group") == "0.3") return g;
    return json();
  };
  const json same = group_of(read_json(dir + "/collapse/study.json"));
  ASSERT_FALSE(same.is_null());
  EXPECT_EQ(same.at("cases").size(), 3u);
  EXPECT_LT(same.at("max_relative_spread").get<double>(), 0.10);
  EXPECT_LT(same.at("mean_relative_spread").get<double>(), 0.03);

  RunFileSpec s;
  s.silo.diameter_m = 28 * s.silo.particle_diameter_m;
  s.silo.janssen_k = 0.25;
  s.max_fill_m = 5.0 * s.silo.lambda();
  std::vector<std::string> case_args{"case", "--name", "D28_mu0.3", "--out", dir + "/cases"};
  for (unsigned long seed = 1; seed <= 2; ++seed) {
    s.seed = 500 + seed;
    const std::string path = dir + "/D28_" + std::to_string(seed) + ".h5";
    synthetic::write_run_file(path, s);
    case_args.push_back(path);
  }
  r = synthetic::run_program(case_args);
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  args.push_back(dir + "/cases/D28_mu0.3.json");
  args[2] = dir + "/collapse-broken";
  r = synthetic::run_program(args);
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  const json broken = group_of(read_json(dir + "/collapse-broken/study.json"));
  EXPECT_EQ(broken.at("cases").size(), 4u);
  EXPECT_GT(broken.at("max_relative_spread").get<double>(), 0.2);
  std::ifstream macros_in(dir + "/collapse/macros.tex");
  std::stringstream macros;
  macros << macros_in.rdbuf();
  EXPECT_NE(macros.str().find("\\newcommand{\\CollapseMaxSpreadGroupMuZeroPointThree}{"), std::string::npos);
}
}  // namespace
