// The typed-configuration mechanism on a struct of every kind of field: what it reads, what it
// refuses and how it says so, what config-keys lists and what run.json records.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Core>

#include "walkex/common/config/field.hpp"
#include "walkex/common/config/json_writer.hpp"
#include "walkex/common/config/key_list.hpp"
#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/common/sha256.hpp"

namespace walkex::config {

enum class Shape { kFlat, kSlope };
template <>
struct EnumWords<Shape> {
  static constexpr std::pair<Shape, const char*> kWords[] = {{Shape::kFlat, "flat"},
                                                             {Shape::kSlope, "slope"}};
};

namespace {

using ::testing::HasSubstr;

struct Gain {
  double omega = 1.0;
  double zeta = 1.0;
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(omega).in(0.0, 100.0));
    a(WALKEX_FIELD(zeta).in(0.0, 10.0).optional());
  }
};

struct Patch {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius_m = 1.0;
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(center));
    a(WALKEX_FIELD(radius_m).above(0.0).optional());
  }
};

struct Sine {
  double amplitude_m = 0.0;
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(amplitude_m).in(0.0, 1.0));
  }
};

constexpr const char* kSets[] = {"alpha", "beta"};

struct Example {
  Shape shape = Shape::kFlat;
  double clearance_m = 0.5;
  int octaves = 1;
  bool mapped = false;
  std::string solver = "mumps";
  Gain gain;
  std::optional<double> tolerance;
  std::vector<Patch> patches;
  std::map<std::string, double> floors;
  std::vector<std::pair<std::string, double>> per_suffix;
  std::map<std::string, Gain> presets;
  Sine sine;
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(shape).optional());
    a(WALKEX_FIELD(clearance_m).in(0.0, 10.0).doc("kept over the ground"));
    a(WALKEX_FIELD(octaves).in(1, 12).optional());
    a(WALKEX_FIELD(mapped).optional());
    static constexpr const char* kSolvers[] = {"mumps", "normal-equations"};
    a(WALKEX_FIELD(solver).oneOf(kSolvers).optional());
    a(WALKEX_FIELD(gain));
    a(WALKEX_FIELD(tolerance).above(0.0).optional());
    a(WALKEX_FIELD(patches).optional());
    a(WALKEX_FIELD(floors).oneOf(kSets).in(0.0, 1e6).optional());
    a(WALKEX_FIELD(per_suffix).in(0.0, 5.0).optional());
    a(WALKEX_FIELD(presets).optional());
    a.inlined(shape == Shape::kSlope, "shape: slope", sine);
  }
  void validate(const Validation& v) const {
    v.require(octaves <= 4 || !mapped, "octaves", "expected at most 4 octaves on a mapped terrain");
  }
};

constexpr const char* kGood = R"(shape: slope
clearance_m: 0.25
octaves: 3
gain: {omega: 2.5}
tolerance: 1.0e-8
patches:
  - {center: [1, 2]}
  - {center: [3, 4], radius_m: 0.5}
floors: {beta: 2}
per_suffix: {HFE: 1, HAA: 2}
presets:
  soft: &soft {omega: 3, zeta: 0.5}
  softer:
    <<: *soft
    zeta: 0.25
amplitude_m: 0.1
)";

