#include "config/yaml_reader.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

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

// The ConfigError message of loading the file ("" if it loads).
std::string load_error(const std::string& path) {
  try {
    load_yaml_file(path);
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
  const std::string msg = load_error(path);
  EXPECT_NE(msg.find(path + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find("YAML syntax error"), std::string::npos) << msg;
}

// yaml-cpp keeps both entries and a lookup finds the first: the one a reader of the file
// takes for the value in force would be ignored.
TEST(YamlReader, DuplicateKeyNamesBothLines) {
  TempDir dir;
  const std::string path = dir.write("dup.yaml", "a: 1\nnested:\n  gain: 1\n  list: [{x: 1, y: 2}]\n  gain: 5\n");
  EXPECT_EQ(load_error(path),
            path + ":5:3: nested.gain: duplicate key (first at 3:3), expected each key once in a mapping");
  const std::string in_list = dir.write("dup_list.yaml", "list: [{x: 1, x: 2}]\n");
  EXPECT_EQ(load_error(in_list),
            in_list + ":1:15: list[0].x: duplicate key (first at 1:9), expected each key once in a mapping");
}

// Nine levels of ten aliases each are 10^9 nodes to a walk that follows them: refused once
// the walk passes 10^6, in well under a second.
TEST(YamlReader, AliasesExpandingPastAMillionNodesAreRefused) {
  TempDir dir;
  std::string text = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level <= 9; ++level) {
    const std::string below = "*l" + std::to_string(level - 1);
    text += "l" + std::to_string(level) + ": &l" + std::to_string(level) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", " : "") + below;
    text += "]\n";
  }
  const std::string path = dir.write("laughs.yaml", text);
  EXPECT_EQ(load_error(path), path + ": more than 1000000 YAML nodes (aliases expanding?), expected a configuration file");
}

// strtod reads hex and `inf`; a tag says what the scalar is, whatever it looks like.
TEST(YamlReader, HexAndStrTaggedScalarsAreNotNumbers) {
  TempDir dir;
  for (const std::string value : {"0x10", "!!str 16", "0x1p4", "infinity", "1e", "."}) {
    const std::string path = dir.write("hex.yaml", "gain: " + value + "\n");
    const std::string msg = error_of(path, [](YamlMap& m) { m.number("gain", -1e9, 1e9); });
    EXPECT_NE(msg.find(path + ":1:7: gain: expected a number in [-1e+09, 1e+09]"), std::string::npos)
        << value << ": " << msg;
  }
  const std::string flag = dir.write("flag.yaml", "on: !!str true\n");
  EXPECT_NE(error_of(flag, [](YamlMap& m) { m.flag("on", false); }).find("on: expected true or false"),
            std::string::npos);
  const std::string ok = dir.write("ok.yaml", "a: -1.5e-3\nb: !!float 2\nc: .5\nd: 7.\n");
  YamlMap root(load_yaml_file(ok), ok);
  EXPECT_EQ(root.number("a", -1.0, 1.0), -1.5e-3);
  EXPECT_EQ(root.number("b", 0.0, 10.0), 2.0);
  EXPECT_EQ(root.number("c", 0.0, 10.0), 0.5);
  EXPECT_EQ(root.number("d", 0.0, 10.0), 7.0);
}

// 2^53 + 1 has no double: read through one it rounds to 2^53 and passes a [0, 2^53] check.
TEST(YamlReader, IntegerIsExactDigitsNeverRoundedOrCut) {
  TempDir dir;
  const std::int64_t max = std::int64_t{1} << 53;
  for (const std::string value : {"9007199254740993", "1.5", "1e3", "0x10", "99999999999999999999", "!!str 5"}) {
    const std::string path = dir.write("int.yaml", "seed: " + value + "\n");
    const std::string msg = error_of(path, [&](YamlMap& m) { m.integer("seed", 0, max); });
    EXPECT_EQ(msg, path + ":1:7: seed: expected an integer in [0, 9007199254740992], got '" +
                       (value == "!!str 5" ? std::string("5") : value) + "'")
        << value;
  }
  const std::string path = dir.write("int.yaml", "seed: 9007199254740992\nneg: -7\n");
  YamlMap root(load_yaml_file(path), path);
  EXPECT_EQ(root.integer("seed", 0, max), max);
  EXPECT_EQ(root.integer("neg", -10, 10), -7);
}

// A task, arm or DDS file that is a FIFO blocked the program in yaml-cpp's open; a huge file
// was parsed whole (its node tree many times its size) before the first check.
TEST(YamlReader, AFifoOrAFileOverTheBoundIsRefusedBeforeParsing) {
  TempDir dir;
  const std::string fifo = (dir.path() / "task.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(load_error(fifo), fifo + ": expected a regular YAML file, got a FIFO (named pipe)");
  EXPECT_EQ(load_error("/dev/zero"), "/dev/zero: expected a regular YAML file, got a device");
  const std::string big = dir.write("big.yaml", "a: 1\n" + std::string(kMaxYamlFileBytes, '#'));
  EXPECT_EQ(load_error(big), big + ": " + std::to_string(kMaxYamlFileBytes + 5) +
                            " bytes, expected a YAML file of at most 1048576 bytes");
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
