#include "config/yaml_reader.hpp"

#include "purkinje/types/regular_file.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

namespace purkinje::app {

namespace {

std::string format_number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// A 1 MiB file has at most ~500 k nodes of its own; past 10^6 its aliases are expanding (a
// "billion laughs"), which the walk below would follow exponentially.
constexpr std::size_t kMaxYamlNodes = 1'000'000;

// yaml-cpp keeps both entries of a repeated key and a lookup finds the first: the second,
// which a reader of the file takes for the value in force, would be silently ignored.
void refuse_duplicate_keys(const std::string& path, const YAML::Node& node, const std::string& key_path,
                           std::size_t& visited) {
  if (++visited > kMaxYamlNodes)
    throw ConfigError(path + ": more than " + std::to_string(kMaxYamlNodes) +
                      " YAML nodes (aliases expanding?), expected a configuration file");
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      refuse_duplicate_keys(path, node[i], key_path + "[" + std::to_string(i) + "]", visited);
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, YAML::Mark> seen;
  for (const auto& kv : node) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : yaml_describe(kv.first);
    const std::string child = key_path.empty() ? key : key_path + "." + key;
    if (const auto [first, fresh] = seen.emplace(key, kv.first.Mark()); !fresh)
      throw ConfigError(yaml_origin(path, kv.first) + ": " + child + ": duplicate key (first at " +
                        std::to_string(first->second.line + 1) + ":" + std::to_string(first->second.column + 1) +
                        "), expected each key once in a mapping");
    refuse_duplicate_keys(path, kv.second, child, visited);
  }
}

// A plain (untagged) scalar, or one tagged with `tag`: `!!str 5` is text, whatever it looks like.
bool plain_or_tagged(const YAML::Node& node, const char* tag) {
  return node.IsScalar() && (node.Tag() == "?" || node.Tag() == std::string("tag:yaml.org,2002:") + tag);
}

// Decimal digits, an optional sign, point and exponent: what strtod reads beyond that (hex
// `0x10`, `inf`, `nan`, `infinity`) is not a number a config file writes.
bool is_decimal_number(const std::string& s) {
  std::size_t i = (!s.empty() && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
  std::size_t digits = 0;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    const std::size_t exponent_start = i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
    if (i == exponent_start) return false;
  }
  return i == s.size();
}

}  // namespace

std::optional<std::int64_t> parse_integer_text(const std::string& s) {
  std::size_t i = (!s.empty() && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
  if (i == s.size()) return std::nullopt;
  for (std::size_t k = i; k < s.size(); ++k)
    if (!std::isdigit(static_cast<unsigned char>(s[k]))) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const long long x = std::strtoll(s.c_str(), &end, 10);
  if (errno == ERANGE || end != s.c_str() + s.size()) return std::nullopt;
  return static_cast<std::int64_t>(x);
}

YAML::Node load_yaml_file(const std::string& path) {
  std::uintmax_t size = 0;
  if (const std::string what = not_a_regular_file(path, &size); !what.empty() && what != "missing")
    throw ConfigError(path + ": expected a regular YAML file, got " + what);
  if (size > kMaxYamlFileBytes)
    throw ConfigError(path + ": " + std::to_string(size) + " bytes, expected a YAML file of at most " +
                      std::to_string(kMaxYamlFileBytes) + " bytes");
  try {
    YAML::Node root = YAML::LoadFile(path);
    std::size_t visited = 0;
    refuse_duplicate_keys(path, root, "", visited);
    return root;
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open the file (expected a readable YAML file)");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": YAML syntax error: " + e.msg);
  }
}

std::string yaml_origin(const std::string& file, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return file;
  return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

std::string yaml_describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a list of " + std::to_string(node.size());
  if (node.IsMap()) return "a mapping";
  return "'" + node.Scalar() + "'";
}

std::optional<double> yaml_as_number(const YAML::Node& node) {
  // A quoted scalar (tag "!") is text, even if it looks like a number.
  if (!plain_or_tagged(node, "float") && !plain_or_tagged(node, "int")) return std::nullopt;
  const std::string& s = node.Scalar();
  if (!is_decimal_number(s)) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(x)) return std::nullopt;
  return x;
}

std::optional<std::int64_t> yaml_as_integer(const YAML::Node& node) {
  if (!plain_or_tagged(node, "int")) return std::nullopt;
  return parse_integer_text(node.Scalar());
}

std::optional<bool> yaml_as_flag(const YAML::Node& node) {
  if (!plain_or_tagged(node, "bool")) return std::nullopt;
  if (node.Scalar() == "true") return true;
  if (node.Scalar() == "false") return false;
  return std::nullopt;
}

YamlMap::YamlMap(const YAML::Node& node, std::string file, std::string key_path)
    : node_(node), file_(std::move(file)), key_path_(std::move(key_path)) {
  if (!node_.IsMap()) {
    const std::string what = key_path_.empty() ? "document" : key_path_;
    throw ConfigError(yaml_origin(file_, node_) + ": " + what + ": expected a mapping of key: value, got " +
                      yaml_describe(node_));
  }
}

