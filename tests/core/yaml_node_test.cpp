#include "core/yaml_node.hpp"

#include "core/errors.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace mloco::core {
namespace {

using ::testing::HasSubstr;

/// Runs `action`, expects an InputError and returns it for inspection.
template <typename Action>
InputError expectInputError(Action action) {
  try {
    action();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError thrown";
  return InputError("", "", "");
}

TEST(YamlNode, ReadsNestedValuesWithPaths) {
  const auto root = YamlNode::parse(
      "name: test\nbranches:\n  - {radius: 0.02, center: [1, 2, 3]}\n  - {radius: 0.03, "
      "center: [4, 5, 6]}\ncount: 7\non: yes\n",
      "t.yaml");
  EXPECT_TRUE(root.isMap());
  EXPECT_EQ(root.at("name").asString(), "test");
  EXPECT_EQ(root.at("count").asInteger(), 7);
  EXPECT_TRUE(root.at("on").asBool());
  const auto branches = root.at("branches").items();
  ASSERT_EQ(branches.size(), 2u);
  EXPECT_EQ(branches[1].path(), "branches[1]");
  EXPECT_EQ(branches[1].at("radius").path(), "branches[1].radius");
  EXPECT_DOUBLE_EQ(branches[1].at("radius").asPositive(), 0.03);
  EXPECT_EQ(branches[0].at("center").asVec3(), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(root.source(), "t.yaml");
  EXPECT_TRUE(root.has("name"));
  EXPECT_FALSE(root.has("nothing"));
  EXPECT_FALSE(root.find("nothing").has_value());
  EXPECT_DOUBLE_EQ(root.number("nothing", 4.5), 4.5);
  EXPECT_EQ(root.string("nothing", "fallback"), "fallback");
  EXPECT_EQ(root.string("name", "fallback"), "test");
  EXPECT_EQ(YamlNode::parse("v: [-1.5, +2e-1]", "t").at("v").asVec2(), Eigen::Vector2d(-1.5, 0.2));
}

TEST(YamlNode, SyntaxErrorNamesLineAndColumn) {
  const auto e = expectInputError([] { YamlNode::parse("a: 1\nb: [1, 2\nc: 3\n", "bad.yaml"); });
  EXPECT_EQ(e.file(), "bad.yaml");
  EXPECT_THAT(e.reason(), HasSubstr("YAML syntax error at line"));
  EXPECT_THAT(e.reason(), HasSubstr("column"));
  EXPECT_EQ(e.code(), ExitCode::BadInput);
}

TEST(YamlNode, MissingFileHasMissingFileCode) {
  const auto e = expectInputError([] { YamlNode::loadFile("/nonexistent/world.yaml"); });
  EXPECT_EQ(e.file(), "/nonexistent/world.yaml");
  EXPECT_EQ(e.code(), ExitCode::MissingFile);
}

TEST(YamlNode, LoadsFileFromDisk) {
  const auto path = std::filesystem::temp_directory_path() / "mloco_yaml_node_test.yaml";
  {
    std::ofstream out(path);
    out << "x: 2.5\n";
  }
  const auto root = YamlNode::loadFile(path.string());
  EXPECT_EQ(root.source(), path.string());
  EXPECT_DOUBLE_EQ(root.at("x").asNumber(), 2.5);
  std::filesystem::remove(path);
}

TEST(YamlNode, MissingRequiredFieldNamesPath) {
  const auto root = YamlNode::parse("outer:\n  inner: 1\n", "f.yaml");
  const auto e = expectInputError([&] { root.at("outer").at("radius"); });
  EXPECT_EQ(e.file(), "f.yaml");
  EXPECT_EQ(e.field(), "outer.radius");
  EXPECT_THAT(e.reason(), HasSubstr("missing required field"));
}

TEST(YamlNode, RejectsNonFiniteAndNonNumbers) {
  const auto root =
      YamlNode::parse("a: .nan\nb: .inf\nc: -.Inf\nd: abc\ne: 1.0x\nf: [1]\ng: 1e999\n", "n.yaml");
  for (const char* key : {"a", "b", "c", "g"}) {
    const auto e = expectInputError([&] { root.at(key).asNumber(); });
    EXPECT_EQ(e.field(), key);
    EXPECT_THAT(e.reason(), HasSubstr("finite")) << key;
  }
  for (const char* key : {"d", "e", "f"}) {
    const auto e = expectInputError([&] { root.at(key).asNumber(); });
    EXPECT_EQ(e.field(), key);
    EXPECT_THAT(e.reason(), HasSubstr("expected a number")) << key;
  }
  const auto e = expectInputError([&] { root.number("a", 1.0); });
  EXPECT_EQ(e.field(), "a");
}

TEST(YamlNode, SignChecks) {
  const auto root = YamlNode::parse("zero: 0\nneg: -0.1\npos: 0.1\n", "s.yaml");
  EXPECT_DOUBLE_EQ(root.at("zero").asNonNegative(), 0.0);
  EXPECT_DOUBLE_EQ(root.at("pos").asPositive(), 0.1);
  EXPECT_THAT(expectInputError([&] { root.at("zero").asPositive(); }).reason(), HasSubstr("> 0"));
  EXPECT_THAT(expectInputError([&] { root.at("neg").asNonNegative(); }).reason(), HasSubstr(">= 0"));
  EXPECT_EQ(expectInputError([&] { root.positive("neg", 1.0); }).field(), "neg");
}

TEST(YamlNode, RejectsBadIntegersBoolsAndStrings) {
  const auto root = YamlNode::parse("f: 7.5\nb: maybe\nm: {a: 1}\nn:\n", "i.yaml");
  EXPECT_THAT(expectInputError([&] { root.at("f").asInteger(); }).reason(), HasSubstr("expected an integer"));
  EXPECT_THAT(expectInputError([&] { root.at("b").asBool(); }).reason(), HasSubstr("true or false"));
  EXPECT_THAT(expectInputError([&] { root.at("m").asString(); }).reason(), HasSubstr("a map"));
  EXPECT_THAT(expectInputError([&] { root.at("n").asString(); }).reason(), HasSubstr("nothing"));
}

TEST(YamlNode, RejectsWrongVectorShape) {
  const auto root = YamlNode::parse("two: [1, 2]\nthree: [1, 2, .nan]\nscalar: 3\n", "v.yaml");
  EXPECT_THAT(expectInputError([&] { root.at("two").asVec3(); }).reason(), HasSubstr("3 numbers"));
  EXPECT_THAT(expectInputError([&] { root.at("scalar").asVec2(); }).reason(), HasSubstr("2 numbers"));
  EXPECT_EQ(expectInputError([&] { root.at("three").asVec3(); }).field(), "three[2]");
}

TEST(YamlNode, ItemsRequireSequence) {
  const auto root = YamlNode::parse("list: 3\n", "l.yaml");
  const auto e = expectInputError([&] { root.at("list").items(); });
  EXPECT_EQ(e.field(), "list");
  EXPECT_THAT(e.reason(), HasSubstr("expected a sequence"));
}

TEST(YamlNode, UnknownKeySuggestsClosest) {
  const auto root = YamlNode::parse("branches:\n  - {radus: 0.02, length: 1}\n", "k.yaml");
  const auto branch = root.at("branches").items()[0];
  const auto e = expectInputError([&] { branch.allowKeys({"name", "radius", "length"}); });
  EXPECT_EQ(e.file(), "k.yaml");
  EXPECT_EQ(e.field(), "branches[0].radus");
  EXPECT_THAT(e.reason(), HasSubstr("unknown field 'radus' (did you mean 'radius'?)"));
  EXPECT_THAT(e.reason(), HasSubstr("line 2"));
}

TEST(YamlNode, UnknownKeyFarFromAllListsAllowed) {
  const auto root = YamlNode::parse("zzzzzz: 1\n", "k.yaml");
  const auto e = expectInputError([&] { root.allowKeys({"name", "radius"}); });
  EXPECT_EQ(e.field(), "zzzzzz");
  EXPECT_THAT(e.reason(), HasSubstr("allowed: name, radius"));
  EXPECT_THAT(expectInputError([] { YamlNode::parse("foo: 1\n", "k").allowKeys({"top"}); }).reason(),
              HasSubstr("allowed: top"));
  EXPECT_THAT(expectInputError([] { YamlNode::parse("Radius: 1\n", "k").allowKeys({"radius"}); }).reason(),
              HasSubstr("did you mean 'radius'?"));
  EXPECT_NO_THROW(YamlNode::parse("name: a\n", "k").allowKeys({"name", "radius"}));
}

TEST(YamlNode, DuplicateKeyIsRejected) {
  const auto root = YamlNode::parse("radius: 1\nradius: 2\n", "d.yaml");
  const auto e = expectInputError([&] { root.allowKeys({"radius"}); });
  EXPECT_EQ(e.field(), "radius");
  EXPECT_THAT(e.reason(), HasSubstr("duplicate field"));
}

TEST(YamlNode, FailUsesSourceAndPath) {
  const auto root = YamlNode::parse("a:\n  b: 1\n", "p.yaml");
  const auto e = expectInputError([&] { root.at("a").at("b").fail("too big"); });
  EXPECT_EQ(e.file(), "p.yaml");
  EXPECT_EQ(e.field(), "a.b");
  EXPECT_THAT(e.reason(), HasSubstr("too big"));
  EXPECT_THAT(std::string(e.what()), HasSubstr("p.yaml: a.b: too big"));
}

}  // namespace
}  // namespace mloco::core
