#include "latex.hpp"

#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace janssen::fit::latex {

std::string letters_only(const std::string& label) {
  static const std::array<const char*, 10> digit_words{"Zero", "One", "Two", "Three", "Four",
                                                       "Five", "Six", "Seven", "Eight", "Nine"};
  std::string out;
  bool capitalise_next = true;
  for (char c : label) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalpha(u)) {
      out += capitalise_next ? static_cast<char>(std::toupper(u)) : c;
      capitalise_next = false;
    } else if (std::isdigit(u)) {
      out += digit_words[static_cast<std::size_t>(c - '0')];
      capitalise_next = true;
    } else if (c == '.') {
      out += "Point";
      capitalise_next = true;
    } else if (c == '+') {
      out += "Plus";
      capitalise_next = true;
    } else if (c == '-' || c == '_' || c == ' ' || c == '/' || c == ',' || c == '=') {
      capitalise_next = true;
    } else {
      throw std::invalid_argument("label '" + label + "' has a character ('" + std::string(1, c) +
                                  "') that has no letters-only macro spelling");
    }
  }
  if (out.empty()) throw std::invalid_argument("label '" + label + "' gives an empty macro name");
  return out;
}

namespace {
std::string fixed(double value, int decimals) {
  decimals = std::max(decimals, 0);
  const double scale = std::pow(10.0, decimals);
  double r = std::round(value * scale) / scale;
  if (r == 0.0) r = 0.0;  // no "-0.00" for a small negative value
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, r);
  return buf;
}

int decimal_exponent(double x) { return static_cast<int>(std::floor(std::log10(std::fabs(x)))); }

// Groups the integer part of a fixed-notation number in threes with "{,}" (a comma that is not followed by
// a space in math mode, and a plain comma in text) from five digits on: "12{,}350", "1234".
std::string grouped(const std::string& number) {
  const std::size_t sign = (!number.empty() && number[0] == '-') ? 1 : 0;
  const std::size_t point = number.find('.');
  const std::size_t int_end = point == std::string::npos ? number.size() : point;
  const std::size_t digits = int_end - sign;
  if (digits < 5) return number;
  std::string out = number.substr(0, sign);
  for (std::size_t i = 0; i < digits; ++i) {
    if (i > 0 && (digits - i) % 3 == 0) out += "{,}";
    out += number[sign + i];
  }
  return out + number.substr(int_end);
}

// m x 10^e as LaTeX that reads the same in text and in math: \ensuremath{3.36\times10^{5}}.
std::string scientific(double value, int significant_digits) {
  int e = decimal_exponent(value);
  std::string mantissa = fixed(value / std::pow(10.0, e), significant_digits - 1);
  if (mantissa == "10" || mantissa.rfind("10.", 0) == 0 || mantissa == "-10" || mantissa.rfind("-10.", 0) == 0) {
    ++e;  // 9.996e5 rounds to 10.0e5: renormalise to 1.00e6
    mantissa = fixed(value / std::pow(10.0, e), significant_digits - 1);
  }
  return "\\ensuremath{" + mantissa + "\\times10^{" + std::to_string(e) + "}}";
}

// Fixed notation for 1e-4 <= |x| < 1e6, otherwise scientific: the same range in every table and macro.
bool needs_scientific(double x) {
  const double a = std::fabs(x);
  return a != 0.0 && (a < 1e-4 || a >= 1e6);
}
}  // namespace

std::string not_available(const std::string& reason) { return "n/a (" + reason + ")"; }

std::string significant(double value, int significant_digits) {
  if (!std::isfinite(value)) return "n/a";
  if (value == 0.0) return "0";
  if (needs_scientific(value)) return scientific(value, significant_digits);
  const int e = decimal_exponent(value);
  const int decimals = significant_digits - 1 - e;
  // Digits left of the point beyond the significant ones are rounded away: 336123 -> "336{,}000".
  const double unit = std::pow(10.0, -decimals);
  std::string s = decimals >= 0 ? fixed(value, decimals) : fixed(std::round(value / unit) * unit, 0);
  // Rounding may carry into a new digit (99.96 -> "100.0"): keep the count of significant digits ("100").
  if (decimals >= 1 && decimal_exponent(std::stod(s)) > e) s = fixed(value, decimals - 1);
  return grouped(s);
}

