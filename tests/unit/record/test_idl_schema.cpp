// The omgidl schema text of a type from the embedded idl/*.idl: the defining file after the files it includes,
// each definition the type needs present, no #include left.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "rotamag/record/idl_schema.h"

namespace {

using rotamag::record::embeddedIdlFiles;
using rotamag::record::IdlFile;
using rotamag::record::omgidlSchema;

TEST(IdlSchema, EmbeddedFilesAreTheSourceTree) {
  ASSERT_GE(embeddedIdlFiles().size(), 7u);
  for (const auto& f : embeddedIdlFiles()) {
    std::ifstream in(std::string(ROTAMAG_SOURCE_DIR) + "/idl/" + f.name);
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_EQ(f.text, ss.str()) << f.name;
  }
}

TEST(IdlSchema, CameraFrameCarriesCommonFirstAndNoInclude) {
  const auto s = omgidlSchema("rotamag::msg::CameraFrame");
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->find("#include"), std::string::npos);
  const size_t header = s->find("struct SampleHeader");
  const size_t frame = s->find("struct CameraFrame");
  ASSERT_NE(header, std::string::npos);
  ASSERT_NE(frame, std::string::npos);
  EXPECT_LT(header, frame);  // a definition comes before its use
  EXPECT_EQ(s->find("struct CoilCommand"), std::string::npos);  // only what the type's file needs
}

TEST(IdlSchema, TypeInTheCommonFileAlone) {
  const auto s = omgidlSchema("rotamag::msg::Vector3");
  ASSERT_TRUE(s.has_value());
  EXPECT_NE(s->find("struct Vector3"), std::string::npos);
  EXPECT_EQ(s->find("struct CameraFrame"), std::string::npos);
}

TEST(IdlSchema, UnknownTypesAndWrongModulesHaveNone) {
  EXPECT_FALSE(omgidlSchema("rotamag::msg::NoSuchType").has_value());
  EXPECT_FALSE(omgidlSchema("other::msg::CameraFrame").has_value());
  EXPECT_FALSE(omgidlSchema("CameraFrame").has_value());
}

TEST(IdlSchema, IncludesResolveRecursivelyOnce) {
  const std::vector<IdlFile> files = {
      {"a.idl", "module m { struct A { long x; }; };\n"},
      {"b.idl", "#include \"a.idl\"\nmodule m { struct B { A a; }; };\n"},
      {"c.idl", "#include \"a.idl\"\n#include \"b.idl\"\nmodule m { struct C { B b; A a; }; };\n"},
  };
  const auto s = omgidlSchema("m::C", files);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(*s, "// a.idl\nmodule m { struct A { long x; }; };\n// b.idl\nmodule m { struct B { A a; }; };\n"
                "// c.idl\nmodule m { struct C { B b; A a; }; };\n");
  const std::vector<IdlFile> broken = {{"d.idl", "#include \"missing.idl\"\nmodule m { struct D { long x; }; };\n"}};
  EXPECT_THROW(omgidlSchema("m::D", broken), std::invalid_argument);
}

}  // namespace
