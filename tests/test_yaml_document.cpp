// The YAML tree scenario and experiment files are read through (core/model/yaml_document.hpp),
// and its conversions to and from yaml-cpp (experiments/runner/yaml_cpp_bridge.hpp).
#include <gtest/gtest.h>

#include <string>

#include "core/model/input_error.hpp"
#include "core/model/yaml_document.hpp"
#include "experiments/runner/yaml_cpp_bridge.hpp"

namespace cti {
namespace {

const char* kText =
    "name: t\n"
    "list:\n"
    "  - 1\n"
    "  - {a: x, b: [2, 3]}\n"
    "empty:\n"
    "nulls: [~, null, 'null', \"~\", '']\n"
    "flag: yes\n";

TEST(YamlDocument, KeepsStructureTextAndLines) {
  const YamlNode root = parse_yaml_text(kText, "t.yaml");
  ASSERT_TRUE(root.IsMap());
  EXPECT_EQ(root.size(), 5u);
  EXPECT_EQ(root["name"].Scalar(), "t");
  EXPECT_EQ(root["name"].line(), 1);
  EXPECT_TRUE(root["list"].IsSequence());
  EXPECT_EQ(root["list"][0].Scalar(), "1");
  EXPECT_EQ(root["list"][1]["b"][1].Scalar(), "3");
  EXPECT_EQ(root["list"][1]["b"][1].line(), 4);
  EXPECT_TRUE(root["empty"].IsNull());
  EXPECT_FALSE(root["missing"]);
  EXPECT_FALSE(root["list"][7]);
  EXPECT_FALSE(root["name"]["x"]);  // a lookup in a scalar is undefined, not an error
  // Plain ~ and null are null; quoted they are text, and so is a quoted empty string.
  const YamlNode n = root["nulls"];
  EXPECT_TRUE(n[0].IsNull());
  EXPECT_TRUE(n[1].IsNull());
  EXPECT_TRUE(n[2].IsScalar());
  EXPECT_EQ(n[2].Scalar(), "null");
  EXPECT_TRUE(n[3].IsScalar());
  EXPECT_TRUE(n[4].IsScalar() && n[4].quoted());
  std::vector<std::string> keys;
  for (const auto& kv : root) keys.push_back(kv.first.Scalar());
  EXPECT_EQ(keys, (std::vector<std::string>{"name", "list", "empty", "nulls", "flag"}));
}

TEST(YamlDocument, EmptyTextIsANullRootAndOnlyTheFirstDocumentIsRead) {
  EXPECT_TRUE(parse_yaml_text("", "e.yaml").IsNull());
  const YamlNode root = parse_yaml_text("a: 1\n---\na: [unclosed\n", "two.yaml");
  EXPECT_EQ(root["a"].Scalar(), "1");
}

InputError error_of(const std::string& text, const YamlLimits& limits = {}) {
  try {
    parse_yaml_text(text, "bad.yaml", limits);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << text;
  return InputError("", 0, "", "");
}

TEST(YamlDocument, RefusesWhatWouldLoseOrMultiplyValues) {
  InputError e = error_of("a: 1\nb:\n  - {c: 1, d: 2}\n  - {c: 1, c: 2}\n");
  EXPECT_EQ(e.key(), "b[1].c");
  EXPECT_EQ(e.line(), 4);
  EXPECT_NE(e.problem().find("duplicate key (first given on line 4)"), std::string::npos) << e.what();
  // A large mapping takes the hashed check: the same answer.
  std::string big = "m:\n";
  for (int i = 0; i < 100; ++i) big += "  k" + std::to_string(i) + ": 1\n";
  big += "  k7: 2\n";
  e = error_of(big);
  EXPECT_EQ(e.key(), "m.k7");
  EXPECT_EQ(e.line(), 102);
  EXPECT_NE(e.problem().find("first given on line 9"), std::string::npos) << e.what();
  e = error_of("a: &x [1]\nb: *x\n");
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(e.problem().find("aliases (*name) are not allowed"), std::string::npos);
  e = error_of("? [a, b]\n: 1\n");
  EXPECT_NE(e.problem().find("a mapping key must be a name"), std::string::npos) << e.what();
  e = error_of("a: [1, 2\nb: 3\n");
  EXPECT_NE(e.problem().find("malformed YAML"), std::string::npos);
  EXPECT_GT(e.line(), 0);
  e = error_of("a: \xff\n");
  EXPECT_NE(e.problem().find("not valid UTF-8"), std::string::npos);
}

TEST(YamlDocument, RefusesDocumentsPastItsLimits) {
  YamlLimits small;
  small.max_nodes = 10;
  small.max_depth = 3;
  EXPECT_NE(error_of("[1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]", small).problem().find("more than 10 values"),
            std::string::npos);
  EXPECT_NE(error_of("a: [[[1]]]", small).problem().find("nested deeper than 3 levels"), std::string::npos);
  EXPECT_NO_THROW(parse_yaml_text("a: [[1]]", "ok.yaml", small));
}

TEST(YamlCppBridge, RoundTripsStructureTextAndLines) {
  const YamlNode root = parse_yaml_text(kText, "t.yaml");
  const YAML::Node y = to_yaml_cpp(root);
  EXPECT_EQ(y["list"][1]["b"][1].Scalar(), "3");
  EXPECT_TRUE(y["empty"].IsNull());
  const YamlNode back = from_yaml_cpp(YAML::Load(kText), "t.yaml");
  EXPECT_EQ(back["list"][1]["b"][1].Scalar(), "3");
  EXPECT_EQ(back["list"][1]["b"][1].line(), 4);
  EXPECT_TRUE(back["nulls"][0].IsNull());
  EXPECT_TRUE(back["nulls"][2].IsScalar());
  EXPECT_EQ(back["flag"].Scalar(), "yes");
  EXPECT_EQ(YAML::Dump(to_yaml_cpp(back)), YAML::Dump(to_yaml_cpp(root)));
}

}  // namespace
}  // namespace cti
