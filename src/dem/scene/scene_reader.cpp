#include "scene/scene_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace dem {

namespace {
std::string fmt(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}
}  // namespace

namespace {
// Levenshtein distance (insertions, deletions, substitutions), for the nearest known key of an unknown one.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

NumberRule positive() { return {[](double v) { return v > 0; }, "a number > 0"}; }
NumberRule non_negative() { return {[](double v) { return v >= 0; }, "a number >= 0"}; }
NumberRule in_open_interval(double lo, double hi) {
  return {[=](double v) { return v > lo && v < hi; }, "a number in (" + fmt(lo) + ", " + fmt(hi) + ")"};
}
NumberRule in_interval(double lo, double hi) {
  return {[=](double v) { return v >= lo && v <= hi; }, "a number in [" + fmt(lo) + ", " + fmt(hi) + "]"};
}
NumberRule in_half_open(double lo, double hi) {
  return {[=](double v) { return v > lo && v <= hi; }, "a number in (" + fmt(lo) + ", " + fmt(hi) + "]"};
}

namespace {
// A parsed node keeps the style it was written in, and the emitter follows it over YAML::Flow: a list written
// one element per line would be quoted over several lines.
void set_flow_style(YAML::Node node) {
  if (node.IsSequence()) {
    node.SetStyle(YAML::EmitterStyle::Flow);
    for (YAML::Node element : node) set_flow_style(element);
  } else if (node.IsMap()) {
    node.SetStyle(YAML::EmitterStyle::Flow);
    for (auto kv : node) {
      set_flow_style(kv.first);
      set_flow_style(kv.second);
    }
  }
}

// A quoted scalar ("1e-5", '3') or one tagged !!str is a string, whatever it spells: yaml-cpp gives a quoted
// scalar the non-specific tag "!" and a plain one "?" (nodes built in code have no tag).
bool is_string_scalar(const YAML::Node& n) {
  return n.IsScalar() && (n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str");
}

// The value as a message about a number or a boolean quotes it: a quoted string says so.
std::string typed_value_text(const YAML::Node& n) {
  return yaml_value_text(n) + (is_string_scalar(n) ? " (quoted: a string)" : "");
}
}  // namespace

std::string yaml_value_text(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "(nothing)";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  YAML::Node copy = YAML::Clone(node);
  set_flow_style(copy);
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << copy;
  return e.c_str();
}

std::string yaml_key_text(const YAML::Node& key) { return key.IsScalar() ? key.Scalar() : yaml_value_text(key); }

MapReader::MapReader(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap())
    throw SceneError("scene key '" + (path_.empty() ? std::string("(root)") : path_) + "': got " +
                     yaml_value_text(node_) + ", expected a map of keys");
}

void MapReader::fail(const std::string& key, const std::string& value, const std::string& expected) const {
  throw SceneError("scene key '" + key_path(key) + "': got " + value + ", expected " + expected);
}

bool MapReader::has(const std::string& key) const {
  asked_.insert(key);
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

std::string MapReader::value_text(const std::string& key) const {
  return yaml_value_text(node_.IsMap() ? node_[key] : YAML::Node());
}

namespace {
bool parse_double(const YAML::Node& n, double& out);
}  // namespace

std::string MapReader::value_text(const std::string& key, const std::string& unit) const {
  const YAML::Node n = node_.IsMap() ? node_[key] : YAML::Node();
  auto is_number = [](const YAML::Node& x) {
    double v = 0;
    return parse_double(x, v);
  };
  bool numeric = n.IsScalar() && is_number(n);
  if (n.IsSequence() && n.size() > 0) {
    numeric = true;
    for (const YAML::Node& x : n) numeric = numeric && is_number(x);
  }
  return yaml_value_text(n) + (numeric && !unit.empty() ? " " + unit : "");
}

MapReader MapReader::map(const std::string& key) {
  read_.insert(key);
  return MapReader(node_.IsMap() ? node_[key] : YAML::Node(), key_path(key));
}

namespace {
bool parse_double(const YAML::Node& n, double& out) {
  if (!n.IsScalar() || is_string_scalar(n)) return false;  // "1e-5" is a string (docs/scene.md)
  const std::string& s = n.Scalar();
  // yaml-cpp accepts YAML's .inf/.nan spellings; we reject non-finite values below anyway.
  try {
    out = n.as<double>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return !s.empty();
}
}  // namespace

double MapReader::number(const std::string& key, double fallback, const NumberRule& rule, const std::string& unit) {
  read_.insert(key);
  if (!has(key)) return fallback;
  return required_number(key, rule, unit);
}

double MapReader::required_number(const std::string& key, const NumberRule& rule, const std::string& unit) {
  read_.insert(key);
  const std::string units = unit.empty() ? "" : " (" + unit + ")";
  if (!has(key)) fail(key, "(nothing)", rule.expected + units + "; the key is required");
  double v = 0;
  const YAML::Node n = node_[key];
  if (!parse_double(n, v)) fail(key, typed_value_text(n), rule.expected + units);
  if (!std::isfinite(v)) fail(key, yaml_value_text(n), "a finite number" + units);
  if (!rule.ok(v)) fail(key, yaml_value_text(n), rule.expected + units);
  return v;
}

std::int64_t MapReader::integer(const std::string& key, std::int64_t fallback, std::int64_t min, std::int64_t max) {
  read_.insert(key);
  if (!has(key)) return fallback;
  const YAML::Node n = node_[key];
  const std::string expected = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  std::int64_t v = 0;
  try {
    if (!n.IsScalar() || is_string_scalar(n)) throw YAML::Exception(YAML::Mark(), "not a plain scalar");
    v = n.as<std::int64_t>();
  } catch (const YAML::Exception&) {
    fail(key, typed_value_text(n), expected);
  }
  if (v < min || v > max) fail(key, yaml_value_text(n), expected);
  return v;
}

bool MapReader::boolean(const std::string& key, bool fallback) {
  read_.insert(key);
  if (!has(key)) return fallback;
  const YAML::Node n = node_[key];
  if (n.IsScalar() && !is_string_scalar(n)) {
    const std::string& s = n.Scalar();
    if (s == "true") return true;
    if (s == "false") return false;
  }
  fail(key, typed_value_text(n), "true or false");
}

std::string MapReader::choice(const std::string& key, const std::string& fallback,
                              const std::vector<std::string>& options) {
  read_.insert(key);
  if (!has(key)) return fallback;
  const YAML::Node n = node_[key];
  if (n.IsScalar())
    for (const auto& o : options)
      if (n.Scalar() == o) return o;
  std::string list;
  for (const auto& o : options) list += (list.empty() ? "" : ", ") + o;
  fail(key, yaml_value_text(n), "one of: " + list);
}

Vec3 MapReader::vec3(const std::string& key, const Vec3& fallback, const std::string& unit) {
  read_.insert(key);
  if (!has(key)) return fallback;
  const YAML::Node n = node_[key];
  const std::string expected = "a list of 3 finite numbers (" + unit + ")";
  if (!n.IsSequence() || n.size() != 3) fail(key, yaml_value_text(n), expected);
  Vec3 v;
  for (std::size_t a = 0; a < 3; ++a) {
    double x = 0;
    if (!parse_double(n[a], x) || !std::isfinite(x))
      fail(key, yaml_value_text(n) + (is_string_scalar(n[a]) ? " (element " + std::to_string(a) + " quoted: a string)" : ""),
           expected);
    v[static_cast<int>(a)] = x;
  }
  return v;
}

std::vector<double> MapReader::numbers(const std::string& key, const NumberRule& rule, const std::string& unit) {
  read_.insert(key);
  std::vector<double> out;
  if (!has(key)) return out;
  const YAML::Node n = node_[key];
  const std::string expected = "a list of numbers, each " + rule.expected + " (" + unit + ")";
  if (!n.IsSequence()) fail(key, yaml_value_text(n), expected);
  for (std::size_t k = 0; k < n.size(); ++k) {
    double x = 0;
    // As required_number: an infinite or NaN element is told it must be finite ("expected a number > 0" for
    // .inf, which is > 0, said nothing).
    const std::string element = key + "[" + std::to_string(k) + "]";
    if (!parse_double(n[k], x)) fail(element, typed_value_text(n[k]), rule.expected + " (" + unit + ")");
    if (!std::isfinite(x)) fail(element, yaml_value_text(n[k]), "a finite number (" + unit + ")");
    if (!rule.ok(x)) fail(element, typed_value_text(n[k]), rule.expected + " (" + unit + ")");
    out.push_back(x);
  }
  return out;
}

void MapReader::list_of_maps(const std::string& key, const std::function<void(MapReader&, std::size_t)>& read) {
  read_.insert(key);
  if (!has(key)) return;
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) fail(key, yaml_value_text(n), "a list");
  for (std::size_t k = 0; k < n.size(); ++k) {
    MapReader element(n[k], key_path(key) + "[" + std::to_string(k) + "]");
    read(element, k);
    element.finish();
  }
}

void MapReader::finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    // A key that is not a scalar (`? [a]`) is named by its text, as reject_duplicates names it.
    const std::string key = yaml_key_text(kv.first);
    if (read_.count(key)) continue;
    // "key: null" (or --set key=null) means the key is absent, for a key this map knows: a typo is unknown
    // whatever its value, "duraton:" included.
    if (kv.second.IsNull() && asked_.count(key)) continue;
    // The message said only "unknown key": a user who misspelt a key had to find the map's keys in
    // docs/scene.md. It now gives the value and the keys this map takes (those it read or asked about), and
    // the nearest of them when the key is a likely misspelling of it.
    std::set<std::string> known = read_;
    known.insert(asked_.begin(), asked_.end());
    std::string list, nearest;
    std::size_t best = std::string::npos;
    for (const std::string& k : known) {
      list += (list.empty() ? "" : ", ") + k;
      const std::size_t dist = edit_distance(key, k);
      if (dist < best) best = dist, nearest = k;
    }
    std::string msg = "scene key '" + key_path(key) + "': got " + yaml_value_text(kv.second) + ", unknown key";
    if (!known.empty()) {
      msg += "; expected one of: " + list;
      if (best <= std::max<std::size_t>(2, key.size() / 3)) msg += " (did you mean '" + nearest + "'?)";
    }
    throw SceneError(msg + " (see docs/scene.md)");
  }
}

