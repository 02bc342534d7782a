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
}  // namespace

std::string significant(double value, int significant_digits) {
  if (!std::isfinite(value)) return "n/a";  // text for the paper: a missing number, never "nan"
  if (value == 0.0) return "0";
  const int e = decimal_exponent(value);
  if (e < -3 || e >= 6) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*e", significant_digits - 1, value);
    return buf;
  }
  return fixed(value, significant_digits - 1 - e);
}

std::pair<std::string, std::string> rounded(double value, double std_error) {
  if (!std::isfinite(value)) return {"n/a", "n/a"};
  if (!std::isfinite(std_error) || std_error <= 0.0) return {significant(value, 3), std::isfinite(std_error) ? "0" : "n/a"};
  // Two significant digits of the uncertainty fix the last decimal of both (Particle Data Group practice
  // simplified: always two digits).
  const int decimals = 1 - decimal_exponent(std_error);
  if (decimals >= 0) return {fixed(value, decimals), fixed(std_error, decimals)};
  const double unit = std::pow(10.0, -decimals);
  return {fixed(std::round(value / unit) * unit, 0), fixed(std::round(std_error / unit) * unit, 0)};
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
  add(prefix + suffix, v);
  add(prefix + "Err" + suffix, e);
  add(prefix + "PM" + suffix, "\\ensuremath{" + v + " \\pm " + e + "}");
}

std::string MacroFile::text(const std::string& header_comment) const {
  std::ostringstream out;
  std::istringstream header(header_comment);
  for (std::string line; std::getline(header, line);) out << "% " << line << '\n';
  for (const auto& [name, value] : macros_) out << "\\newcommand{\\" << name << "}{" << value << "}\n";
  return out.str();
}

}  // namespace janssen::fit::latex