std::pair<std::string, std::string> rounded(double value, double std_error) {
  if (!std::isfinite(value)) return {"n/a", "n/a"};
  if (!std::isfinite(std_error) || std_error <= 0.0) return {significant(value, 3), "n/a"};
  // Two significant digits of the uncertainty fix the last decimal of both (Particle Data Group practice
  // simplified: always two digits).
  const int decimals = 1 - decimal_exponent(std_error);
  // Outside the fixed range each of the two is written m x 10^e on its own, the value with as many digits
  // as reach the uncertainty's second digit.
  const std::string error_text = needs_scientific(std_error) ? scientific(std_error, 2)
                                 : decimals >= 0            ? fixed(std_error, decimals)
                                                            : grouped(fixed(std::round(std_error / std::pow(10.0, -decimals)) * std::pow(10.0, -decimals), 0));
  if (needs_scientific(value)) {
    const int digits = decimal_exponent(value) + decimals + 1;
    // A value written m x 10^e takes its error in the same form; one below the error's last digit is "0.00".
    if (digits >= 1) return {scientific(value, digits), scientific(std_error, 2)};
    return {fixed(value, decimals), error_text};
  }
  if (decimals >= 0) return {fixed(value, decimals), error_text};
  // The value rounded to the error's second digit left of the point: 2036 +- 1.1e6 -> "0".
  const double unit = std::pow(10.0, -decimals);
  return {grouped(fixed(std::round(value / unit) * unit, 0)), error_text};
}

// Value and error in one form, fixed or scientific, set by the larger of the two: written apart they mixed
// forms ("0.000262 \pm 8.5\times10^{-5}", "3\times10^{-5} \pm 2.0\times10^{-4}" in the model-free table).
// Both fixed: "0.000262 \pm 0.000085"; both scientific with one exponent: "(3.36 \pm 0.12)\times10^{6}".
std::string plus_minus(double value, double std_error) {
  if (!std::isfinite(value)) return not_available("no finite estimate");
  const auto [v, e] = rounded(value, std_error);
  if (e == "n/a") return v + " (s.e.\\ n/a)";
  const double larger = std::max(std::fabs(value), std_error);
  if (!needs_scientific(larger)) {
    if (!needs_scientific(std_error) && !needs_scientific(value)) return "\\ensuremath{" + v + " \\pm " + e + "}";
    const int decimals = 1 - decimal_exponent(std_error);  // the error's second significant digit
    return "\\ensuremath{" + fixed(value, decimals) + " \\pm " + fixed(std_error, decimals) + "}";
  }
  int exponent = decimal_exponent(larger);
  int decimals = 1 - (decimal_exponent(std_error) - exponent);
  if (std::fabs(std::stod(fixed(larger / std::pow(10.0, exponent), decimals))) >= 10.0) {
    ++exponent;  // 9.996e6 rounds to 10.00e6: one exponent up
    decimals = 1 - (decimal_exponent(std_error) - exponent);
  }
  const double unit = std::pow(10.0, exponent);
  return "\\ensuremath{(" + fixed(value / unit, decimals) + " \\pm " + fixed(std_error / unit, decimals) +
         ")\\times10^{" + std::to_string(exponent) + "}}";
}

std::string compact(double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  return buf;
}

std::string escape_text(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '_': case '%': case '&': case '#': case '$': case '{': case '}': out += '\\'; out += c; break;
      case '\\': out += "\\textbackslash{}"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '~': out += "\\textasciitilde{}"; break;
      default: out += c;
    }
  }
  return out;
}

void MacroFile::add(const std::string& name, const std::string& text) {
  if (name.empty()) throw std::invalid_argument("empty macro name");
  for (char c : name)
    if (!std::isalpha(static_cast<unsigned char>(c))) throw std::invalid_argument("macro name '" + name + "' is not letters only");
  if (!macros_.emplace(name, text).second) throw std::invalid_argument("macro \\" + name + " defined twice");
}

void MacroFile::add_with_error(const std::string& prefix, const std::string& suffix, double value, double std_error) {
  const auto [v, e] = rounded(value, std_error);
  add(prefix + suffix, v == "n/a" ? not_available("no finite estimate") : v);
  add(prefix + "Err" + suffix, e == "n/a" ? not_available("no finite standard error") : e);
  add(prefix + "PM" + suffix, plus_minus(value, std_error));
}

std::string MacroFile::text(const std::string& header_comment) const {
  std::ostringstream out;
  std::istringstream header(header_comment);
  for (std::string line; std::getline(header, line);) out << "% " << line << '\n';
  for (const auto& [name, value] : macros_) out << "\\newcommand{\\" << name << "}{" << value << "}\n";
  return out.str();
}

}  // namespace janssen::fit::latex