void apply_override(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError("--set '" + assignment + "': expected key.path=value");
  const std::string path = assignment.substr(0, eq);
  // An empty value is YAML's null, which takes the key's default: `--set time.step=$DT` with DT unset ran the
  // default step with exit 0 and no word. The default is asked for by name (`key=null`), never by an empty value.
  if (assignment.find_first_not_of(" \t", eq + 1) == std::string::npos)
    throw SceneError("--set '" + assignment + "': got an empty value, expected a value after '=' (write '" + path +
                     "=null' for the key's default)");
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw SceneError("--set '" + assignment + "': the value is not valid YAML (" + e.msg + ")");
  }
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw SceneError("--set '" + assignment + "': empty component in key path '" + path + "'");
    parts.push_back(part);
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  YAML::Node cur = root;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const bool last = k + 1 == parts.size();
    const std::string& part = parts[k];
    if (cur.IsSequence()) {
      std::size_t index = 0;
      try {
        index = std::stoul(part);
      } catch (const std::exception&) {
        throw SceneError("--set '" + assignment + "': '" + part + "' indexes a list, expected a number");
      }
      if (index >= cur.size())
        throw SceneError("--set '" + assignment + "': index " + part + " is past the end of the list");
      if (last) {
        cur[index] = value;
        return;
      }
      YAML::Node next = cur[index];
      cur.reset(next);
      continue;
    }
    if (!cur.IsMap()) throw SceneError("--set '" + assignment + "': '" + part + "' is inside a value that is not a map");
    if (last) {
      cur[part] = value;
      return;
    }
    if (!cur[part].IsDefined() || cur[part].IsNull()) {
      // A number after a missing key indexes a list that is not there: it was made a map with the key "0", and
      // the reader said "scene key 'particles.list': got {0: {...}}, expected a list". No scene key is a number.
      const std::string& following = parts[k + 1];
      if (std::all_of(following.begin(), following.end(), [](unsigned char c) { return std::isdigit(c) != 0; })) {
        std::string missing;
        for (std::size_t j = 0; j <= k; ++j) missing += (j > 0 ? "." : "") + parts[j];
        throw SceneError("--set '" + assignment + "': " + following + " indexes the list " + missing +
                         ", which the scene does not have; give the whole list, e.g. --set '" + missing +
                         "=[{...}]'");
      }
      cur[part] = YAML::Node(YAML::NodeType::Map);
    }
    YAML::Node next = cur[part];
    cur.reset(next);
  }
}