std::string errorOf(const std::string& text) {
  try {
    parseConfig<Example>(text, "e.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(Config, ReadsEveryKindOfField) {
  const Example e = parseConfig<Example>(kGood, "e.yaml");
  EXPECT_EQ(e.shape, Shape::kSlope);
  EXPECT_EQ(e.clearance_m, 0.25);
  EXPECT_EQ(e.octaves, 3);
  EXPECT_EQ(e.solver, "mumps");
  EXPECT_EQ(e.gain.omega, 2.5);
  EXPECT_EQ(e.gain.zeta, 1.0);  // the default stays
  ASSERT_TRUE(e.tolerance.has_value());
  EXPECT_EQ(*e.tolerance, 1e-8);
  ASSERT_EQ(e.patches.size(), 2u);
  EXPECT_EQ(e.patches[1].center, Eigen::Vector2d(3, 4));
  EXPECT_EQ(e.patches[0].radius_m, 1.0);
  EXPECT_EQ(e.patches[1].radius_m, 0.5);
  EXPECT_EQ(e.floors.at("beta"), 2.0);
  ASSERT_EQ(e.per_suffix.size(), 2u);
  EXPECT_EQ(e.per_suffix[0].first, "HFE");       // the file's order
  EXPECT_EQ(e.presets.at("softer").omega, 3.0);  // from the merged map
  EXPECT_EQ(e.presets.at("softer").zeta, 0.25);  // its own key wins
  EXPECT_EQ(e.sine.amplitude_m, 0.1);
}

TEST(Config, RefusesWhatTheFieldListDoesNotAllowNamingFileLineAndField) {
  EXPECT_THAT(errorOf(replaced(kGood, "octaves: 3", "octave: 3")),
              HasSubstr("e.yaml:3: octave: unknown key (expected one of: shape, clearance_m"));
  EXPECT_THAT(errorOf(replaced(kGood, "clearance_m: 0.25", "clearance_m: 11")),
              HasSubstr("e.yaml:2: clearance_m: expected a number in [0, 10], got 11"));
  EXPECT_THAT(errorOf(replaced(kGood, "clearance_m: 0.25", "clearance_m: .nan")),
              HasSubstr("clearance_m: expected a finite number"));
  EXPECT_THAT(errorOf(replaced(kGood, "clearance_m: 0.25", "clearance_m: .inf")),
              HasSubstr("clearance_m: expected a finite number"));
  EXPECT_THAT(errorOf(replaced(kGood, "clearance_m: 0.25", "clearance_m: lots")),
              HasSubstr("clearance_m: expected a number, got 'lots'"));
  EXPECT_THAT(errorOf(replaced(kGood, "clearance_m: 0.25\n", "")),
              HasSubstr("e.yaml:1: clearance_m: missing (expected a number in [0, 10])"));
  EXPECT_THAT(errorOf(replaced(kGood, "octaves: 3", "octaves: 2.5")),
              HasSubstr("e.yaml:3: octaves: expected a whole number, got 2.5"));
  EXPECT_THAT(errorOf(replaced(kGood, "shape: slope", "shape: hills")),
              HasSubstr("shape: expected one of flat, slope, got 'hills'"));
  EXPECT_THAT(errorOf("clearance_m: 1\ngain: {omega: 1}\nsolver: ma27\n"),
              HasSubstr("e.yaml:3: solver: expected one of mumps, normal-equations, got 'ma27'"));
  EXPECT_THAT(errorOf(replaced(kGood, "gain: {omega: 2.5}", "gain: {omega: 2.5, zta: 1}")),
              HasSubstr("e.yaml:4: gain.zta: unknown key (expected one of: omega, zeta)"));
  EXPECT_THAT(errorOf(replaced(kGood, "gain: {omega: 2.5}", "gain: 2.5")),
              HasSubstr("e.yaml:4: gain: expected a map"));
  EXPECT_THAT(errorOf(replaced(kGood, "tolerance: 1.0e-8", "tolerance: 0")),
              HasSubstr("tolerance: expected a number > 0, got 0"));
  EXPECT_THAT(errorOf(replaced(kGood, "{center: [1, 2]}", "{center: [1]}")),
              HasSubstr("e.yaml:7: patches[0].center: expected [a, b]"));
  EXPECT_THAT(errorOf(replaced(kGood, "radius_m: 0.5", "radius_m: -1")),
              HasSubstr("patches[1].radius_m: expected a number > 0, got -1"));
  EXPECT_THAT(errorOf(replaced(kGood, "floors: {beta: 2}", "floors: {gamma: 2}")),
              HasSubstr("floors.gamma: unknown key (expected one of: alpha, beta)"));
  EXPECT_THAT(errorOf(replaced(kGood, "HAA: 2", "HAA: 6")),
              HasSubstr("per_suffix.HAA: expected a number in [0, 5], got 6"));
  EXPECT_THAT(errorOf(replaced(kGood, "zeta: 0.25", "zeta: 0.25\n    omga: 1")),
              HasSubstr("presets.softer.omga: unknown key"));
  EXPECT_THAT(errorOf(replaced(kGood, "amplitude_m: 0.1", "amplitude_m: 2")),
              HasSubstr("amplitude_m: expected a number in [0, 1], got 2"));
  // A key another `shape` would take is unknown to this one.
  EXPECT_THAT(errorOf(replaced(kGood, "shape: slope", "shape: flat")),
              HasSubstr("amplitude_m: unknown key"));
  EXPECT_THAT(errorOf(replaced(kGood, "octaves: 3", "octaves: 5\nmapped: true")),
              HasSubstr("e.yaml:3: octaves: expected at most 4 octaves on a mapped terrain"));
  EXPECT_THAT(errorOf("clearance_m: [1\n"), HasSubstr("e.yaml:2: YAML: malformed"));
  EXPECT_THAT(errorOf("- 1\n- 2\n"), HasSubstr("e.yaml:1: document: expected a map"));
}

TEST(Config, TheErrorCarriesItsPartsForCallersThatPointAtTheFile) {
  try {
    parseConfig<Example>(replaced(kGood, "clearance_m: 0.25", "clearance_m: 11"), "e.yaml");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "e.yaml");
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "clearance_m");
  }
}

