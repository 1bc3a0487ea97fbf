// Tests of gouge::Config: typed reads with defaults, ranges and choices, --set overrides, the
// unknown-key check, the resolved output, and the message of every error (key and value named).
#include "gouge/io/config.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "../support/errors.hpp"

namespace {

using gouge::Bound;
using gouge::Config;
using gouge::Range;

using gouge::test::error_of;

const char* const example = R"(
title = "mini"

[model]
rows = 4
seed = 7
preset = "mini"
diameters = [1.0e-3, 1.2e-3]

[time]
dt = 1e-7
duration = 2

[materials.grain]
density = 2600.0
poisson_ratio = 0.25

[materials.plate]
density = 7800.0
)";

TEST(Config, ReadsTypedValuesAndDefaults) {
  Config c = Config::from_string(example, "mini.toml");
  EXPECT_EQ(c.get_string("title", "x"), "mini");
  EXPECT_EQ(c.require_int("model.rows", Range::at_least(1)), 4);
  EXPECT_EQ(c.get_int("model.seed", 0), 7);
  EXPECT_EQ(c.get_string("model.preset", "paper", {"paper", "mini", "tiny"}), "mini");
  EXPECT_EQ(c.require_double_array("model.diameters", Range::positive(), "m", 2),
            (std::vector<double>{1.0e-3, 1.2e-3}));
  EXPECT_DOUBLE_EQ(c.require_double("time.dt", Range::positive(), "s"), 1e-7);
  EXPECT_DOUBLE_EQ(c.get_double("time.duration", 1.0, Range::positive(), "s"), 2.0);  // integer accepted
  EXPECT_DOUBLE_EQ(c.get_double("time.safety", 0.5, Range::between(0, 1, Bound::open, Bound::closed)), 0.5);
  EXPECT_TRUE(c.get_bool("output.compress", true));
  EXPECT_TRUE(c.has("output.compress"));  // the default is now in the document
  EXPECT_FALSE(c.has("output.nothing"));
  EXPECT_EQ(c.get_double_array("model.widths", {1, 2}), (std::vector<double>{1, 2}));
}

TEST(Config, SubTablesAndTableKeys) {
  Config c = Config::from_string(example, "mini.toml");
  EXPECT_EQ(c.table_keys("materials"), (std::vector<std::string>{"grain", "plate"}));
  EXPECT_EQ(c.table_keys("absent"), std::vector<std::string>{});
  EXPECT_EQ(c.table_keys().size(), 4u);  // title, model, time, materials
  for (const std::string& name : c.table_keys("materials")) {
    Config m = c.sub("materials." + name);
    EXPECT_EQ(m.prefix(), "materials." + name);
    EXPECT_GT(m.require_double("density", Range::positive(), "kg/m^3"), 0.0);
    m.get_double("poisson_ratio", 0.3, Range::between(0, 0.5, Bound::closed, Bound::open));
  }
  // A default read through a view lands in the shared document.
  EXPECT_TRUE(c.has("materials.plate.poisson_ratio"));
  EXPECT_DOUBLE_EQ(c.sub("materials").sub("plate").get_double("poisson_ratio", 0.1), 0.3);
  const std::string message = error_of([&] { (void)c.sub("time.dt"); });
  EXPECT_CONTAINS(message, "time.dt = 1e-07");
  EXPECT_CONTAINS(message, "expected a table");
}

TEST(Config, UnknownKeysAreErrorsWithSuggestions) {
  Config c =
      Config::from_string("[time]\ndt = 1e-7\ndtt = 3\n[protocl]\nnormal_load = 1\n[extra]\n", "a.toml");
  c.require_double("time.dt");
  c.get_double("protocol.normal_load", 28e3);
  const std::string message = error_of([&] { c.check_no_unknown_keys(); });
  EXPECT_CONTAINS(message, "3 unknown configuration keys");
  EXPECT_CONTAINS(message, "a.toml:3: time.dtt = 3 (did you mean time.dt?)");
  EXPECT_CONTAINS(message, "a.toml:5: protocl.normal_load = 1 (did you mean protocol.normal_load?)");
  EXPECT_CONTAINS(message, "extra (an empty table)");

  Config ok = Config::from_string("[time]\ndt = 1e-7\n", "b.toml");
  ok.require_double("time.dt");
  EXPECT_NO_THROW(ok.check_no_unknown_keys());

  // No suggestion when nothing is close.
  Config far = Config::from_string("zzzzzz = 1\nrows = 1\n", "c.toml");
  far.require_int("rows");
  const std::string far_message = error_of([&] { far.check_no_unknown_keys(); });
  EXPECT_CONTAINS(far_message, "zzzzzz = 1");
  EXPECT_EQ(far_message.find("did you mean"), std::string::npos) << far_message;
}

