// janssen-fit: fits the Janssen and modified Janssen models to DEM run files (docs/fit.md).
//   janssen-fit case --name NAME --out DIR RUN.h5...   per-repeat and pooled fits of one case -> DIR/NAME.json
//   janssen-fit study --out DIR CASE.json...           trends across cases, LaTeX tables and macros
// Exit codes: 0 success, 1 bad input (file, schema, too few points), 2 usage error,
// 3 a fit did not converge (the JSON is still written), 4 output could not be written.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <set>

#include <CLI/CLI.hpp>

#include "case_analysis.hpp"
#include "durable_rename.hpp"
#include "latex.hpp"
#include "run_file.hpp"
#include "study.hpp"

namespace {

using namespace janssen::fit;

constexpr int exit_bad_input = 1;
constexpr int exit_usage = 2;
constexpr int exit_not_converged = 3;
constexpr int exit_output = 4;

struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Each written as PATH.part, then all renamed to their PATHs once every one is written (one directory: each
// rename atomic), so that a full disk, an unwritable file or a kill leaves no truncated file under a final name
// that Make or a later study would read as a result, and a set of outputs (the study's study.json, macros.tex
// and tables) is not left half new, half older: a failed write removes every PATH.part and leaves the older
// PATHs as they were. The study wrote and renamed its files one by one, so one that failed (a directory in its
// place) left the new study.json and macros.tex beside the older tables.
void write_all(const std::vector<std::pair<std::filesystem::path, std::string>>& files) {
  std::error_code ignored;
  const auto part_of = [](const std::filesystem::path& p) { return std::filesystem::path(p.string() + ".part"); };
  const auto remove_parts = [&](std::size_t from) {
    for (std::size_t k = from; k < files.size(); ++k)  // not a directory in a .part's place: not ours
      if (!std::filesystem::is_directory(part_of(files[k].first), ignored))
        std::filesystem::remove(part_of(files[k].first), ignored);
  };
  // A directory in an output's place would fail its rename only after the others were renamed: refused first.
  for (const auto& [path, text] : files)
    if (std::filesystem::is_directory(path, ignored))
      throw OutputError("cannot write " + path.string() + ": a directory is in its place; remove it (no output "
                        "was written, the older ones are as they were)");
  for (std::size_t k = 0; k < files.size(); ++k) {
    const std::filesystem::path part = part_of(files[k].first);
    std::ofstream out(part);
    out << files[k].second;
    out.close();
    if (!out) {
      remove_parts(0);
      throw OutputError("cannot write " + part.string() +
                        " (disk full, quota exceeded, or not writable?); no output was renamed into place, the "
                        "older ones are as they were");
    }
  }
  for (std::size_t k = 0; k < files.size(); ++k) {
    std::error_code ec;
    durable::sync_and_rename(part_of(files[k].first), files[k].first, ec);
    if (ec) {
      remove_parts(k);
      std::string left = "; no output was renamed into place, the older ones are as they were";
      if (k > 0) {  // some are new already: remove the whole set rather than leave new and older side by side
        for (const auto& [path, text] : files) std::filesystem::remove(path, ignored);
        left = "; removed every output of this set so that no mix of new and older ones is left";
      }
      throw OutputError("cannot rename " + part_of(files[k].first).string() + " to " + files[k].first.string() +
                        ": " + ec.message() + left);
    }
  }
}

void write_text(const std::filesystem::path& path, const std::string& text) { write_all({{path, text}}); }

std::filesystem::path output_directory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create output directory " + dir + ": " + ec.message());
  return dir;
}

struct CaseOptions {
  std::string name;
  std::string out_dir;
  std::vector<std::string> run_files;
  // --density and --criterion by name, turned into settings.density and settings.criterion by run_case. CLI11's
  // CheckedTransformer took the enums' numbers too (--criterion 2 was bic, --density 0 fixed, both exit 0), and
  // its --help and messages showed them: "ENUM:value in {aic->0,aicc->1,bic->2} OR {0,1,2}".
  std::string density = "fixed";
  std::string criterion = "aicc";
  bool quiet = false;  // no summary on stdout
  CaseSettings settings;
};

const std::map<std::string, DensityMode>& density_modes() {
  static const std::map<std::string, DensityMode> m{{"fixed", DensityMode::Fixed}, {"free", DensityMode::Free}};
  return m;
}
const std::map<std::string, Criterion>& criteria() {
  static const std::map<std::string, Criterion> m{
      {"aic", Criterion::AIC}, {"aicc", Criterion::AICc}, {"bic", Criterion::BIC}};
  return m;
}

int run_case(CaseOptions o) {
  o.settings.density = density_modes().at(o.density);  // the names were checked when parsed
  o.settings.criterion = criteria().at(o.criterion);
  if (o.name.find('/') != std::string::npos) throw CLI::ValidationError("--name", "a case name may not contain '/'");
  try {
    janssen::fit::latex::letters_only(o.name);  // the study needs a macro spelling; fail early
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError("--name", e.what());
  }
  std::vector<RunData> runs;
  for (const std::string& f : o.run_files) runs.push_back(read_run_file(f, o.settings.assignment, o.settings.min_points));
  const CaseResult result = analyse_case(o.name, runs, o.settings);
  const auto path = output_directory(o.out_dir) / (o.name + ".json");
  write_text(path, result.json.dump(2) + "\n");
  // The summary on stdout: the workflow's rules send it to their logs and nothing parses it (docs/fit.md).
  if (!o.quiet) std::cout << janssen::fit::case_summary_text(result.json, path.string()) << std::flush;
  if (!result.unconverged.empty()) {
    std::cerr << "janssen-fit: " << result.unconverged.size() << " fit(s) did not converge (results in " << path.string()
              << " are marked converged: false):\n";
    for (const std::string& line : result.unconverged) std::cerr << "  " << line << '\n';
    return exit_not_converged;
  }
  return 0;
}

int run_study(const std::string& out_dir, const std::vector<std::string>& case_files,
              const std::vector<std::string>& trend_exclude) {
  std::vector<CaseFile> cases;
  for (const std::string& f : case_files) cases.push_back(read_case_file(f));
  const StudyOutput study = analyse_study(cases, std::set<std::string>(trend_exclude.begin(), trend_exclude.end()));
  const auto dir = output_directory(out_dir);
  std::vector<std::pair<std::filesystem::path, std::string>> files = {{dir / "study.json", study.json.dump(2) + "\n"},
                                                                       {dir / "macros.tex", study.macros}};
  for (const auto& [name, text] : study.tables) files.emplace_back(dir / name, text);
  write_all(files);  // all or none: never this study's study.json beside an older study's tables
  std::cout << "janssen-fit: wrote study.json, macros.tex and " << study.tables.size() << " tables in " << dir.string()
            << '\n';
  return 0;
}

// A finite number above `low` (or at it, `inclusive`), `what` naming it in the message ("a depth", "an integer").
// CLI11's NonNegativeNumber and PositiveNumber print their upper end, DBL_MAX, in full ("not in range 0.000000 to
// 1797693...") and let "nan" through (which --min-profile-depth then took for its default, 2 d).
CLI::Validator at_least(double low, bool inclusive, const std::string& what, const std::string& unit = "",
                        bool integer = false) {
  const std::string expected =
      "expected " + what + (inclusive ? " >= " : " > ") + number_text(low) + (unit.empty() ? "" : " " + unit);
  auto check = [=](std::string& text) -> std::string {
    double v = 0.0;
    long long n = 0;
    const bool parsed = integer ? CLI::detail::lexical_cast(text, n) && n <= std::numeric_limits<int>::max()
                                : CLI::detail::lexical_cast(text, v);
    if (integer) v = static_cast<double>(n);
    if (!parsed || !std::isfinite(v) || (inclusive ? v < low : v <= low))
      return expected + (integer ? " (at most " + std::to_string(std::numeric_limits<int>::max()) + ")" : "") +
             ", got '" + text + "'";
    return {};
  };
  return CLI::Validator(check, inclusive && low == 0.0 ? "NONNEGATIVE" : "POSITIVE");
}

// --out '' was taken after the fits were done and failed as "cannot create output directory : Invalid argument"
// (exit 4, an output error): it is a usage error, refused before any file is read.
CLI::Validator output_directory_name() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return text.empty() ? "got '', expected the output directory (created if missing)" : "";
      },
      "");
}

