// The YAML key engine on a small options table: types, ranges, nesting, hints, overrides, rules.
#include <gtest/gtest.h>

#include <string>

#include "radar_io/config/yaml_keys.hpp"
#include "radar_io/core/option_key_builders.hpp"
#include "radar_io/core/option_rules.hpp"

namespace omni {
namespace {

enum class Shape { Round, Square };

struct Inner {
  double gain_db = 3.0;
};

struct Toy {
  double length_m = 1.0;
  int count = 2;
  bool on = false;
  std::string label = "toy";
  Shape shape = Shape::Round;
  std::vector<double> angles_deg;
  Inner inner;
  double low_m = 0.0, high_m = 1.0;
};

const OptionKeys<Toy>& toy_keys() {
  static const OptionKeys<Toy> table = {
      keys::number<Toy>("length_m", OMNI_KEY_FIELD(length_m), key_range::left_open(0, 10), "length (m)"),
      keys::integer<Toy>("count", OMNI_KEY_FIELD(count), 1, 5, "count"),
      keys::flag<Toy>("on", OMNI_KEY_FIELD(on), "switch"),
      keys::text<Toy>("label", OMNI_KEY_FIELD(label), "label"),
      keys::choice<Toy, Shape>("shape", OMNI_KEY_FIELD(shape), {{"round", Shape::Round}, {"square", Shape::Square}},
                               "shape"),
      keys::number_list<Toy>("angles_deg", OMNI_KEY_FIELD(angles_deg), key_range::closed(-90, 90), "angles (deg)"),
      keys::number<Toy>("inner.gain_db", OMNI_KEY_FIELD(inner.gain_db), key_range::any(), "gain (dB)"),
      keys::number<Toy>("low_m", OMNI_KEY_FIELD(low_m), key_range::any(), "low (m)"),
      keys::number<Toy>("high_m", OMNI_KEY_FIELD(high_m), key_range::any(), "high (m)"),
  };
  return table;
}

const OptionRules<Toy> kRules = {
    keys::ordered<Toy>("low_m", OMNI_KEY_FIELD(low_m), "<", "high_m", OMNI_KEY_FIELD(high_m))};

// The message of reading `yaml` with `syntax`, or "" when it reads.
std::string error_of(const std::string& yaml, Syntax syntax = Syntax::Plain, Toy* out = nullptr) {
  Toy toy;
  try {
    read_map(YAML::Load(yaml), toy_keys(), KeySource{"toy.yaml", "", syntax}, toy);
  } catch (const KeyError& e) {
    return e.what();
  }
  if (out) *out = toy;
  return "";
}

TEST(ConfigEngine, ReadsEveryKindAndNestedSections) {
  Toy toy;
  ASSERT_EQ(error_of("{length_m: 2.5, count: 5, on: true, label: x, shape: square, angles_deg: [-10, 20],"
                     " inner: {gain_db: -1}}",
                     Syntax::Plain, &toy),
            "");
  EXPECT_DOUBLE_EQ(toy.length_m, 2.5);
  EXPECT_EQ(toy.count, 5);
  EXPECT_TRUE(toy.on);
  EXPECT_EQ(toy.label, "x");
  EXPECT_EQ(toy.shape, Shape::Square);
  EXPECT_EQ(toy.angles_deg, (std::vector<double>{-10, 20}));
  EXPECT_DOUBLE_EQ(toy.inner.gain_db, -1.0);
}

TEST(ConfigEngine, PlainSyntaxErrorsNameFileAndKey) {
  EXPECT_EQ(error_of("{length_m: 0}"), "toy.yaml: length_m: must be in (0, 10] (got 0)");
  EXPECT_EQ(error_of("{length_m: '2'}"), "toy.yaml: length_m: expected a number, got '2' (quoted: a string)");
  EXPECT_EQ(error_of("{count: 6}"), "toy.yaml: count: must be in [1, 5] (got 6)");
  EXPECT_EQ(error_of("{on: yes}"), "toy.yaml: on: expected true or false, got 'yes'");
  EXPECT_EQ(error_of("{shape: oval}"), "toy.yaml: shape: expected one of round|square, got 'oval'");
  EXPECT_EQ(error_of("{angles_deg: [0, 100]}"), "toy.yaml: angles_deg[1]: must be [-90, 90] (got 100)");
  EXPECT_EQ(error_of("{label: ''}"), "toy.yaml: label: must not be empty");
  EXPECT_EQ(error_of("{inner: {gain_dB: 1}}"), "toy.yaml: inner.gain_dB: unknown key (did you mean inner.gain_db?)");
  EXPECT_EQ(error_of("{inner: 3}"), "toy.yaml: inner: expected a section (a map of keys), got '3'");
}

TEST(ConfigEngine, YamlSyntaxKeepsTheSceneWording) {
  Toy toy;
  ASSERT_EQ(error_of("{length_m: '2', on: yes}", Syntax::Yaml, &toy), "");
  EXPECT_DOUBLE_EQ(toy.length_m, 2.0);
  EXPECT_TRUE(toy.on);
  EXPECT_EQ(error_of("{length_m: high}", Syntax::Yaml), "toy.yaml: length_m: expected a finite number (got 'high')");
  EXPECT_EQ(error_of("{length_m: -0.5}", Syntax::Yaml), "toy.yaml: length_m: must be in (0, 10] (got -0.5)");
  EXPECT_EQ(error_of("{on: maybe}", Syntax::Yaml), "toy.yaml: on: expected true or false");
  EXPECT_NE(error_of("{colour: red}", Syntax::Yaml).find("toy.yaml: colour: unknown key (allowed: length_m, count,"),
            std::string::npos);
  EXPECT_EQ(error_of("[1, 2]", Syntax::Yaml), "toy.yaml: must be a map of keys");
}

TEST(ConfigEngine, RequiredKeysAndWherePrefix) {
  OptionKeys<Toy> table = toy_keys();
  table[0] = keys::required(table[0]);
  Toy toy;
  try {
    read_map(YAML::Load("{count: 1}"), table, KeySource{"s.yaml", "objects[3]", Syntax::Yaml}, toy);
    FAIL() << "no error";
  } catch (const KeyError& e) {
    EXPECT_STREQ(e.what(), "s.yaml: objects[3].length_m: missing required key");
    EXPECT_EQ(e.key(), "objects[3].length_m");
  }
}

TEST(ConfigEngine, OverridesReplaceFileValuesAndRulesBlameTheLastSet) {
  const KeySet keys = KeySet::of(toy_keys());
  Given given;
  flatten(YAML::Load("{low_m: 0.5}"), keys, KeySource{"toy.yaml", "", Syntax::Plain}, {}, given);
  add_override("high_m=0.2", keys, "toy.yaml", given);
  Toy toy;
  assign(toy_keys(), given, KeySource{"toy.yaml", "", Syntax::Plain}, toy);
  EXPECT_DOUBLE_EQ(toy.high_m, 0.2);
  try {
    check_rules(toy, kRules, given, KeySource{"toy.yaml", "", Syntax::Plain});
    FAIL() << "no error";
  } catch (const KeyError& e) {
    EXPECT_STREQ(e.what(), "toy.yaml: --set high_m: low_m (0.5) must be < high_m (0.2)");
  }
  EXPECT_THROW(add_override("inner=1", keys, "toy.yaml", given), KeyError);
  try {
    add_override("lenght_m=1", keys, "toy.yaml", given);
  } catch (const KeyError& e) {
    EXPECT_STREQ(e.what(), "toy.yaml: --set lenght_m: unknown key (did you mean length_m?)");
  }
}

TEST(ConfigEngine, CheckOptionsValidatesRangesAndRules) {
  Toy toy;
  EXPECT_NO_THROW(keys::check_options(toy, toy_keys(), kRules, "toy."));
  toy.count = 9;
  try {
    keys::check_options(toy, toy_keys(), kRules, "toy.");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "toy.count: must be in [1, 5] (got 9)");
  }
  toy.count = 1;
  toy.low_m = 2.0;
  EXPECT_THROW(keys::check_options(toy, toy_keys(), kRules, "toy."), std::invalid_argument);
}

}  // namespace
}  // namespace omni
