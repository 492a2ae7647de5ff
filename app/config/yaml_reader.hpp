// A strict reader on top of yaml-cpp: every error names file:line:col, the key and the
// expected form, and a mapping rejects the keys nobody asked for (a typo is never ignored).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "purkinje/types/error.hpp"

namespace purkinje::app {

// The shipped files are under 10 kB; 1 MiB is far past any written or generated one, and
// bounds the node tree yaml-cpp builds (tens of bytes per byte of text) before any check runs.
inline constexpr std::uintmax_t kMaxYamlFileBytes = std::uintmax_t{1} << 20;

// Parses a file; a syntax error or a key repeated in a mapping becomes a ConfigError naming
// file, line and column; so does a path that is not a regular file (a FIFO would block) or a
// file past kMaxYamlFileBytes.
YAML::Node load_yaml_file(const std::string& path);

// "file:line:col" of a node (1-based, as editors count).
std::string yaml_origin(const std::string& file, const YAML::Node& node);

// Human description of a node for "got ..." ("a list", "a mapping", the scalar text).
std::string yaml_describe(const YAML::Node& node);

class YamlMap {
 public:
  // `key_path` prefixes keys in messages ("trajectory" -> "trajectory.position").
  YamlMap(const YAML::Node& node, std::string file, std::string key_path = {});

  bool has(const std::string& key) const;

  double number(const std::string& key, double min, double max);
  double number(const std::string& key, double fallback, double min, double max);
  std::int64_t integer(const std::string& key, std::int64_t min, std::int64_t max);
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t min, std::int64_t max);
  std::vector<double> numbers(const std::string& key, std::size_t count, double min, double max);
  std::string text(const std::string& key);
  std::string text(const std::string& key, const std::string& fallback);
  // One of `choices`.
  std::string choice(const std::string& key, const std::vector<std::string>& choices,
                     const std::string& fallback);
  bool flag(const std::string& key, bool fallback);
  // Nested mapping; absent -> nullopt (the optional form) or an error (the required form).
  YamlMap map(const std::string& key);
  std::optional<YamlMap> optional_map(const std::string& key);
  // Raw node (marked as read), for lists and free-form values.
  YAML::Node node(const std::string& key);
  YAML::Node optional_node(const std::string& key);

  // Throws on the first key that was never read.
  void reject_unknown_keys() const;

  const std::string& file() const { return file_; }
  std::string origin() const { return yaml_origin(file_, node_); }
  std::string origin(const std::string& key) const;
  std::string key_path(const std::string& key) const;

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& expected) const;

 private:
  YAML::Node take(const std::string& key, const std::string& expected_if_missing);

  YAML::Node node_;
  std::string file_;
  std::string key_path_;
  std::set<std::string> read_;
};

// Scalar conversions shared by YamlMap and the controller-parameter reader.
// A number is plain decimal (`0x10`, `!!str 5`, `.nan` are not); an integer is digits only.
std::optional<double> yaml_as_number(const YAML::Node& node);
std::optional<std::int64_t> yaml_as_integer(const YAML::Node& node);
std::optional<bool> yaml_as_flag(const YAML::Node& node);
// Optional sign and decimal digits, exact in an int64 (the command line's integers too).
std::optional<std::int64_t> parse_integer_text(const std::string& text);

}  // namespace purkinje::app
