#include <gtest/gtest.h>

#include "core/error.h"
#include "io/config.h"
#include "test_utils.h"

namespace hvio {
namespace {

enum class Mode { kDynamic, kFixed };

struct Params {
  double fixed_px = 1.5;
  int budget = 150;
  bool enabled = true;
  std::string name = "x";
  Mode mode = Mode::kDynamic;
  std::vector<double> origin = {0.0, 0.0};

  static Params load(const ConfigSection& s) {
    Params p;
    s.get("fixed_px", &p.fixed_px);
    s.get("budget", &p.budget);
    s.get("enabled", &p.enabled);
    s.get("name", &p.name);
    s.getEnum("mode", {{"dynamic", Mode::kDynamic}, {"fixed", Mode::kFixed}}, &p.mode);
    s.get("origin", &p.origin);
    return p;
  }
};

TEST(Config, DefaultsWhenAbsent) {
  const Config cfg = Config::fromString("estimator: {}\n", "inline");
  const Params p = Params::load(cfg.section("estimator.pixel_deviation"));
  EXPECT_DOUBLE_EQ(p.fixed_px, 1.5);
  EXPECT_EQ(p.mode, Mode::kDynamic);
  cfg.checkAllKeysUsed();
}

TEST(Config, ReadsValuesAndEnums) {
  const Config cfg = Config::fromString(
      "a:\n  fixed_px: 2.5\n  budget: 7\n  enabled: false\n  name: hi\n  mode: fixed\n"
      "  origin: [1, 2.5]\n",
      "inline");
  const Params p = Params::load(cfg.section("a"));
  EXPECT_DOUBLE_EQ(p.fixed_px, 2.5);
  EXPECT_EQ(p.budget, 7);
  EXPECT_FALSE(p.enabled);
  EXPECT_EQ(p.name, "hi");
  EXPECT_EQ(p.mode, Mode::kFixed);
  EXPECT_EQ(p.origin, (std::vector<double>{1.0, 2.5}));
  cfg.checkAllKeysUsed();
}

TEST(Config, BaseFilesLayerAndOverridesWin) {
  test::TempDir tmp;
  test::writeText(tmp / "base.yaml", "a:\n  fixed_px: 2.0\n  budget: 10\n");
  test::writeText(tmp / "sub/child.yaml", "base: ../base.yaml\na:\n  budget: 20\n");
  const Config cfg = Config::fromFile(tmp / "sub/child.yaml", {"a.mode=fixed", "a.fixed_px=3"});
  const Params p = Params::load(cfg.section("a"));
  EXPECT_DOUBLE_EQ(p.fixed_px, 3.0);
  EXPECT_EQ(p.budget, 20);
  EXPECT_EQ(p.mode, Mode::kFixed);
  cfg.checkAllKeysUsed();
}

TEST(Config, UnknownKeyIsNamedWithItsFile) {
  test::TempDir tmp;
  test::writeText(tmp / "c.yaml", "a:\n  fixed_px: 2.0\n  fixd_px: 3.0\n");
  const Config cfg = Config::fromFile(tmp / "c.yaml");
  Params::load(cfg.section("a"));
  {
    const InputError e = test::expectInputError([&] { cfg.checkAllKeysUsed(); });
    EXPECT_EQ(e.field(), "a.fixd_px");
    EXPECT_EQ(e.file(), tmp / "c.yaml");
    EXPECT_EQ(e.line(), 3);
  }
}

TEST(Config, UnknownKeyInABaseFileNamesThatFileAndLine) {
  test::TempDir tmp;
  test::writeText(tmp / "base.yaml", "a:\n  fixed_px: 2.0\n\n  budgt: 4\n");
  test::writeText(tmp / "child.yaml", "base: base.yaml\na:\n  budget: 20\n");
  const Config cfg = Config::fromFile(tmp / "child.yaml");
  Params::load(cfg.section("a"));
  const InputError e = test::expectInputError([&] { cfg.checkAllKeysUsed(); });
  EXPECT_EQ(e.file(), tmp / "base.yaml");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.field(), "a.budgt");
}

TEST(Config, UnknownOverrideIsNamed) {
  const Config cfg = Config::fromString("a: {}\n", "inline", {"a.budgett=3"});
  Params::load(cfg.section("a"));
  {
    const InputError e = test::expectInputError([&] { cfg.checkAllKeysUsed(); });
    EXPECT_EQ(e.field(), "a.budgett");
    EXPECT_EQ(e.file(), "--set a.budgett=3");
  }
}

TEST(Config, MistypedValueNamesKeyAndLine) {
  test::TempDir tmp;
  test::writeText(tmp / "c.yaml", "a:\n  fixed_px: 2.0\n  budget: lots\n");
  const Config cfg = Config::fromFile(tmp / "c.yaml");
  {
    const InputError e = test::expectInputError([&] { Params::load(cfg.section("a")); });
    EXPECT_EQ(e.field(), "a.budget");
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.file(), tmp / "c.yaml");
  }
}

