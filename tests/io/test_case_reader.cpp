#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "io/case_reader.hpp"

using namespace talus;
using namespace talus::io;

namespace {
TomlValue parse(const std::string& text) {
  std::istringstream s(text);
  return toml::parse<toml::discard_comments, std::map, std::vector>(s, "case.toml");
}
}  // namespace

TEST(CaseReader, UnknownKeyNamesKeyAndLine) {
  auto doc = parse("seed = 1\n[rock]\ndensity = 2600\ndensty = 1\n");
  auto root = CaseTable::root(doc, "case.toml");
  root.integer("seed", 0, 0, 1000);
  auto rock = root.table("rock");
  ASSERT_TRUE(rock);
  EXPECT_DOUBLE_EQ(rock->number("density", Range::positive()), 2600.0);
  try {
    rock->finish();
    FAIL() << "unknown key not reported";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "rock.densty");
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.file(), "case.toml");
  }
}

TEST(CaseReader, OutOfRangeAndWrongType) {
  auto doc = parse("a = -1.0\nb = \"x\"\n");
  auto root = CaseTable::root(doc, "case.toml");
  EXPECT_THROW(root.number("a", 1.0, Range::positive()), InputError);
  try {
    root.number("b", 1.0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("expected a number"), std::string::npos);
  }
}

TEST(CaseReader, OverrideNestedAndArrayElement) {
  auto doc = parse("[joint]\nfriction_angle = 30\n[[joint_set]]\nspacing = 1\n[[joint_set]]\nspacing = 2\n");
  apply_override(doc, "joint.friction_angle=35.5");
  apply_override(doc, "joint_set[1].spacing=4");
  apply_override(doc, "mechanics.mode=dynamic");
  auto root = CaseTable::root(doc, "case.toml");
  EXPECT_DOUBLE_EQ(root.table("joint")->number("friction_angle", 0.0), 35.5);
  auto sets = root.tables("joint_set");
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_DOUBLE_EQ(sets[1].number("spacing", 0.0), 4.0);
  EXPECT_EQ(root.table("mechanics")->string("mode", ""), "dynamic");
  EXPECT_THROW(apply_override(doc, "joint_set[5].spacing=1"), InputError);
  EXPECT_THROW(apply_override(doc, "no_equals_sign"), InputError);
}

namespace {
/// Writes `bytes` to a temporary case file and parses it with parse_toml_file.
TomlValue parse_file(const std::string& bytes) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("talus_utf8_" + std::to_string(::getpid()) + ".toml")).string();
  std::ofstream(path, std::ios::binary) << bytes;
  struct Remove {
    std::string p;
    ~Remove() { std::filesystem::remove(p); }
  } remove{path};
  return parse_toml_file(path);
}

/// The InputError parse_file(bytes) throws; fails the test when it throws none.
InputError utf8_error(const std::string& bytes) {
  try {
    parse_file(bytes);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted invalid UTF-8";
  return InputError("none");
}
}  // namespace

// fuzz_case_parser's finding: a literal-string key holding 0xFF bytes made toml11 3.7 read past its
// buffer (ASan heap-buffer-overflow). It is now refused before toml11 runs, naming line and column.
TEST(CaseReader, InvalidUtf8InLiteralStringIsRefusedWithLineAndColumn) {
  const InputError e = utf8_error("# comment\n[case]\n'name" + std::string(40, '\xff') + "' = 1\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(std::string(e.what()).find("not valid TOML: byte 0xFF at column 6 is not valid UTF-8"), std::string::npos)
      << e.what();
}

// RFC 3629: overlong forms, surrogates, code points above U+10FFFF, bytes that never occur, stray
// continuation bytes and sequences cut short by the end of the file are all refused at their byte.
TEST(CaseReader, EveryKindOfInvalidUtf8IsRefusedAtItsByte) {
  const struct {
    const char* what;
    std::string bytes;
    const char* byte;
  } rows[] = {
      {"overlong 2-byte NUL", "\xC0\x80", "0xC0"},  {"overlong 2-byte", "\xC1\xBF", "0xC1"},
      {"overlong 3-byte", "\xE0\x9F\xBF", "0xE0"},  {"overlong 4-byte", "\xF0\x8F\xBF\xBF", "0xF0"},
      {"surrogate U+D800", "\xED\xA0\x80", "0xED"}, {"above U+10FFFF", "\xF4\x90\x80\x80", "0xF4"},
      {"never occurs", "\xF5\x80\x80\x80", "0xF5"}, {"stray continuation", "\x80", "0x80"},
      {"bad continuation", "\xC3\x28", "0xC3"},     {"cut short at end of file", "\xE2\x82", "0xE2"},
  };
  for (const auto& r : rows) {
    const InputError e = utf8_error("a = 1\nname = \"x" + r.bytes);
    EXPECT_EQ(e.line(), 2) << r.what;
    EXPECT_NE(std::string(e.what()).find(std::string("byte ") + r.byte + " at column 10 "), std::string::npos)
        << r.what << ": " << e.what();
  }
}

// Valid UTF-8 at each sequence length and at the edges of the ranges parses, and the text is kept.
TEST(CaseReader, ValidUtf8AtEveryLengthIsAccepted) {
  const std::string text = "Gr\xC3\xA8s \xE2\x82\xAC \xED\x9F\xBF \xF0\x9D\x9C\x99 \xF4\x8F\xBF\xBF";
  const TomlValue doc = parse_file("[case]\nname = \"" + text + "\"\n# \xE2\x88\x86 in a comment\n");
  EXPECT_EQ(toml::find<std::string>(doc, "case", "name"), text);
}

TEST(CaseReader, OverrideWithInvalidUtf8OrDeepNestingNamesTheKey) {
  auto doc = parse("[case]\nname = \"a\"\n");
  try {
    apply_override(doc, "case.name=\"b\xff\"");
    FAIL() << "accepted invalid UTF-8";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "--set");
    EXPECT_EQ(e.key(), "case.name");
    EXPECT_NE(std::string(e.what()).find("byte 0xFF at column 3"), std::string::npos) << e.what();
  }
  try {
    apply_override(doc, "case.name=" + std::string(100000, '[') + std::string(100000, ']'));
    FAIL() << "accepted 100000 levels of nesting";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "case.name");
    EXPECT_NE(std::string(e.what()).find("nested more than 64 levels"), std::string::npos) << e.what();
  }
}