std::string YamlMap::key_path(const std::string& key) const {
  return key_path_.empty() ? key : key_path_ + "." + key;
}

std::string YamlMap::origin(const std::string& key) const {
  const YAML::Node v = node_[key];
  return v.IsDefined() ? yaml_origin(file_, v) : origin();
}

void YamlMap::fail(const YAML::Node& at, const std::string& key, const std::string& expected) const {
  const YAML::Node where = at.IsDefined() && !at.Mark().is_null() ? at : node_;
  throw ConfigError(yaml_origin(file_, where) + ": " + key_path(key) + ": expected " + expected + ", got " +
                    yaml_describe(at));
}

bool YamlMap::has(const std::string& key) const { return node_[key].IsDefined(); }

YAML::Node YamlMap::take(const std::string& key, const std::string& expected_if_missing) {
  read_.insert(key);
  const YAML::Node v = std::as_const(node_)[key];  // the non-const operator[] would insert the key
  if (!v.IsDefined())
    throw ConfigError(origin() + ": " + key_path(key) + ": expected " + expected_if_missing +
                      ", got nothing (required key missing)");
  return v;
}

double YamlMap::number(const std::string& key, double min, double max) {
  const std::string expected = "a number in [" + format_number(min) + ", " + format_number(max) + "]";
  const YAML::Node v = take(key, expected);
  const std::optional<double> x = yaml_as_number(v);
  if (!x || *x < min || *x > max) fail(v, key, expected);
  return *x;
}

double YamlMap::number(const std::string& key, double fallback, double min, double max) {
  return has(key) ? number(key, min, max) : (read_.insert(key), fallback);
}

std::int64_t YamlMap::integer(const std::string& key, std::int64_t min, std::int64_t max) {
  const std::string expected = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  const YAML::Node v = take(key, expected);
  // Read as digits, never through a double: 2^53 + 1 would round, and a fraction would be cut.
  const std::optional<std::int64_t> x = yaml_as_integer(v);
  if (!x || *x < min || *x > max) fail(v, key, expected);
  return *x;
}

std::int64_t YamlMap::integer(const std::string& key, std::int64_t fallback, std::int64_t min, std::int64_t max) {
  return has(key) ? integer(key, min, max) : (read_.insert(key), fallback);
}

std::vector<double> YamlMap::numbers(const std::string& key, std::size_t count, double min, double max) {
  const std::string expected = "a list of " + std::to_string(count) + " numbers in [" + format_number(min) + ", " +
                               format_number(max) + "]";
  const YAML::Node v = take(key, expected);
  if (!v.IsSequence() || v.size() != count) fail(v, key, expected);
  std::vector<double> out;
  for (const YAML::Node& item : v) {
    const std::optional<double> x = yaml_as_number(item);
    if (!x || *x < min || *x > max) fail(item, key, expected);
    out.push_back(*x);
  }
  return out;
}

std::string YamlMap::text(const std::string& key) {
  const YAML::Node v = take(key, "a string");
  if (!v.IsScalar() || v.Scalar().empty()) fail(v, key, "a string");
  return v.Scalar();
}

std::string YamlMap::text(const std::string& key, const std::string& fallback) {
  return has(key) ? text(key) : (read_.insert(key), fallback);
}

std::string YamlMap::choice(const std::string& key, const std::vector<std::string>& choices,
                            const std::string& fallback) {
  std::string expected = "one of";
  for (std::size_t i = 0; i < choices.size(); ++i) expected += (i == 0 ? " " : ", ") + choices[i];
  if (!has(key)) {
    read_.insert(key);
    return fallback;
  }
  const YAML::Node v = take(key, expected);
  if (v.IsScalar())
    for (const std::string& c : choices)
      if (v.Scalar() == c) return c;
  fail(v, key, expected);
}

bool YamlMap::flag(const std::string& key, bool fallback) {
  if (!has(key)) {
    read_.insert(key);
    return fallback;
  }
  const YAML::Node v = take(key, "true or false");
  const std::optional<bool> b = yaml_as_flag(v);
  if (!b) fail(v, key, "true or false");
  return *b;
}

YamlMap YamlMap::map(const std::string& key) {
  const YAML::Node v = take(key, "a mapping");
  if (!v.IsMap()) fail(v, key, "a mapping");
  return YamlMap(v, file_, key_path(key));
}

std::optional<YamlMap> YamlMap::optional_map(const std::string& key) {
  if (!has(key)) {
    read_.insert(key);
    return std::nullopt;
  }
  return map(key);
}

YAML::Node YamlMap::node(const std::string& key) { return take(key, "a value"); }

YAML::Node YamlMap::optional_node(const std::string& key) {
  read_.insert(key);
  return std::as_const(node_)[key];
}

void YamlMap::reject_unknown_keys() const {
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (read_.count(key) != 0) continue;
    std::string known;
    for (const std::string& k : read_) known += (known.empty() ? "" : ", ") + k;
    throw ConfigError(yaml_origin(file_, kv.first) + ": " + key_path(key) + ": unknown key, expected one of " +
                      known);
  }
}

}  // namespace purkinje::app
