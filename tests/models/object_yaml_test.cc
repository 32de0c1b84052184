#include "oms/models/object_yaml.h"

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace oms::models {
namespace {

using ::testing::HasSubstr;

const char* kBook = R"(
name: book
shape: box
dimensions_m: [0.24, 0.17, 0.04]
mass_kg: 0.8
mu_table: {static: 0.35, kinetic: 0.30}
mu_finger: {static: 0.70, kinetic: 0.60}
)";

std::string ErrorOf(const std::string& text) {
  try {
    ParseObjectYaml(text, "obj.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no error>";
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  return {std::istreambuf_iterator<char>(in), {}};
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

TEST(ObjectYaml, ParsesTheIssueExample) {
  const BoxParams p = ParseObjectYaml(kBook);
  EXPECT_EQ(p.name, "book");
  EXPECT_DOUBLE_EQ(p.dimensions_m.x(), 0.24);
  EXPECT_DOUBLE_EQ(p.dimensions_m.y(), 0.17);
  EXPECT_DOUBLE_EQ(p.dimensions_m.z(), 0.04);
  EXPECT_DOUBLE_EQ(p.mass_kg, 0.8);
  EXPECT_DOUBLE_EQ(p.mu_table.mu_static, 0.35);
  EXPECT_DOUBLE_EQ(p.mu_table.mu_kinetic, 0.30);
  EXPECT_DOUBLE_EQ(p.mu_finger.mu_static, 0.70);
  EXPECT_DOUBLE_EQ(p.mu_finger.mu_kinetic, 0.60);
  EXPECT_EQ(p.com_offset_m, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(p.p_GCm().z(), 0.02);
}

TEST(ObjectYaml, ReadsOptionalCentreOfMassOffset) {
  const BoxParams p = ParseObjectYaml(std::string(kBook) + "com_offset_m: [0.01, -0.02, 0.005]\n");
  EXPECT_DOUBLE_EQ(p.com_offset_m.x(), 0.01);
  EXPECT_DOUBLE_EQ(p.com_offset_m.y(), -0.02);
  EXPECT_DOUBLE_EQ(p.p_GCm().z(), 0.025);
}

TEST(ObjectYaml, EachBadFileNamesTheProblem) {
  const std::string book = kBook;
  struct Case {
    std::string text;
    std::string expected;
  };
  const Case cases[] = {
      {Replace(book, "mass_kg: 0.8\n", ""), "missing field 'mass_kg'"},
      {Replace(book, "mass_kg: 0.8", "mass_kg: -1.2"), "mass_kg must be > 0, got -1.2"},
      {Replace(book, "mass_kg: 0.8", "mass_kg: .nan"), "mass_kg must be > 0, got nan"},
      {Replace(book, "mass_kg: 0.8", "mass_kg: heavy"), "field 'mass_kg' must be a number, got 'heavy'"},
      {Replace(book, "static: 0.35", "static: -0.1"), "mu_table"},
      {Replace(book, "kinetic: 0.30", "kinetic: -0.30"), "mu_table"},
      {Replace(book, "kinetic: 0.60", "kinetic: 0.90"), "mu_finger"},
      {Replace(book, "shape: box", "shape: cylinder"), "unknown shape 'cylinder'"},
      {Replace(book, "[0.24, 0.17, 0.04]", "[0.24, 0.17]"), "dimensions_m' must be a list of 3 numbers"},
      {Replace(book, "[0.24, 0.17, 0.04]", "[0.24, 0, 0.04]"), "dimensions_m ly must be > 0, got 0"},
      {Replace(book, "mass_kg: 0.8", "mass: 0.8"), "unknown field 'mass'"},
      {Replace(book, "{static: 0.35, kinetic: 0.30}", "0.35"), "mu_table' must be a mapping"},
      {Replace(book, "{static: 0.70, kinetic: 0.60}", "{static: 0.7}"), "missing field 'mu_finger.kinetic'"},
      {book + "com_offset_m: [0.2, 0, 0]\n", "com_offset_m x must lie inside the box"},
      {"name: [unclosed", "not valid YAML"},
      {"just a sentence", "expected a mapping"},
      {"", "expected a mapping"},
      {std::string("\x01\x02\xff\xfe garbage\x7f", 12), "obj.yaml"},
      // a message that quotes the input stays one line: control characters are written as escapes
      {book + "\"a\\nb\": 1\n", "unknown field 'a\\nb'"},
      {ReadFile(std::string(OMS_SOURCE_DIR) + "/fuzz/corpus/object_yaml/found_newline_in_error.yaml"),
       "unknown escape character: \\n"},
  };
  for (const auto& c : cases) {
    const std::string err = ErrorOf(c.text);
    EXPECT_THAT(err, HasSubstr(c.expected)) << "input:\n" << c.text;
    EXPECT_THAT(err, HasSubstr("obj.yaml")) << "the error names its source";
    EXPECT_EQ(err.find('\n'), std::string::npos) << "one line: " << err;
  }
}

TEST(ObjectYaml, UnreadableFileIsAClearError) {
  try {
    LoadObjectYaml("/nonexistent/dir/x.yaml");
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/dir/x.yaml: cannot open object file"));
  }
}

TEST(ObjectYaml, ShippedExampleLoads) {
  const BoxParams p = LoadObjectYaml(std::string(OMS_SOURCE_DIR) + "/examples/objects/book.yaml");
  EXPECT_EQ(p.name, "book");
  EXPECT_DOUBLE_EQ(p.mass_kg, 0.8);
}

}  // namespace
}  // namespace oms::models
