// Study files: grid and zip expansion, ranges, key paths applied through the config reader
// (every key of every shipped config reachable, unknown paths refused with the nearest), and
// the bad-input table (message and the study file's line).
#include "io/study.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "io/sim_config.hpp"
#include "io/text.hpp"
#include "sim/kinematics/error.hpp"
#include "tests/test_support.hpp"

namespace crashreel {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const std::vector<std::string> kFigures = {"far.hic", "hic36.hic", "max_head_excursion_in",
                                           "head_strike.t", "far.pass"};

fs::path Bulkhead() { return test::SourcePath("assets/runs/bulkhead-head-strike.yaml"); }

StudySpec Parse(const std::string& body) {
  const fs::path dir = test::ScratchDir("study_parse");
  const std::string text = "base: " + Bulkhead().string() + "\n" + body;
  return ParseStudy(text, dir / "study.yaml", kFigures);
}

TEST(Study, GridIsEveryCombinationTheLastFastest) {
  const StudySpec s =
      Parse("vary:\n  ahead.contact.A_lb: [360, 720, 1080]\n  ahead.row_pitch_in: [35, 37]\n");
  ASSERT_EQ(s.parameters.size(), 2u);
  const auto v = ExpandStudy(s);
  ASSERT_EQ(v.size(), 6u);
  const std::vector<std::vector<std::string>> expected = {
      {"360", "35"}, {"360", "37"}, {"720", "35"}, {"720", "37"}, {"1080", "35"}, {"1080", "37"}};
  for (std::size_t k = 0; k < v.size(); ++k) {
    EXPECT_EQ(v[k].index, static_cast<int>(k));
    EXPECT_EQ(v[k].values, expected[k]);
  }
}

TEST(Study, ZipGoesElementByElement) {
  const StudySpec s = Parse(
      "combine: zip\nvary:\n  ahead.contact.A_lb: [360, 720, 1080]\n"
      "  ahead.contact.B_per_in: [0.5, 0.71, 0.9]\n");
  const auto v = ExpandStudy(s);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0].values, (std::vector<std::string>{"360", "0.5"}));
  EXPECT_EQ(v[2].values, (std::vector<std::string>{"1080", "0.9"}));
}

TEST(Study, RangesByStepAndCount) {
  const StudySpec s = Parse(
      "vary:\n  ahead.row_pitch_in: { from: 33, to: 41, step: 2 }\n"
      "  ahead.contact.B_per_in: { from: 0.5, to: 0.9, count: 5 }\n"
      "  restraint.slack_in: { from: 0, to: 0.3, step: 0.1 }\n");
  EXPECT_EQ(s.parameters[0].values, (std::vector<std::string>{"33", "35", "37", "39", "41"}));
  EXPECT_EQ(s.parameters[1].values, (std::vector<std::string>{"0.5", "0.6", "0.7", "0.8", "0.9"}));
  // 0.3 / 0.1 is 2.9999999999999996 in doubles: the end is kept.
  EXPECT_EQ(s.parameters[2].values, (std::vector<std::string>{"0", "0.1", "0.2", "0.3"}));
  EXPECT_EQ(ExpandStudy(s).size(), 5u * 5u * 4u);
}