// get(key, &value, check): the value read, or the default when absent, must meet the check; the
// error names the key's file and line and says what the check wants.
TEST(Config, ChecksNameTheKeyAndWhatTheyWant) {
  test::TempDir tmp;
  test::writeText(tmp / "c.yaml", "a:\n  zero: 0\n  half: 0.5\n  one: 1.0\n  nine: 9\n");
  const Config cfg = Config::fromFile(tmp / "c.yaml");
  const ConfigSection a = cfg.section("a");
  double d = 0.0;
  int i = 0;
  const auto whatFails = [&](auto&& fn) { return std::string(test::expectInputError(fn).what()); };
  EXPECT_NE(whatFails([&] { a.get("zero", &i, greaterThan(0)); }).find("must be > 0"),
            std::string::npos);
  EXPECT_NO_THROW(a.get("zero", &i, atLeast(0)));
  EXPECT_NO_THROW(a.get("half", &d, openInterval(0.0, 1.0)));
  EXPECT_NE(whatFails([&] { a.get("one", &d, openInterval(0.0, 1.0)); }).find("must be in (0, 1)"),
            std::string::npos);
  EXPECT_NO_THROW(a.get("one", &d, closedInterval(0.0, 1.0)));
  EXPECT_NE(whatFails([&] { a.get("nine", &i, closedInterval(0, 8)); }).find("must be in [0, 8]"),
            std::string::npos);
  EXPECT_NE(whatFails([&] { a.get("half", &d, atLeast(1.0)); }).find("must be >= 1"),
            std::string::npos);
  const InputError e = test::expectInputError([&] { a.get("nine", &i, closedInterval(0, 8)); });
  EXPECT_EQ(e.field(), "a.nine");
  EXPECT_EQ(e.line(), 5);
  // An absent key keeps its default, which is checked too.
  double absent = -1.0;
  EXPECT_THROW(a.get("absent", &absent, greaterThan(0.0)), InputError);
  EXPECT_EQ(absent, -1.0);
}

TEST(Config, BadEnumListsTheChoices) {
  const Config cfg = Config::fromString("a:\n  mode: adaptive\n", "inline");
  {
    const InputError e = test::expectInputError([&] { Params::load(cfg.section("a")); });
    EXPECT_NE(std::string(e.what()).find("dynamic|fixed"), std::string::npos);
  }
}

TEST(Config, BadOverridesAndFiles) {
  EXPECT_THROW(Config::fromString("a: {}", "inline", {"novalue"}), InputError);
  EXPECT_THROW(Config::fromString("a: {}", "inline", {"=3"}), InputError);
  EXPECT_THROW(Config::fromString("a: 1", "inline", {"a.b=3"}), InputError);
  EXPECT_THROW(Config::fromString("a: [1,", "inline"), InputError);
  EXPECT_THROW(Config::fromString("- 1\n- 2\n", "inline"), InputError);
  EXPECT_THROW(Config::fromFile("/nonexistent/c.yaml"), InputError);
  test::TempDir tmp;
  test::writeText(tmp / "c.yaml", "base: missing.yaml\n");
  EXPECT_THROW(Config::fromFile(tmp / "c.yaml"), InputError);
  test::writeText(tmp / "loop.yaml", "base: loop.yaml\n");
  EXPECT_THROW(Config::fromFile(tmp / "loop.yaml"), InputError);
  // A base the file system refuses to look up (found by tests/fuzz: fuzz_config), or a folder.
  test::writeText(tmp / "long.yaml", "a: 1\nbase: " + std::string(5000, 'b') + ".yaml\n");
  const InputError too_long = test::expectInputError([&] { Config::fromFile(tmp / "long.yaml"); });
  EXPECT_EQ(too_long.field(), "base");
  EXPECT_EQ(too_long.line(), 2);
  // A list as a key (found by tests/fuzz: fuzz_config), at the top and below it.
  for (const char* text : {"? [a, b]\n: 1\n", "a:\n  ? {b: 1}\n  : 2\n"}) {
    test::writeText(tmp / "key.yaml", text);
    const InputError key = test::expectInputError([&] { Config::fromFile(tmp / "key.yaml"); });
    EXPECT_NE(std::string(key.what()).find("a key must be a name"), std::string::npos) << text;
    EXPECT_EQ(key.file(), tmp / "key.yaml");
  }
  test::writeText(tmp / "dir.yaml", "base: .\n");
  EXPECT_EQ(test::expectInputError([&] { Config::fromFile(tmp / "dir.yaml"); }).field(), "base");
  const Config cfg = Config::fromString("a: 3\n", "inline");
  EXPECT_THROW(cfg.section("a"), InputError);  // a value, not a section
}

}  // namespace
}  // namespace hvio
