// YamlFields: defaults kept, values read, unknown keys and wrong types named with file:line.
#include "rfidslam/io/yaml_fields.hpp"

#include <gtest/gtest.h>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/text_reader.hpp"

namespace rfidslam::io {
namespace {

struct ExampleConfig {
  double sigma_v = 0.05;
  int beams = 682;
  bool enabled = false;
  std::string name = "ekf";
  Vec2 size = Vec2(1, 2);
  std::vector<double> gains = {1.0};
  double nested_gain = 3.0;
};

ExampleConfig load(const std::string& text) {
  ExampleConfig cfg;
  YamlFields fields(load_yaml_text(text, "cfg.yaml"), "cfg.yaml");
  fields.get("sigma_v", cfg.sigma_v);
  fields.get("beams", cfg.beams);
  fields.get("enabled", cfg.enabled);
  fields.get("name", cfg.name);
  fields.get("size", cfg.size);
  fields.get("gains", cfg.gains);
  YamlFields nested = fields.child("nested");
  nested.get("gain", cfg.nested_gain);
  nested.finish();
  fields.finish();
  return cfg;
}

void expect_config_error(const std::string& text, const std::string& message) {
  try {
    load(text);
    ADD_FAILURE() << "no ConfigError for: " << text;
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).substr(0, message.size()), message) << e.what();
  }
}

TEST(YamlFields, MissingKeysKeepDefaults) {
  const ExampleConfig cfg = load("");
  EXPECT_EQ(cfg.sigma_v, 0.05);
  EXPECT_EQ(cfg.beams, 682);
  EXPECT_EQ(cfg.name, "ekf");
  EXPECT_EQ(load("{}\n").gains, std::vector<double>{1.0});
}

TEST(YamlFields, ReadsEveryType) {
  const ExampleConfig cfg = load(
      "sigma_v: 0.1\nbeams: 10\nenabled: true\nname: x y\nsize: [3, 4.5]\ngains: [1, 2, 3]\n"
      "nested:\n  gain: -1e-3\n");
  EXPECT_EQ(cfg.sigma_v, 0.1);
  EXPECT_EQ(cfg.beams, 10);
  EXPECT_TRUE(cfg.enabled);
  EXPECT_EQ(cfg.name, "x y");
  EXPECT_EQ(cfg.size, Vec2(3, 4.5));
  EXPECT_EQ(cfg.gains, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(cfg.nested_gain, -1e-3);
}

TEST(YamlFields, UnknownKeyIsAnErrorNamingFileLineAndKey) {
  expect_config_error("sigma_v: 1\nsigma_w: 2\n", "cfg.yaml:2: sigma_w: unknown key");
  expect_config_error("nested:\n  gian: 1\n", "cfg.yaml:2: nested.gian: unknown key");
}

TEST(YamlFields, WrongTypesAreNamed) {
  expect_config_error("sigma_v: fast\n", "cfg.yaml:1: sigma_v: expected a number, got 'fast'");
  expect_config_error("sigma_v: .nan\n", "cfg.yaml:1: sigma_v: number must be finite");
  expect_config_error("beams: 1.5\n", "cfg.yaml:1: beams: expected an integer, got '1.5'");
  expect_config_error("beams: 99999999999\n", "cfg.yaml:1: beams: integer 99999999999 is out");
  expect_config_error("enabled: yes please\n", "cfg.yaml:1: enabled: expected true or false");
  expect_config_error("size: [1]\n", "cfg.yaml:1: size: expected a list of 2 numbers");
  expect_config_error("gains: [1, x]\n", "cfg.yaml:1: gains[1]: expected a number, got 'x'");
  expect_config_error("nested: 3\n", "cfg.yaml:1: nested: expected a mapping");
  expect_config_error("- 1\n", "cfg.yaml:1: top level: expected a mapping");
}

TEST(YamlFields, RequireNamesMissingKey) {
  YamlFields fields(load_yaml_text("a: 1\n"), "r.yaml");
  double b = 0;
  EXPECT_THROW(fields.require("b", b), ConfigError);
}

TEST(YamlFields, QuotedAndRealTextReadsBack) {
  for (const std::string s : {"plain", "with: colon", "quote \" and \\ backslash", "", "\n\t", "- x"}) {
    const YAML::Node n = load_yaml_text("k: " + yaml_quoted(s) + "\n");
    EXPECT_EQ(n["k"].Scalar(), s);
  }
  EXPECT_EQ(yaml_real(1e-7), "1.0e-07");
  EXPECT_EQ(yaml_real(0.1), "0.1");
  EXPECT_EQ(yaml_real(2.5e+20), "2.5e+20");
  for (const double v : {1e-7, 0.1, 1.0 / 3.0, -2e300, 5e-324}) {
    EXPECT_EQ(parse_real(yaml_real(v)), v);
  }
}

}  // namespace
}  // namespace rfidslam::io