TEST(Study, KeyPathsReachTheConfigReader) {
  const auto read = [](const std::vector<std::pair<std::string, std::string>>& values) {
    return ParseSimConfig(ApplyKeyPaths(Bulkhead(), values), "variant.yaml").config;
  };
  const auto a = read({{"ahead.contact.A_lb", "900"}, {"ahead.row_pitch_in", "38"}});
  EXPECT_NEAR(a.front_contact.law.A, 900 * kPoundForce, 1e-9);
  EXPECT_NEAR(a.front_contact.law.B, 0.71 / kInch, 1e-9);  // the base's, kept
  EXPECT_NEAR(a.row_pitch, 38 * kInch, 1e-12);
  // restraint: lap (the short form) becomes { type: lap, slack_in: 1.5 }.
  const auto b = read({{"restraint.slack_in", "1.5"}});
  EXPECT_EQ(b.restraint, dynamics::Restraint::kLap);
  EXPECT_NEAR(b.belt_slack, 1.5 * kInch, 1e-12);
  const auto c = read({{"pulse.triangle.peak_g", "12"}, {"occupant", "gebod-50th-male"}});
  EXPECT_NEAR(c.sled.pulse.Peak(), 12 * kStandardGravity, 1e-9);
  EXPECT_NEAR(c.sled.pulse.End(), 0.160, 1e-12);  // rise and duration of the base
  EXPECT_EQ(c.occupant_name, "gebod-50th-male");
  // A structured value replaces the node.
  const auto d = read({{"ahead.contact", "{ law: polynomial, k1_lb_in: 150 }"}});
  EXPECT_EQ(d.front_contact.law.kind, dynamics::ForceLaw::Kind::kPolynomial);
  EXPECT_NEAR(d.front_contact.law.k1, 150 * kPoundForce / kInch, 1e-9);
}

// Relative file names of the base (a pulse table) are made absolute: the variant's text reads
// the same from any folder.
TEST(Study, RelativeFilesOfTheBaseStayValid) {
  const fs::path dir = test::ScratchDir("study_relative");
  test::WriteFile(dir, "pulse.csv", "time_ms,decel_g\n0,0\n50,10\n100,0\n");
  const fs::path base =
      test::WriteFile(dir, "base.yaml", "pulse: { table: pulse.csv }\ninitial_speed_ft_s: 30\n");
  const std::string text = ApplyKeyPaths(base, {{"initial_speed_ft_s", "35"}});
  EXPECT_THAT(text, HasSubstr((dir / "pulse.csv").string()));
  const auto c = ParseSimConfig(text, "/elsewhere/variant.yaml").config;
  EXPECT_NEAR(c.sled.initial_speed, 35 * 12 * kInch, 1e-12);
  EXPECT_NEAR(c.sled.pulse.Peak(), 10 * kStandardGravity, 1e-9);
}

// Every key of every shipped config is reachable by its path: its own value reads back; a value
// of the wrong kind (a map) at that path is refused by the reader, in a message naming the key
// (so the reader read that node); and a misspelt path is refused with the real path suggested.
TEST(Study, EveryShippedConfigKeyIsReachable) {
  std::vector<fs::path> configs;
  for (const auto& e : fs::recursive_directory_iterator(test::SourcePath("assets/runs")))
    if (e.path().extension() == ".yaml" && e.path().filename() != "scene.yaml")
      configs.push_back(e.path());
  ASSERT_GE(configs.size(), 6u);
  int leaves = 0;
  for (const fs::path& config : configs) {
    SCOPED_TRACE(config.string());
    const std::string text = ReadTextFile(config.string());
    const SimConfigFile original = ParseSimConfig(text, config.string());
    for (const auto& [path, value] : ConfigKeyPaths(text, config.string())) {
      SCOPED_TRACE(path + " = " + value);
      ++leaves;
      EXPECT_NO_THROW(
          (void)ParseSimConfig(ApplyKeyPaths(config, {{path, value}}), config.string()));
      const std::string last = path.substr(path.rfind('.') + 1);
      try {
        (void)ParseSimConfig(ApplyKeyPaths(config, {{path, "{ zz: 1 }"}}), config.string());
        ADD_FAILURE() << "a map at " << path << " was not refused";
      } catch (const Error& e) {
        // The key itself, or (for a key of a short form's map such as `pulse: NAME`) the map.
        const std::string parent =
            path.find('.') == std::string::npos ? path : path.substr(0, path.find('.'));
        EXPECT_TRUE(std::string(e.what()).find(last) != std::string::npos ||
                    std::string(e.what()).find(parent) != std::string::npos)
            << e.what();
      }
      const fs::path dir = test::ScratchDir("study_reach");
      try {
        (void)ParseStudy("base: " + config.string() + "\nvary:\n  " + path + "x: [1]\n",
                         dir / "s.yaml", kFigures);
        ADD_FAILURE() << path << "x was not refused";
      } catch (const Error& e) {
        EXPECT_THAT(e.what(), HasSubstr("s.yaml:3: unknown key path '" + path +
                                        "x' (did you "
                                        "mean '" +
                                        path + "'?)"));
      }
    }
  }
  EXPECT_GE(leaves, 60);
}