TEST(Config, CheckOnAViewCoversOnlyItsTable) {
  Config c = Config::from_string("[a]\nx = 1\n[b]\ny = 2\n", "v.toml");
  Config a = c.sub("a");
  a.require_int("x");
  EXPECT_NO_THROW(a.check_no_unknown_keys());
  EXPECT_CONTAINS(error_of([&] { c.check_no_unknown_keys(); }), "b.y = 2");
}

TEST(Config, WrongTypeNamesKeyValueAndExpectedType) {
  Config c = Config::from_string("[time]\ndt = \"fast\"\nrows = 2.5\nflag = 1\nlist = [1, \"x\"]\nname = 3\n",
                                 "t.toml");
  std::string m = error_of([&] { c.require_double("time.dt", Range::positive(), "s"); });
  EXPECT_CONTAINS(m, "t.toml:2: time.dt = \"fast\": expected a number, found a string");
  m = error_of([&] { c.get_int("time.rows", 1); });
  EXPECT_CONTAINS(m, "time.rows = 2.5: expected an integer, found a floating-point number");
  m = error_of([&] { c.get_bool("time.flag", false); });
  EXPECT_CONTAINS(m, "time.flag = 1: expected a boolean");
  m = error_of([&] { c.get_double_array("time.list", {}); });
  EXPECT_CONTAINS(m, "time.list[1] = \"x\": expected a number, found a string");
  m = error_of([&] { c.get_string("time.name", "a"); });
  EXPECT_CONTAINS(m, "time.name = 3: expected a string, found an integer");
  m = error_of([&] { c.get_double_array("time.dt", {}); });
  EXPECT_CONTAINS(m, "time.dt = \"fast\": expected an array of numbers, found a string");
  // A path through a value that is not a table.
  m = error_of([&] { c.get_double("time.dt.x", 1.0); });
  EXPECT_CONTAINS(m, "time.dt = \"fast\": expected a table (holding time.dt.x), found a string");
}

TEST(Config, OutOfRangeNamesKeyValueAndRange) {
  Config c = Config::from_string("[time]\ndt = -1e-7\n[m]\nnu = 0.5\nrows = 0\nd = [1e-3, -2e-3]\nx = nan\n",
                                 "r.toml");
  std::string m = error_of([&] { c.require_double("time.dt", Range::positive(), "s"); });
  EXPECT_CONTAINS(m, "r.toml:2: time.dt = -1e-07: must be > 0 s");
  m = error_of([&] { c.get_double("m.nu", 0.3, Range::between(0, 0.5, Bound::closed, Bound::open)); });
  EXPECT_CONTAINS(m, "m.nu = 0.5: must be in [0, 0.5)");
  m = error_of([&] { c.get_int("m.rows", 4, Range::at_least(1)); });
  EXPECT_CONTAINS(m, "m.rows = 0: must be >= 1");
  m = error_of([&] { c.require_double_array("m.d", Range::positive(), "m"); });
  EXPECT_CONTAINS(m, "m.d[1] = -0.002: must be > 0 m");
  m = error_of([&] { c.require_double_array("m.d", Range::any(), "m", 3); });
  EXPECT_CONTAINS(m, "m.d = [0.001, -0.002]");
  EXPECT_CONTAINS(m, "must have 3 elements, has 2");
  m = error_of([&] { c.require_double("m.x"); });
  EXPECT_CONTAINS(m, "m.x = nan: must be a number, not nan");
}

TEST(Config, RangeDescriptions) {
  EXPECT_EQ(Range::positive().describe(), "> 0");
  EXPECT_EQ(Range::non_negative().describe("Pa"), ">= 0 Pa");
  EXPECT_EQ(Range::less_than(1).describe(), "< 1");
  EXPECT_EQ(Range::at_most(2.5).describe(), "<= 2.5");
  EXPECT_EQ(Range::between(0, 0.5, Bound::open, Bound::closed).describe(), "in (0, 0.5]");
  EXPECT_TRUE(Range::between(0, 1).contains(0.0));
  EXPECT_FALSE(Range::between(0, 1, Bound::open, Bound::open).contains(1.0));
  EXPECT_FALSE(Range::any().contains(std::nan("")));
}