TEST(Config, KeyListComesFromTheFieldList) {
  const std::vector<KeyInfo> keys = listKeys<Example>();
  const auto find = [&](const std::string& path) -> const KeyInfo* {
    for (const KeyInfo& k : keys)
      if (k.path == path) return &k;
    return nullptr;
  };
  const KeyInfo* c = find("clearance_m");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->unit, "m");
  EXPECT_EQ(c->range, "[0, 10]");
  EXPECT_TRUE(c->required);
  EXPECT_EQ(c->doc, "kept over the ground");
  const KeyInfo* z = find("gain.zeta");
  ASSERT_NE(z, nullptr);
  EXPECT_EQ(z->default_value, "1");
  ASSERT_NE(find("patches[].radius_m"), nullptr);
  EXPECT_EQ(find("patches[].radius_m")->range, "> 0");
  ASSERT_NE(find("presets.<name>.omega"), nullptr);
  ASSERT_NE(find("floors"), nullptr);
  EXPECT_EQ(find("floors")->type, "map: alpha, beta → number");
  EXPECT_EQ(find("shape")->type, "one of flat, slope");
  ASSERT_NE(find("amplitude_m"), nullptr);
  EXPECT_THAT(find("amplitude_m")->doc, HasSubstr("(shape: slope)"));
  const std::string table = formatKeyTable(keys);
  EXPECT_THAT(table, HasSubstr("clearance_m"));
  EXPECT_THAT(table, HasSubstr("(required)"));
}

TEST(Config, EffectiveConfigurationHasEveryFieldAfterDefaults) {
  const nlohmann::json j = effectiveConfig(parseConfig<Example>(kGood, "e.yaml"));
  EXPECT_EQ(j.at("shape"), "slope");
  EXPECT_EQ(j.at("gain").at("zeta"), 1.0);
  EXPECT_EQ(j.at("patches").at(1).at("center").at(0), 3.0);
  EXPECT_EQ(j.at("solver"), "mumps");
  EXPECT_EQ(j.at("amplitude_m"), 0.1);
  EXPECT_EQ(j.at("presets").at("softer").at("omega"), 3.0);
  EXPECT_TRUE(effectiveConfig(Example{}).at("tolerance").is_null());
}

