// Strict reading of a YAML scene: every value is checked when read, every error names the key path, the
// value and what was expected, and keys that nobody read are reported as unknown (typos do not pass).
#pragma once

#include <cstdint>
#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "types.hpp"

namespace dem {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A predicate on a number with the words that say what it expects ("a number > 0").
struct NumberRule {
  std::function<bool(double)> ok;
  std::string expected;
};
NumberRule positive();
NumberRule non_negative();
NumberRule in_open_interval(double lo, double hi);
NumberRule in_interval(double lo, double hi);       // closed
NumberRule in_half_open(double lo, double hi);      // (lo, hi]

class MapReader {
 public:
  // `node` must be a map or absent (null/undefined: an empty map). `path` is its dotted key path ("" = root).
  MapReader(const YAML::Node& node, std::string path);

  // Whether the key is present with a value (not null). Asking makes the key known to finish(): a known key
  // may be null (absent) even where this reader did not read it (container.diameter without a cylinder).
  bool has(const std::string& key) const;
  MapReader map(const std::string& key);  // a sub-map (absent = empty)
  double number(const std::string& key, double fallback, const NumberRule& rule, const std::string& unit);
  double required_number(const std::string& key, const NumberRule& rule, const std::string& unit);
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t min, std::int64_t max);
  bool boolean(const std::string& key, bool fallback);
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& options);
  Vec3 vec3(const std::string& key, const Vec3& fallback, const std::string& unit);
  std::vector<double> numbers(const std::string& key, const NumberRule& rule, const std::string& unit);
  // A list of maps; each element is read by `read(element_reader, index)`.
  void list_of_maps(const std::string& key, const std::function<void(MapReader&, std::size_t)>& read);
  // The value of a key as messages quote it (yaml_value_text), for errors about keys that conflict.
  std::string value_text(const std::string& key) const;
  // The same with the key's unit after it when the value is a number or a list of numbers ("'0.05' m",
  // "[0.01, 0.01] m"); a value of another type is quoted alone (a unit after 'abc' would be no unit of it).
  std::string value_text(const std::string& key, const std::string& unit) const;
  // Throws for any key of this map that was not read, whatever its value (null too), unless it is null and
  // was asked about (has()): a typo with an empty value is an unknown key.
  void finish() const;

  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& expected) const;

 private:
  YAML::Node node_;
  std::string path_;
  std::set<std::string> read_;
  mutable std::set<std::string> asked_;  // keys has() was asked about
};

std::string yaml_value_text(const YAML::Node& node);  // how a value is quoted in error messages, on one line
// A map key as messages name it: its text if it is a scalar, else its value text on one line ("[a]").
std::string yaml_key_text(const YAML::Node& key);

// Applies "a.b.c=value" to a YAML tree (value parsed as YAML; numeric components index lists).
void apply_override(YAML::Node& root, const std::string& assignment);

// Loads a YAML file, rejecting duplicate keys, with errors that name the file.
YAML::Node load_yaml_file(const std::string& path);

}  // namespace dem