TEST(Config, ChoicesAndMissingRequiredKeys) {
  Config c = Config::from_string("[model]\npreset = \"papr\"\n", "s.toml");
  std::string m = error_of([&] { c.require_string("model.preset", {"paper", "mini", "tiny"}); });
  EXPECT_CONTAINS(
      m, "model.preset = \"papr\": must be one of \"paper\", \"mini\", \"tiny\" (did you mean \"paper\"?)");
  m = error_of([&] { c.require_double("time.dt", Range::positive(), "s"); });
  EXPECT_CONTAINS(m, "time.dt is required (a number in s)");
  m = error_of([&] { c.require_int("model.rows"); });
  EXPECT_CONTAINS(m, "model.rows is required");
}

TEST(Config, FailAtReportsLocationAndValue) {
  Config c = Config::from_string("[time]\n\ndt = 1e-3\n", "f.toml");
  c.require_double("time.dt");
  const std::string m = error_of([&] { c.fail_at("time.dt", "exceeds the stable limit {} s", 2e-7); });
  EXPECT_CONTAINS(m, "f.toml:3: time.dt = 0.001: exceeds the stable limit 2e-07 s");
  c.get_double("time.safety", 0.5);
  EXPECT_CONTAINS(error_of([&] { c.fail_at("time.safety", "too large"); }),
                  "f.toml (default): time.safety = 0.5: too large");
}

TEST(Config, ParseErrorHasFileLineAndColumn) {
  const std::string m = error_of([] { (void)Config::from_string("a = 1\nb = \n", "bad.toml"); });
  EXPECT_CONTAINS(m, "bad.toml:2:");
  EXPECT_CONTAINS(m, "TOML syntax error");

  const auto path = std::filesystem::temp_directory_path() / "gouge_test_config_bad.toml";
  {
    std::ofstream out(path);
    out << "[time]\ndt = 1e-7\n\n[time]\n";  // table defined twice
  }
  const std::string m2 = error_of([&] { (void)Config::from_file(path.string()); });
  EXPECT_CONTAINS(m2, path.string() + ":4:");
  std::filesystem::remove(path);

  EXPECT_CONTAINS(error_of([] { (void)Config::from_file("/nonexistent/gouge.toml"); }),
                  "cannot read configuration file /nonexistent/gouge.toml");
}

TEST(Config, FromFileReadsValues) {
  const auto path = std::filesystem::temp_directory_path() / "gouge_test_config_ok.toml";
  {
    std::ofstream out(path);
    out << example;
  }
  Config c = Config::from_file(path.string());
  EXPECT_EQ(c.source_name(), path.string());
  EXPECT_EQ(c.require_int("model.rows"), 4);
  std::filesystem::remove(path);
}

TEST(Config, OverridesNestedExistingAndNewKeys) {
  Config c = Config::from_string(example, "mini.toml");
  c.apply_override("time.dt=2e-7");
  c.apply_override("protocol.normal_load = 28e3");         // new table and key
  c.apply_override("materials.grain.density=2500");        // nested, integer
  c.apply_override("model.preset=paper");                  // bare word -> string
  c.apply_override("model.label=\"two words\"");           // quoted string
  c.apply_override("output.compress=true");                // boolean
  c.apply_override("model.diameters=[2e-3, 3e-3, 4e-3]");  // array replaces array
  c.apply_override("model.rows=1e-7");                     // a float where an int is read: error on read
  c.apply_override("contact.law={penalty = 10.0}");        // inline table
  EXPECT_DOUBLE_EQ(c.require_double("time.dt"), 2e-7);
  EXPECT_DOUBLE_EQ(c.require_double("protocol.normal_load"), 28e3);
  EXPECT_DOUBLE_EQ(c.require_double("materials.grain.density"), 2500.0);
  EXPECT_EQ(c.require_string("model.preset"), "paper");
  EXPECT_EQ(c.require_string("model.label"), "two words");
  EXPECT_TRUE(c.require_bool("output.compress"));
  EXPECT_EQ(c.require_double_array("model.diameters").size(), 3u);
  EXPECT_DOUBLE_EQ(c.require_double("contact.law.penalty"), 10.0);
  // An error in an overridden value names the --set assignment as its source.
  const std::string m = error_of([&] { c.require_int("model.rows"); });
  EXPECT_CONTAINS(m, "--set model.rows=1e-7: model.rows = 1e-07: expected an integer");
  // Overrides on a view are relative to it.
  Config grain = c.sub("materials.grain");
  grain.apply_override("poisson_ratio=0.2");
  EXPECT_DOUBLE_EQ(c.require_double("materials.grain.poisson_ratio"), 0.2);
}