std::string overrideError(const std::vector<Override>& o) {
  try {
    parseConfig<Example>(kGood, "e.yaml", o);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Config, OverridesAreReadLikeTheFilesOwnValues) {
  const Example e = parseConfig<Example>(
      kGood, "e.yaml",
      {parseOverride("clearance_m=0.75", "--set"), parseOverride("gain.zeta=0.5", "--set"),
       parseOverride("patches[1].radius_m=0.25", "--set"),
       parseOverride("presets.firm.omega=7", "--set"), parseOverride("tolerance=1e-6", "--set"),
       parseOverride("per_suffix={HFE: 3}", "--set")});
  EXPECT_EQ(e.clearance_m, 0.75);
  EXPECT_EQ(e.gain.omega, 2.5);  // the file's, beside the override
  EXPECT_EQ(e.gain.zeta, 0.5);   // a key the file did not have
  EXPECT_EQ(e.patches[1].radius_m, 0.25);
  EXPECT_EQ(e.patches[0].radius_m, 1.0);
  EXPECT_EQ(e.presets.at("firm").omega, 7.0);  // a map entry added
  EXPECT_EQ(*e.tolerance, 1e-6);
  ASSERT_EQ(e.per_suffix.size(), 1u);  // a whole map replaced
  EXPECT_EQ(e.per_suffix[0].second, 3.0);
}

TEST(Config, ABadOverrideIsRefusedNamingItselfNotALine) {
  EXPECT_THAT(overrideError({parseOverride("clearance_m=11", "--set")}),
              HasSubstr("--set clearance_m=11 (over e.yaml): clearance_m: expected a number in "
                        "[0, 10], got 11"));
  EXPECT_THAT(overrideError({parseOverride("gain.zta=1", "--set")}),
              HasSubstr("--set gain.zta=1 (over e.yaml): gain.zta: unknown key"));
  EXPECT_THAT(overrideError({parseOverride("patches[2].radius_m=1", "--set")}),
              HasSubstr("patches[2]: index past the list's 2 entries"));
  EXPECT_THAT(overrideError({parseOverride("clearance_m.x=1", "--set")}),
              HasSubstr("clearance_m.x: its parent is not a map in the file"));
  EXPECT_THAT(overrideError({parseOverride("clearance_m=[1", "--set")}),
              HasSubstr("clearance_m: malformed value"));
  EXPECT_THAT(
      overrideError({parseOverride("octaves=5", "--set"), parseOverride("mapped=true", "--set")}),
      HasSubstr("--set octaves=5 (over e.yaml): octaves: expected at most 4 octaves"));
  try {
    parseOverride("no-equals-sign", "--set");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--set: no-equals-sign: expected key.path=value"));
  }
}

/// The message of the ConfigError `f` throws ("" when it throws none).
template <class F>
std::string configError(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, AFolderADeviceAndAnOversizedFileAreRefusedByName) {
  const std::string dir = ::testing::TempDir();
  EXPECT_THAT(configError([&] { readFileText(dir); }), ::testing::HasSubstr("is a folder"));
  EXPECT_THAT(configError([] { readFileText("/dev/zero"); }),
              ::testing::HasSubstr("/dev/zero: file: is not a regular file"));
  const std::string big = dir + "/walkex_big_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(big) << std::string(2000, 'x');
  EXPECT_THAT(configError([&] { readFileText(big, 1000); }),
              ::testing::HasSubstr("is 2000 bytes; at most 1000 are read"));
  EXPECT_EQ(readFileText(big, 2000).size(), 2000u);
  std::remove(big.c_str());
  EXPECT_THAT(configError([] { readFileText("/nonexistent/x.yaml"); }),
              ::testing::HasSubstr("/nonexistent/x.yaml: file: cannot be opened"));
}

TEST(Config, AKeyGivenTwiceIsRefusedAtItsSecondLine) {
  EXPECT_THAT(configError([] { loadMap("a: 1\nb: 2\na: 3\n", "twice.yaml"); }),
              ::testing::HasSubstr("twice.yaml:3: a: given twice (first at line 1)"));
  EXPECT_THAT(configError([] { loadMap("a:\n  - {x: 1, y: 2, x: 3}\n", "nested.yaml"); }),
              ::testing::HasSubstr("nested.yaml:2: a[0].x: given twice (first at line 2)"));
  EXPECT_TRUE(loadMap("a: {x: 1}\nb: {x: 2}\n", "ok.yaml")["b"]["x"]);  // one per map is fine
  // Found by the config fuzz target: a list as a key escaped as yaml-cpp's "bad conversion".
  EXPECT_THAT(configError([] { loadMap("a: 1\nb: {[x]: 1}\n", "key.yaml"); }),
              ::testing::HasSubstr("key.yaml:2: b: a key must be a name"));
  // … and an alias inside the map it names (a cycle), and one that doubles itself 30 times.
  EXPECT_THAT(configError([] { loadMap("a: &x {b: *x}\n", "cycle.yaml"); }),
              ::testing::HasSubstr("nested deeper than 256 levels"));
  std::string laughs = "l0: &l0 [x, x]\n";
  for (int i = 1; i <= 30; ++i)
    laughs += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [*l" +
              std::to_string(i - 1) + ", *l" + std::to_string(i - 1) + "]\n";
  EXPECT_THAT(configError([&] { loadMap(laughs, "laughs.yaml"); }),
              ::testing::HasSubstr("more than 1 000 000 values"));
}

TEST(Config, YamlNestedTooDeepOrTooLongIsRefusedBeforeItIsParsed) {
  // 300 000 brackets overflowed yaml-cpp's recursive parser (a crash, not an error).
  const std::string deep = "a: 1\nb: " + std::string(300000, '[') + std::string(300000, ']');
  EXPECT_THAT(configError([&] { loadMap(deep, "deep.yaml"); }),
              ::testing::HasSubstr("deep.yaml:2: YAML: nested deeper than 64 levels"));
  std::string nested64 = "a: " + std::string(64, '[') + std::string(64, ']') + "\n";
  EXPECT_TRUE(loadMap(nested64, "ok.yaml")["a"].IsSequence());
  // Brackets in quotes and comments are text; an apostrophe inside a plain scalar opens nothing.
  const std::string quoted = "a: '" + std::string(100, '[') + "'\nb: \"" + std::string(100, '{') +
                             "\\\"\"  # " + std::string(100, '[') + "\nc: it's [1, [2]]\n";
  const YAML::Node q = loadMap(quoted, "quoted.yaml");
  EXPECT_EQ(q["a"].as<std::string>().size(), 100u);
  EXPECT_EQ(q["c"].as<std::string>(), "it's [1, [2]]");
  const std::string huge = "a: [" + std::string(kMaxYamlBytes, '0') + "]\n";
  EXPECT_THAT(configError([&] { loadMap(huge, "huge.yaml"); }),
              ::testing::HasSubstr("huge.yaml: file: is "));
}

TEST(Sha256, MatchesTheStandardsVectors) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  // 56 bytes: the length no longer fits in the first block.
  EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, AgreesWithSha256sumOnAFile) {
  if (std::system("command -v sha256sum > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "sha256sum (coreutils) not found";
  std::string text;
  for (int i = 0; i < 1000; ++i) text += "line " + std::to_string(i * 7919 % 1013) + "\n";
  const std::string path = testing::TempDir() + "/sha256_oracle.txt";
  std::ofstream(path) << text;
  FILE* p = popen(("sha256sum " + path).c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[65] = {};
  ASSERT_EQ(std::fread(buf, 1, 64, p), 64u);
  pclose(p);
  EXPECT_EQ(sha256Hex(text), std::string(buf));
}

}  // namespace
}  // namespace walkex::config