struct BadStudy {
  const char* body;      // after the base line (line 1)
  const char* expected;  // substring of the message, with the line
};

TEST(Study, BadInputTable) {
  const BadStudy rows[] = {
      {"vary:\n  ahead.contact.A_ib: [720]\n",
       "study.yaml:3: unknown key path 'ahead.contact.A_ib' (did you mean 'ahead.contact.A_lb'?)"},
      {"vary:\n  ahaed.row_pitch_in: [35]\n",
       "study.yaml:3: unknown key path 'ahaed.row_pitch_in' (did you mean 'ahead.row_pitch_in'?)"},
      {"vary:\n  ahead.contact.A_lb:\n    - 720\n    - big\n",
       "study.yaml:5: vary ahead.contact.A_lb = big: A_lb is not a number: 'big'"},
      {"vary:\n  ahead.row_pitch_in: [10]\n",
       "study.yaml:3: vary ahead.row_pitch_in = 10: row_pitch_in must be from 20 to 80, got 10"},
      {"vary:\n  ahead.kind: [bulkhead, wall]\n", "study.yaml:3: vary ahead.kind = wall: "},
      {"vary:\n  ahead.row_pitch_in: { from: 40, to: 35, step: 1 }\n",
       "study.yaml:3: vary ahead.row_pitch_in range is empty: from 40 to 35 by step 1 has no "
       "value"},
      {"vary:\n  ahead.row_pitch_in: []\n", "study.yaml:3: vary ahead.row_pitch_in has no values"},
      {"vary:\n  ahead.row_pitch_in: { from: 35, to: 40, step: 0 }\n",
       "study.yaml:3: step must be greater than 0"},
      {"vary:\n  ahead.row_pitch_in: { from: 35, to: 40, step: 1, count: 3 }\n",
       "study.yaml:3: vary ahead.row_pitch_in range needs step or count (one of them)"},
      {"vary:\n  ahead.row_pitch_in: { from: 35, step: 1 }\n",
       "study.yaml:3: vary ahead.row_pitch_in range needs from and to"},
      {"vary:\n  ahead.row_pitch_in: 35\n",
       "study.yaml:3: vary ahead.row_pitch_in must be a list of values or a range"},
      {"vary:\n  ahead.row_pitch_in: [35]\nplots:\n  - { x: ahead.row_pitch_in, y: far.hicc }\n",
       "study.yaml:5: plot y 'far.hicc' is not a figure of a run's summary (did you mean "
       "'far.hic'?)"},
      {"vary:\n  ahead.row_pitch_in: [35]\nplots:\n  - { x: ahead.row_pitch, y: far.hic }\n",
       "study.yaml:5: plot x 'ahead.row_pitch' is not a key path the study varies (did you mean "
       "'ahead.row_pitch_in'?)"},
      {"vary:\n  occupant: [hybrid2-50th, gebod-50th-male]\nplots:\n  - { x: occupant, y: "
       "far.hic }\n",
       "study.yaml:5: plot x 'occupant' takes the value 'hybrid2-50th', not a number"},
      {"vary:\n  ahead.row_pitch_in: [35]\nplots:\n  - { x: ahead.row_pitch_in, y: [far.hic, "
       "hic36.hic], right: head_strike.t }\n",
       "study.yaml:5: plot right (a figure on a right y axis) needs a single y figure, not 2 "
       "panels"},
      {"vary:\n  ahead.row_pitch_in: [35]\nplots:\n  - { x: ahead.row_pitch_in, y: far.hic, "
       "right: head_strike.tt }\n",
       "study.yaml:5: plot right 'head_strike.tt' is not a figure of a run's summary"},
      {"vary:\n  ahead.row_pitch_in: [35]\nresults: [hic]\n",
       "study.yaml:4: result 'hic' is not a figure of a run's summary"},
      {"combine: zip\nvary:\n  ahead.row_pitch_in: [35, 36]\n  ahead.contact.A_lb: [720]\n",
       "study.yaml:4: combine zip needs every key path to have as many values: "
       "ahead.row_pitch_in has 2, ahead.contact.A_lb has 1"},
      {"combine: cross\nvary:\n  ahead.row_pitch_in: [35]\n", "study.yaml:2: combine"},
      {"varry:\n  ahead.row_pitch_in: [35]\n",
       "study.yaml:2: unknown key 'varry' in the study (did you mean 'vary'?)"},
      {"title: x\n", "study.yaml:1: the study needs vary"},
      {"vary:\n  ahead.row_pitch_in: [35]\nstills: { at: [head-strike, never] }\n",
       "study.yaml:4: stills at 'never' is not head-strike, max-excursion or a time in s"},
      {"vary:\n  ahead.row_pitch_in: [35]\nstills: { at: [head-strike] }\ncontact_sheet: end\n",
       "study.yaml:5: contact_sheet"},
      {"vary:\n  ahead.row_pitch_in: [35]\n  ahead.row_pitch_in: [36]\n",
       "study.yaml:4: key path 'ahead.row_pitch_in' repeats line 3"},
  };
  for (const BadStudy& row : rows) {
    SCOPED_TRACE(row.body);
    try {
      (void)Parse(row.body);
      ADD_FAILURE() << "not refused";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(row.expected));
    }
  }
  // A study without a base.
  try {
    (void)ParseStudy("vary: { ahead.row_pitch_in: [35] }\n", "s.yaml", kFigures);
    ADD_FAILURE() << "no base, not refused";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("s.yaml:1: the study needs a base"));
  }
}