void add_case_options(CLI::App& cmd, CaseOptions& o) {
  CaseSettings& s = o.settings;
  cmd.add_option("--name", o.name, "case name: letters, digits, '.', '+' and the separators '-', '_', ',', '=' and space (docs/fit.md); "
                 "output DIR/NAME.json")->required();
  cmd.add_option("--out", o.out_dir, "output directory")->required()->check(output_directory_name());
  cmd.add_option("runs", o.run_files, "run files (HDF5, docs/run-file.md), one per repeat")
      ->required();  // missing files are reported by the reader (exit 1), not as a usage error
  cmd.add_flag("--quiet", o.quiet, "print nothing on stdout (the summary of what was fitted); errors still go to stderr");
  cmd.add_option("--assignment", s.assignment, "slab profile: branch (reference) or centre")
      ->check(CLI::IsMember({"branch", "centre"}))
      ->capture_default_str();
  cmd.add_option("--density", o.density, "rho_b fixed from the measured packing fraction, or free")
      ->check(CLI::IsMember(density_modes()))
      ->capture_default_str();
  cmd.add_option("--criterion", o.criterion, "model-selection criterion: aicc, aic or bic")
      ->check(CLI::IsMember(criteria()))
      ->capture_default_str();
  cmd.add_option("--selection-threshold", s.selection_threshold,
                 "criterion margin by which a modified model must beat Janssen")
      ->check(at_least(0.0, true, "a number"))
      ->capture_default_str();
  cmd.add_option("--min-points", s.min_points, "fewest points of any fitted curve")
      ->check(CLI::Range(default_min_points, std::size_t{1000000}))
      ->capture_default_str();
  cmd.add_option("--min-profile-depth", s.min_profile_depth_m,
                 "leave out slabs with depth <= this [m] (default: two particle diameters)")
      ->check(at_least(0.0, true, "a depth", "m"))
      ->default_str("2 d");
  cmd.add_option("--max-iterations", s.max_iterations, "solver iterations per fit before it counts as not converged")
      ->check(at_least(1.0, true, "an integer", "", true))
      ->capture_default_str();
  cmd.add_option("--saturation-depth-ratio", s.saturation.min_depth_over_lambda,
                 "saturated needs max depth / lambda >= this")
      ->check(at_least(0.0, false, "a ratio"))
      ->capture_default_str();
  cmd.add_option("--saturation-max-rel-error", s.saturation.max_lambda_relative_error,
                 "saturated needs se(lambda)/lambda <= this")
      ->check(at_least(0.0, false, "a relative error"))
      ->capture_default_str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"janssen-fit: Janssen and modified Janssen fits of DEM silo runs (docs/fit.md)"};
  app.set_version_flag("--version", std::string(JANSSEN_VERSION_STRING));
  app.require_subcommand(1);
  CaseOptions case_options;
  CLI::App* case_cmd = app.add_subcommand("case", "fit every repeat of one case and the pooled repeats");
  add_case_options(*case_cmd, case_options);
  std::string study_out;
  std::vector<std::string> case_files;
  CLI::App* study_cmd = app.add_subcommand("study", "trends across cases, LaTeX tables and macros");
  study_cmd->add_option("--out", study_out, "output directory")->required()->check(output_directory_name());
  study_cmd->add_option("cases", case_files, "case JSON files written by janssen-fit case")->required();
  std::vector<std::string> trend_exclude;
  study_cmd->add_option("--trend-exclude", trend_exclude,
                        "case names tabulated but left out of the trend fits (repeatable)")
      ->expected(1)
      ->allow_extra_args(false);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : exit_usage;
  }
  try {
    if (case_cmd->parsed()) return run_case(case_options);
    return run_study(study_out, case_files, trend_exclude);
  } catch (const InputError& e) {
    std::cerr << "janssen-fit: error: " << e.what() << '\n';
    return exit_bad_input;
  } catch (const CLI::ValidationError& e) {
    std::cerr << "janssen-fit: error: " << e.what() << '\n';
    return exit_usage;
  } catch (const OutputError& e) {
    std::cerr << "janssen-fit: error: " << e.what() << '\n';
    return exit_output;
  }
}