namespace {
// yaml-cpp keeps the last of duplicate keys silently; a duplicated key in a scene is almost always a mistake.
void reject_duplicates(const YAML::Node& n, const std::string& path, const std::string& file) {
  if (n.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : n) {
      const std::string key = yaml_key_text(kv.first);
      const std::string key_path = path.empty() ? key : path + "." + key;
      if (!seen.insert(key).second) throw SceneError(file + ": scene key '" + key_path + "' appears twice");
      reject_duplicates(kv.second, key_path, file);
    }
  } else if (n.IsSequence()) {
    for (std::size_t k = 0; k < n.size(); ++k) reject_duplicates(n[k], path + "[" + std::to_string(k) + "]", file);
  }
}
}  // namespace

YAML::Node load_yaml_file(const std::string& path) {
  // A directory opened as a stream reads as nothing: `dem check DIR` said "the scene is empty".
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw SceneError(path + ": is a directory, not a scene file (expected a YAML file, docs/scene.md)");
  errno = 0;
  std::ifstream in(path);
  if (!in)
    throw SceneError(path + ": cannot read the scene file" +
                     (errno != 0 ? " (" + std::string(std::strerror(errno)) + ")" : std::string()));
  std::stringstream buffer;
  buffer << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(buffer.str());
  } catch (const YAML::Exception& e) {
    throw SceneError(path + ": not valid YAML: " + e.what());
  }
  if (!root.IsDefined() || root.IsNull()) throw SceneError(path + ": the scene is empty");
  if (!root.IsMap()) throw SceneError(path + ": a scene is a map of keys, got " + yaml_value_text(root));
  reject_duplicates(root, "", path);
  return root;
}

}  // namespace dem