// A combination the reader refuses (a corner of the grid) is not a study error: it is that
// variant's failure, found when the variant runs.
TEST(Study, RefusedCombinationIsLeftToTheVariant) {
  const StudySpec s = Parse(
      "vary:\n  pulse.triangle.rise_ms: [80, 120]\n  pulse.triangle.duration_ms: [100, 160]\n");
  const auto v = ExpandStudy(s);
  ASSERT_EQ(v.size(), 4u);
  EXPECT_NO_THROW((void)ParseSimConfig(VariantConfig(s, v[0]), "v0.yaml"));
  try {
    (void)ParseSimConfig(VariantConfig(s, v[2]), "v2.yaml");  // rise 120, duration 100
    ADD_FAILURE() << "not refused";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("triangle duration_ms must exceed rise_ms"));
  }
}

TEST(Study, PlotsAddTheirFiguresToTheResults) {
  const StudySpec s = Parse(
      "vary:\n  ahead.contact.A_lb: [360, 720]\nresults: [hic36.hic]\nplots:\n"
      "  - { x: ahead.contact.A_lb, y: [far.hic, max_head_excursion_in] }\n"
      "stills: { at: [head-strike, 0.1], size: [320, 180] }\ncontact_sheet: t0.1s\n");
  EXPECT_EQ(s.results, (std::vector<std::string>{"hic36.hic", "far.hic", "max_head_excursion_in"}));
  const StudySpec twin = Parse(
      "vary:\n  ahead.contact.A_lb: [360, 720]\nplots:\n"
      "  - { x: ahead.contact.A_lb, y: far.hic, right: head_strike.t }\n");
  ASSERT_EQ(twin.plots.size(), 1u);
  EXPECT_EQ(twin.plots[0].y, std::vector<std::string>{"far.hic"});
  EXPECT_EQ(twin.plots[0].right, "head_strike.t");
  EXPECT_EQ(twin.results, (std::vector<std::string>{"far.hic", "head_strike.t"}));
  ASSERT_EQ(s.stills.size(), 2u);
  EXPECT_EQ(s.stills[1].kind, StudyStill::Kind::kTime);
  EXPECT_DOUBLE_EQ(s.stills[1].time, 0.1);
  EXPECT_EQ(s.contact_sheet, 1);
  EXPECT_EQ(s.still_width, 320);
}

}  // namespace
}  // namespace crashreel