TEST(Config, MalformedOverridesAreErrorsNamingThem) {
  Config c = Config::from_string(example, "mini.toml");
  EXPECT_CONTAINS(error_of([&] { c.apply_override("time.dt"); }), "--set time.dt: expected key=value");
  EXPECT_CONTAINS(error_of([&] { c.apply_override("=3"); }), "--set =3: the key is empty");
  EXPECT_CONTAINS(error_of([&] { c.apply_override("time..dt=3"); }), "--set time..dt=3:");
  EXPECT_CONTAINS(error_of([&] { c.apply_override("time.d t=3"); }), "--set time.d t=3:");
  EXPECT_CONTAINS(error_of([&] { c.apply_override("time.dt="); }), "--set time.dt=: the value is empty");
  EXPECT_CONTAINS(error_of([&] { c.apply_override("model.diameters=[1,2"); }),
                  "--set model.diameters=[1,2: the value [1,2 is not valid TOML");
  EXPECT_CONTAINS(error_of([&] { c.apply_override("title=\"open"); }), "--set title=\"open:");
  EXPECT_CONTAINS(error_of([&] { c.apply_override("time.dt.x=1"); }),
                  "time.dt = 1e-07: expected a table (holding time.dt.x)");
  EXPECT_CONTAINS(error_of([&] { c.apply_override("materials=1"); }),
                  "--set materials=1: materials is a table");
  // The failed overrides changed nothing.
  EXPECT_DOUBLE_EQ(c.require_double("time.dt"), 1e-7);
}

TEST(Config, ResolvedTomlReparsesToTheSameValues) {
  Config c = Config::from_string(example, "mini.toml");
  c.apply_override("time.dt=3e-7");
  const double dt = c.require_double("time.dt");
  const double tiny = c.get_double("contact.skin", 1.2345678901234567e-5);
  const std::int64_t big = c.get_int("model.seed", 1);
  const std::string preset = c.get_string("model.preset", "paper");
  const bool flag = c.get_bool("output.compress", false);
  const std::vector<double> d = c.require_double_array("model.diameters");
  const std::vector<double> w = c.get_double_array("model.widths", {0.1, 1.0 / 3.0});
  const double density = c.sub("materials.grain").get_double("density", 1.0);
  const double nu = c.sub("materials.plate").get_double("poisson_ratio", 0.3);
  const std::string label = c.get_string("model.label", "quote \" and \\ and tab\t");
  const double whole = c.get_double("model.whole", 2.0);  // written 2.0, not 2 (which is an integer)

  const std::string text = c.resolved_toml();
  Config r = Config::from_string(text, "resolved.toml");
  EXPECT_EQ(r.require_double("time.dt"), dt);
  EXPECT_EQ(r.require_double("contact.skin"), tiny);  // bit for bit
  EXPECT_EQ(r.require_int("model.seed"), big);
  EXPECT_EQ(r.require_string("model.preset"), preset);
  EXPECT_EQ(r.require_bool("output.compress"), flag);
  EXPECT_EQ(r.require_double_array("model.diameters"), d);
  EXPECT_EQ(r.require_double_array("model.widths"), w);
  EXPECT_EQ(r.require_double("materials.grain.density"), density);
  EXPECT_EQ(r.require_double("materials.plate.poisson_ratio"), nu);
  EXPECT_EQ(r.require_string("model.label"), label);
  EXPECT_EQ(r.require_double("model.whole"), whole);
  EXPECT_NE(text.find("poisson_ratio = 0.3\n"), std::string::npos) << text;  // shortest form
  EXPECT_NE(text.find("whole = 2.0\n"), std::string::npos) << text;
  // Everything in the resolved text is what the first read consumed, plus untouched keys.
  r.get_string("title", "");
  r.get_double("time.duration", 0);
  r.get_int("model.rows", 0);
  r.get_double("materials.plate.density", 0);
  r.get_double("materials.grain.poisson_ratio", 0);
  EXPECT_NO_THROW(r.check_no_unknown_keys()) << text;
}

TEST(Config, InvalidAccessorKeyIsAnError) {
  Config c = Config::from_string("", "e.toml");
  EXPECT_CONTAINS(error_of([&] { c.get_double("a..b", 1.0); }), "invalid configuration key 'a..b'");
}

}  // namespace
