#include "config/yaml_reader.hpp"

#include <gtest/gtest.h>

#include <string>

#include "temp_dir.hpp"

namespace purkinje::app {
namespace {

using testing::TempDir;

// Runs `read` on the file's root map and returns the ConfigError message ("" if none).
template <class Read>
std::string error_of(const std::string& path, Read read) {
  try {
    YamlMap root(load_yaml_file(path), path);
    read(root);
    root.reject_unknown_keys();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlReader, UnknownKeyNamesFileLineKeyAndTheKnownKeys) {
  TempDir dir;
  const std::string path = dir.write("unknown.yaml", "count: 3\ncuont: 4\n");
  const std::string msg = error_of(path, [](YamlMap& m) { m.integer("count", 0, 10); });
  EXPECT_NE(msg.find(path + ":2:1: cuont: unknown key, expected one of count"), std::string::npos) << msg;
}

TEST(YamlReader, WrongTypeNamesLineColumnKeyAndExpectedForm) {
  TempDir dir;
  const std::string path = dir.write("type.yaml", "name: x\ncount: three\n");
  const std::string msg = error_of(path, [](YamlMap& m) {
    m.text("name");
    m.integer("count", 0, 10);
  });
  EXPECT_NE(msg.find(path + ":2:8: count: expected an integer in [0, 10], got 'three'"), std::string::npos) << msg;
}

TEST(YamlReader, QuotedNumberIsText) {
  TempDir dir;
  const std::string path = dir.write("quoted.yaml", "period_s: \"0.002\"\n");
  const std::string msg = error_of(path, [](YamlMap& m) { m.number("period_s", 0.0, 1.0); });
  EXPECT_NE(msg.find(path + ":1:11: period_s: expected a number in [0, 1]"), std::string::npos) << msg;
}

TEST(YamlReader, OutOfRangeNamesTheRange) {
  TempDir dir;
  const std::string path = dir.write("range.yaml", "nested:\n  period_s: 5\n");
  const std::string msg = error_of(path, [](YamlMap& m) {
    YamlMap nested = m.map("nested");
    nested.number("period_s", 1e-4, 0.1);
  });
  EXPECT_NE(msg.find(path + ":2:13: nested.period_s: expected a number in [0.0001, 0.1], got '5'"), std::string::npos)
      << msg;
}

TEST(YamlReader, MissingRequiredKeyNamesTheMapAndTheKey) {
  TempDir dir;
  const std::string path = dir.write("missing.yaml", "other: 1\n");
  const std::string msg = error_of(path, [](YamlMap& m) {
    m.optional_node("other");
    m.text("controller");
  });
  EXPECT_NE(msg.find(path + ":1:1: controller: expected a string, got nothing (required key missing)"),
            std::string::npos)
      << msg;
}

TEST(YamlReader, NanAndInfinityAreNotNumbers) {
  TempDir dir;
  const std::string path = dir.write("nan.yaml", "a: .nan\nb: .inf\n");
  const std::string msg = error_of(path, [](YamlMap& m) { m.number("a", -1e9, 1e9); });
  EXPECT_NE(msg.find(":1:4: a: expected a number"), std::string::npos) << msg;
}

TEST(YamlReader, ListOfWrongLengthNamesTheCount) {
  TempDir dir;
  const std::string path = dir.write("list.yaml", "force_n: [1, 2]\n");
  const std::string msg = error_of(path, [](YamlMap& m) { m.numbers("force_n", 3, -10, 10); });
  EXPECT_NE(msg.find(":1:10: force_n: expected a list of 3 numbers in [-10, 10], got a list of 2"), std::string::npos)
      << msg;
}

TEST(YamlReader, SyntaxErrorNamesFileAndLine) {
  TempDir dir;
  const std::string path = dir.write("syntax.yaml", "a: 1\nb: [1, 2\n");
  std::string msg;
  try {
    load_yaml_file(path);
  } catch (const ConfigError& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find(path + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find("YAML syntax error"), std::string::npos) << msg;
}

TEST(YamlReader, OptionalValuesFallBackAndCountAsKnown) {
  TempDir dir;
  const std::string path = dir.write("ok.yaml", "flag: true\n");
  YamlMap root(load_yaml_file(path), path);
  EXPECT_TRUE(root.flag("flag", false));
  EXPECT_EQ(root.number("gain", 2.5, 0.0, 10.0), 2.5);
  EXPECT_NO_THROW(root.reject_unknown_keys());
}

}  // namespace
}  // namespace purkinje::app
