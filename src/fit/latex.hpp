// LaTeX output helpers: macro names made of letters only, numbers rounded to their uncertainty, and a
// macro file that refuses invalid or duplicate names. The naming scheme is documented in docs/fit.md.
#pragma once

#include <map>
#include <string>
#include <utility>

namespace janssen::fit::latex {

// Maps a case name (or any label) to letters: a letter is kept, and upper-cased at the start of the label
// and after a separator ('-', '_', ' ', '/', ',', '=') or a digit; each digit becomes its English word
// (0 -> Zero, ..., 9 -> Nine); '.' becomes Point, '+' Plus; any other character is an error.
// Example: "D20_mu0.3" -> "DTwoZeroMuZeroPointThree". Throws std::invalid_argument.
std::string letters_only(const std::string& label);

// The paper's one number formatter (study/scripts/texnumbers.py is its Python twin; both are checked against
// the shared cases of tests/fit/number_format_cases.tsv). Rules: fixed notation for 1e-4 <= |x| < 1e6 with the
// integer part grouped in threes by "{,}" from five digits on ("12{,}350"), otherwise
// "\ensuremath{3.36\times10^{5}}"; a value that is not finite is "n/a", never "nan" or "inf".

// Value and uncertainty rounded to the uncertainty's second significant digit ("981", "12"), or the value
// alone to 3 significant digits with "n/a" as the second string when the uncertainty is not finite or not
// positive.
std::pair<std::string, std::string> rounded(double value, double std_error);
// A number to `significant` significant digits ("n/a" when it is not finite).
std::string significant(double value, int significant_digits);
// "\ensuremath{v \pm e}" from rounded(); "v (s.e.\ n/a)" without a finite uncertainty; "n/a (no finite
// estimate)" without a finite value.
std::string plus_minus(double value, double std_error);
// "n/a (reason)": what the paper prints where a number cannot be given.
std::string not_available(const std::string& reason);

// Shortest faithful form (printf %.6g): labels such as "0.3" or "20".
std::string compact(double value);

// Escapes LaTeX special characters in text (case names in tables).
std::string escape_text(const std::string& text);

class MacroFile {
 public:
  // Adds \newcommand{\name}{text}; name must be letters only and new (std::invalid_argument otherwise).
  void add(const std::string& name, const std::string& text);
  // Adds name (rounded value), nameErr (rounded uncertainty) and namePM (value \pm error, in math).
  // `prefix` + {"", "Err", "PM"} + `suffix` form the names.
  void add_with_error(const std::string& prefix, const std::string& suffix, double value, double std_error);
  std::string text(const std::string& header_comment) const;
  std::size_t size() const { return macros_.size(); }

 private:
  std::map<std::string, std::string> macros_;
};

}  // namespace janssen::fit::latex
