// `crashreel simulate` end to end on a shipped config: the run folder's files read back with the
// project's own readers, and its scene renders with the default assets.
#include "tools/crashreel/simulate_command.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "io/channels_csv.hpp"
#include "io/json.hpp"
#include "io/png.hpp"
#include "io/pose_csv.hpp"
#include "io/scene.hpp"
#include "io/sim_config.hpp"
#include "pipeline/render_setup.hpp"
#include "tests/image_support.hpp"
#include "tests/test_support.hpp"
#include "tests/tools/cli_runner.hpp"
#include "tools/crashreel/cli.hpp"

namespace crashreel::cli {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;
namespace fs = std::filesystem;

using test::Cli;
using test::Result;

using test::Slurp;

TEST(CliSimulate, WritesARunThatReadsBackAndRenders) {
  const auto dir = test::ScratchDir("cli_simulate");
  const fs::path config = fs::path(CRASHREEL_SOURCE_DIR) / "assets/runs/far25-562-test2.yaml";
  const Result r = Cli({"simulate", config.string(), "-o", (dir / "run").string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("HIC36"));
  EXPECT_THAT(r.out, HasSubstr("energy residual"));
  EXPECT_THAT(r.out, HasSubstr("occupant hybrid2-50th (Part 572 Subpart B Hybrid II"));
  EXPECT_FALSE(fs::exists(dir / "run" / "targets.c3d")) << "only with --c3d";

  const PoseTrack poses = ReadPoseCsv(dir / "run" / "poses.csv");
  const std::vector<std::string> names = {
      "lower_torso",     "upper_torso",     "neck",          "head",       "right_thigh",
      "right_lower_leg", "right_upper_arm", "right_forearm", "left_thigh", "left_lower_leg",
      "left_upper_arm",  "left_forearm"};
  EXPECT_EQ(poses.order.size(), 12u);
  for (const auto& n : names) EXPECT_NE(poses.Find(n), nullptr) << n;
  EXPECT_EQ(poses.SampleCount(), 201u);  // 0..200 ms every 1 ms
  const SegmentTrack sled = ReadSledCsv(dir / "run" / "sled.csv");
  EXPECT_EQ(sled.times.size(), 201u);

  const ChannelTable channels = ReadChannelsCsv(dir / "run" / "channels.csv");
  EXPECT_EQ(channels.times().size(), 2001u);  // 10 kHz
  for (const char* n : {"head_ax", "head_az", "chest_ax", "pelvis_az", "lumbar_fz", "lap_belt"})
    EXPECT_NE(channels.Find(n), nullptr) << n;
  // The criteria command reads the file as it is.
  const Result criteria = Cli({"criteria", (dir / "run" / "channels.csv").string()});
  EXPECT_EQ(criteria.code, 0) << criteria.err;
  EXPECT_THAT(criteria.out, HasSubstr("HIC36"));

  const std::string summary = Slurp(dir / "run" / "summary.json");
  EXPECT_THAT(summary, HasSubstr("\"occupant\": \"hybrid2-50th\""));
  // The scene draws the dummy's geometry.
  EXPECT_THAT(Slurp(dir / "run" / "scene.yaml"), HasSubstr("occupants/hybrid2-50th/occupant.yaml"));
  for (const char* key : {"\"hic36\"", "\"si\"", "\"head_clip3ms_g\"", "\"far\"",
                          "\"max_head_excursion_in\"", "\"head_strike\"", "\"peaks\""})
    EXPECT_THAT(summary, HasSubstr(key));

  const fs::path still = dir / "still.png";
  const Result s = Cli({"still", (dir / "run" / "scene.yaml").string(), "--time", "0.15", "-o",
                        still.string(), "--size", "320x180"});
  ASSERT_EQ(s.code, 0) << s.err;
  const Image image = ReadPng(still);
  EXPECT_LT(test::CountColor(image, 255, 255, 255), image.width * image.height * 9 / 10);
}

// A summary.json's value at a path of keys ("peaks", "head_g").
DocValue At(const std::string& json, std::initializer_list<const char*> path) {
  DocValue v = ParseJson(json, "summary.json");
  for (const char* key : path) {
    const DocValue* member = v.Find(key);
    if (!member) {
      ADD_FAILURE() << "no " << key << " in " << json;
      return {};
    }
    v = *member;
  }
  return v;
}

double Number(const std::string& json, std::initializer_list<const char*> path) {
  const DocValue v = At(json, path);
  return v.type() == DocValue::Type::kNumber ? v.AsNumber() : 0;
}

std::string Text(const std::string& json, std::initializer_list<const char*> path) {
  const DocValue v = At(json, path);
  return v.type() == DocValue::Type::kString ? v.AsString() : "";
}

// --iso-mme: the channels as an ISO/TS 13499 folder that the criteria read as they read
// channels.csv (same results to the CSV's 6 digits), under the occupant's codes.
// An energy-absorbing seat is drawn stroking: the scene draws the seat in its parts, the pan
// and back riding the run's seat_pan body, the frame on the sled; the drawn pan has moved by
// the recorded stroke (channel seat_stroke, the absorber's coordinate) at every instant, and
// the panel plots the stroke and the lumbar column's deformation; the belts are anchored on the
// bucket.
TEST(CliSimulate, AStrokingSeatIsDrawnWhereItsStrokeSays) {
  const fs::path dir = test::ScratchDir("cli_simulate_ea_seat") / "run";
  const Result r = Cli(
      {"simulate", test::SourcePath("assets/runs/validation/v2-blackhawk-ea-seat.yaml").string(),
       "-o", dir.string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const pipeline::LoadedScene scene = pipeline::LoadSceneFiles(dir / "scene.yaml");
  EXPECT_TRUE(scene.warnings.empty()) << scene.warnings.front();  // seat_pan is drawn
  const pipeline::RenderSetup setup = pipeline::PrepareRender(scene);
  const render::Body *pan = nullptr, *frame = nullptr;
  for (const render::Body& b : setup.model.bodies) {
    if (b.name == "seat-pan") pan = &b;
    if (b.name == "seat-frame") frame = &b;
  }
  ASSERT_TRUE(pan && frame);
  EXPECT_EQ(pan->anchor, render::Anchor::kSegment);
  EXPECT_EQ(pan->segment, "seat_pan");
  EXPECT_EQ(frame->anchor, render::Anchor::kSled);
  const ChannelTable channels = ReadChannelsCsv(dir / "channels.csv");
  const Channel* stroke = channels.Find("seat_stroke");
  ASSERT_NE(stroke, nullptr);
  const Eigen::Vector3d rest = setup.model.BodyPose(*pan, 0, render::Frame::kSled).p;
  double largest = 0;
  for (const double t : {0.03, 0.05, 0.08, 0.12}) {
    const std::size_t k = static_cast<std::size_t>(std::lround(t / 1e-4));
    ASSERT_NEAR(channels.times()[k], t, 1e-9);
    const double moved = (setup.model.BodyPose(*pan, t, render::Frame::kSled).p - rest).norm();
    EXPECT_NEAR(moved, stroke->values[k], 2e-5) << t;  // the pose file's 0.1 um
    largest = std::max(largest, moved);
  }
  EXPECT_GT(largest, 0.1) << "the seat strokes inches, not nothing";
  // The belts ride the bucket, as the simulation anchors them: both ends of the lap belt and
  // the torso strap's upper end are points of seat_pan.
  ASSERT_EQ(setup.model.belts.size(), 2u);
  for (const render::Belt& b : setup.model.belts) {
    ASSERT_FALSE(b.path.empty()) << b.name;
    EXPECT_EQ(b.path.front().anchor, render::Anchor::kSegment) << b.name;
    EXPECT_EQ(b.path.front().segment, "seat_pan") << b.name;
  }
  EXPECT_EQ(setup.model.belts[0].path.back().segment, "seat_pan");
  // info says what each part rides.
  const Result info = Cli({"info", (dir / "scene.yaml").string()});
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_THAT(info.out, HasSubstr("  seat-frame (sled) seat-frame.obj\n"));
  EXPECT_THAT(info.out, HasSubstr("  seat-pan (on segment seat_pan) seat-pan.obj\n"));
  ASSERT_EQ(setup.panel.size(), 4u);
  EXPECT_EQ(setup.panel[3].series.at(0).label, "seat_stroke");
  EXPECT_EQ(setup.panel[2].series.at(0).label, "lumbar_deformation");
  // A segment the run does not have is refused at its line, with the nearest names.
  std::string text = Slurp(dir / "scene.yaml");
  text.replace(text.find("segment: seat_pan"), 17, "segment: seat_pen");
  const fs::path bad = test::WriteFile(dir, "bad.yaml", text);
  const Result refused = Cli({"still", bad.string(), "-o", (dir / "bad.png").string()});
  EXPECT_EQ(refused.code, 1);
  EXPECT_THAT(refused.err,
              HasSubstr("bad.yaml:8: objects.segment: the run has no segment 'seat_pen'"));
  EXPECT_THAT(refused.err, HasSubstr("(did you mean 'seat_pan'?)"));
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
}

// A seat back ahead that can break over is drawn on its own body: one row pitch ahead at rest,
// turned as the run's seat_ahead_back_rotation says at every instant; the row ahead's copy
// (seat2) holds the frame and pan only, so the back is not drawn twice.
TEST(CliSimulate, ABreakingOverBackAheadIsDrawnOnItsBody) {
  const fs::path dir = test::ScratchDir("cli_simulate_ahead_breakover");
  const fs::path config = test::WriteFile(
      dir, "breakover.yaml",
      Slurp(test::SourcePath("assets/runs/far25-562-test2.yaml")) +
          "ahead:\n  kind: seat\n  row_pitch_in: 35\n  breakover: { torque_in_lb: 3000, "
          "weight_lb: 10, centre_in: [-3.4, -27.8], Iyy_lb_s2_in: 0.5 }\n");
  const Result r = Cli({"simulate", config.string(), "-o", (dir / "run").string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const pipeline::RenderSetup setup =
      pipeline::PrepareRender(pipeline::LoadSceneFiles(dir / "run" / "scene.yaml"));
  const render::Body* back = nullptr;
  int backs = 0;
  for (const render::Body& b : setup.model.bodies) {
    if (b.name == "seat-back-ahead") back = &b;
    if (b.name.rfind("seat-back", 0) == 0) ++backs;
  }
  ASSERT_NE(back, nullptr);
  EXPECT_EQ(backs, 2) << "this row's back and the one ahead, no copy of ours";
  EXPECT_EQ(back->segment, "seat_ahead_back");
  EXPECT_TRUE(setup.model.BodyPose(*back, 0, render::Frame::kSled)
                  .p.isApprox(Eigen::Vector3d(35 * kInch, 0, 0), 1e-9));
  const ChannelTable channels = ReadChannelsCsv(dir / "run" / "channels.csv");
  const Channel* rotation = channels.Find("seat_ahead_back_rotation");
  ASSERT_NE(rotation, nullptr);
  double folded = 0;
  for (const double t : {0.05, 0.12, 0.15, 0.2}) {
    const std::size_t k = static_cast<std::size_t>(std::lround(t / 1e-4));
    const Eigen::AngleAxisd turned(setup.model.BodyPose(*back, t, render::Frame::kSled).q);
    EXPECT_NEAR(turned.angle(), std::abs(rotation->values[k]), 1e-6) << t;
    folded = std::max(folded, std::abs(rotation->values[k]));
  }
  EXPECT_GT(folded, 5 * kDegToRad) << "struck from behind, the back folds forward";
  // A back without weight could not turn: refused, at its line.
  const fs::path massless = test::WriteFile(
      dir, "massless.yaml",
      Slurp(test::SourcePath("assets/runs/far25-562-test2.yaml")) +
          "ahead:\n  kind: seat\n  row_pitch_in: 35\n  breakover: { torque_in_lb: 3000 }\n");
  const Result refused =
      Cli({"simulate", massless.string(), "-o", (dir / "massless").string(), "--quiet"});
  EXPECT_EQ(refused.code, 1);
  EXPECT_THAT(refused.err, HasSubstr("ahead breakover needs weight_lb"));
  EXPECT_FALSE(fs::exists(dir / "massless" / "poses.csv"));
}

TEST(CliSimulate, IsoMmeFolderGivesTheSameCriteriaAsTheChannelFile) {
  const auto dir = test::ScratchDir("cli_simulate_iso");
  const fs::path config =
      test::WriteFile(dir, "short.yaml",
                      "pulse: far25-562-test2\nduration_ms: 120\nsettle_ms: 100\n"
                      "restraint: lap-shoulder\n");
  const Result r =
      Cli({"simulate", config.string(), "-o", (dir / "run").string(), "--quiet", "--iso-mme"});
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path mme = dir / "run" / "iso-mme" / "short.mme";
  EXPECT_THAT(r.out, HasSubstr("ISO-MME: " + mme.string()));
  const Result info = Cli({"info", mme.string()});
  ASSERT_EQ(info.code, 0) << info.err;
  // The default occupant is the GEBOD human: no ISO dummy type, fine locations 00.
  for (const char* line : {"11HEAD000000ACX0", "11CHST000000ACZ0", "11PELV000000ACR0",
                           "11LUSP000000FOZ0", "11LUSP000000FOX0", "11SEBE0000B6FO00",
                           "11SEBE0000B3FO00", "1201 ", "10000 Hz", "torso_strap"})
    EXPECT_THAT(info.out, HasSubstr(line));
  EXPECT_THAT(info.out, Not(HasSubstr("0000HA")));
  const Result iso = Cli({"criteria", (dir / "run" / "iso-mme").string(), "--json"});
  const Result csv = Cli({"criteria", (dir / "run" / "channels.csv").string(), "--json"});
  ASSERT_EQ(iso.code, 0) << iso.err;
  ASSERT_EQ(csv.code, 0) << csv.err;
  auto number = [](const std::string& json, const std::string& section, const std::string& key) {
    // The key inside the section's object (after `"section":`).
    const auto at = json.find("\"" + key + "\":", json.find("\"" + section + "\":") + 1);
    return std::stod(json.substr(at + key.size() + 3));
  };
  for (const auto& [section, key] :
       std::vector<std::pair<std::string, std::string>>{{"hic36", "hic"},
                                                        {"chest", "peak_g"},
                                                        {"lumbar", "compression_lb"},
                                                        {"straps", "tension_lb\":["},
                                                        {"dri", "dri"}}) {
    const std::string k = key.ends_with("[") ? key.substr(0, key.size() - 3) : key;
    const double a = key.ends_with("[") ? std::stod(iso.out.substr(iso.out.find(key) + key.size()))
                                        : number(iso.out, section, k);
    const double b = key.ends_with("[") ? std::stod(csv.out.substr(csv.out.find(key) + key.size()))
                                        : number(csv.out, section, k);
    EXPECT_NEAR(a, b, 2e-4 * std::abs(b) + 1e-6) << section << " " << k;
  }
}

// The Hybrid II dummy is coded as the FAA's Hybrid II 50th (HA), as FAR sled tests code it.
TEST(CliSimulate, IsoMmeCodesTheDummyAsTheFaaHybridII) {
  const auto dir = test::ScratchDir("cli_simulate_iso_dummy");
  const fs::path config =
      test::WriteFile(dir, "dummy.yaml",
                      "pulse: far25-562-test2\nduration_ms: 60\nsettle_ms: 100\n"
                      "restraint: lap-shoulder\noccupant: hybrid2-50th\n");
  const Result r =
      Cli({"simulate", config.string(), "-o", (dir / "run").string(), "--quiet", "--iso-mme"});
  ASSERT_EQ(r.code, 0) << r.err;
  const Result info = Cli({"info", (dir / "run" / "iso-mme" / "dummy.mme").string()});
  ASSERT_EQ(info.code, 0) << info.err;
  for (const char* line : {"11HEAD0000HAACX0", "11LUSP0000HAFOZ0", "FAA Hybrid II 50th"})
    EXPECT_THAT(info.out, HasSubstr(line));
}

TEST(CliSimulate, AHeavierHeadStrikesTheBulkheadWithLessDeceleration) {
  // A short run into a bulkhead (34 in: the nearest the seated feet clear is 33 in): the same
  // padding decelerates a heavier head less (for a spring alone the peak is v √(k / m)).
  const auto dir = test::ScratchDir("cli_simulate_head");
  auto run = [&](const std::string& name, double head_weight_lb) {
    const fs::path config =
        test::WriteFile(dir, name + ".yaml",
                        "pulse: far25-562-test2\nduration_ms: 160\nsettle_ms: 100\nrestraint: lap\n"
                        "ahead: { kind: bulkhead, row_pitch_in: 34 }\n"
                        "occupant:\n  segments:\n    head: { weight_lb: " +
                            std::to_string(head_weight_lb) + " }\n");
    const Result r = Cli({"simulate", config.string(), "-o", (dir / name).string(), "--quiet"});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_FALSE(fs::exists(dir / name / "iso-mme"));  // only with --iso-mme
    return Slurp(dir / name / "summary.json");
  };
  const std::string base = run("base", 9.29), heavy = run("heavy", 2 * 9.29);
  for (const std::string* s : {&base, &heavy})
    EXPECT_EQ(Text(*s, {"head_strike", "with"}), "bulkhead");
  EXPECT_LT(Number(heavy, {"peaks", "head_g"}), Number(base, {"peaks", "head_g"}));
  EXPECT_LT(Number(heavy, {"hic36", "hic"}), Number(base, {"hic36", "hic"}));
  EXPECT_GT(Number(base, {"hic36", "hic"}), 100);
}

TEST(CliSimulate, AStrikeAtTheRecordsEndKeepsTheFarHicInsideTheRecord) {
  // A run that ends 0.1 ms after the head reaches the bulkhead: the FAR HIC interval (strike to
  // at least 0.2 ms later) ran past the record and the command failed. The strike time comes
  // from a longer run of the same case, so the test does not depend on the model's timing.
  const auto dir = test::ScratchDir("cli_simulate_late_strike");
  auto run = [&](const std::string& name, double duration_ms) {
    const fs::path config = test::WriteFile(
        dir, name + ".yaml",
        "pulse: far25-562-test2\nduration_ms: " + std::to_string(duration_ms) +
            "\nsettle_ms: 100\nrestraint: lap\nahead: { kind: bulkhead, row_pitch_in: 34 }\n");
    const Result r = Cli({"simulate", config.string(), "-o", (dir / name).string(), "--quiet"});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_FALSE(fs::exists(dir / name / "iso-mme"));  // only with --iso-mme
    return Slurp(dir / name / "summary.json");
  };
  const std::string full = run("full", 170);
  ASSERT_EQ(Text(full, {"head_strike", "with"}), "bulkhead");
  const double strike = Number(full, {"head_strike", "t"});
  const std::string late = run("late", strike * 1000 + 0.1);
  EXPECT_EQ(Text(late, {"head_strike", "with"}), "bulkhead");
  EXPECT_THAT(late, HasSubstr("\"measure\": \"HIC\""));
}

TEST(CliSimulate, AnUnstableRunIsRefusedAndACoarseOneWarned) {
  const auto dir = test::ScratchDir("cli_simulate_unstable");
  // 1 ms steps on a 10^7 lb/in pan: the energy balance is off by hundreds of per cent.
  const fs::path bad = test::WriteFile(
      dir, "unstable.yaml",
      "pulse: far25-562-test2\nstep_ms: 1\nseat: { pan: { k1_lb_in: 10000000 } }\n");
  const Result r = Cli({"simulate", bad.string(), "-o", (dir / "run").string(), "--quiet"});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr(bad.string() + ": the simulation is numerically unstable"));
  EXPECT_THAT(r.err, HasSubstr("step_ms 1"));
  EXPECT_FALSE(fs::exists(dir / "run"));  // nothing written, not even the folder
  // 1 ms on the default laws: usable but coarse (2.5 %): written, with a warning.
  const fs::path coarse =
      test::WriteFile(dir, "coarse.yaml", "pulse: far25-562-test2\nstep_ms: 1\n");
  const Result w = Cli({"simulate", coarse.string(), "-o", (dir / "coarse").string(), "--quiet"});
  ASSERT_EQ(w.code, 0) << w.err;
  // The warning is a stderr line, and listed in summary.json.
  EXPECT_THAT(w.err, HasSubstr("warning: the energy balance closes only to"));
  EXPECT_THAT(w.out, Not(HasSubstr("warning")));
  const DocValue summary = ParseJson(Slurp(dir / "coarse" / "summary.json"), "summary.json");
  ASSERT_EQ(summary.Find("warnings")->Items().size(), 1u);
  EXPECT_THAT(summary.Find("warnings")->Items()[0].AsString(),
              StartsWith("the energy balance closes only to"));
}

TEST(CliSimulate, ConfigErrorsNameFileAndLine) {
  const auto dir = test::ScratchDir("cli_simulate_errors");
  const fs::path config =
      test::WriteFile(dir, "bad.yaml", "pulse: far25-562-test2\nrestrant: lap\n");
  const Result r = Cli({"simulate", config.string(), "-o", (dir / "run").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("bad.yaml:2: unknown key 'restrant'"));
  EXPECT_THAT(r.err, HasSubstr("did you mean 'restraint'?"));
  EXPECT_FALSE(fs::exists(dir / "run" / "poses.csv"));
  EXPECT_EQ(Cli({"simulate", config.string()}).code, 1);  // no -o
}

}  // namespace
}  // namespace crashreel::cli

namespace crashreel::cli {
namespace {

namespace fs = std::filesystem;
using test::Slurp;
using ::testing::StartsWith;

// A config and an asset folder with names full of JSON, YAML and CSV syntax: summary.json and
// scene.yaml stay valid, and read back with the matching readers give the names exactly.
TEST(CliSimulate, HostileNamesWriteValidFiles) {
  const auto dir = test::ScratchDir("cli_simulate_hostile");
  const std::string title = "run \"A\" #1: b\\c {x} \u00fc\n, 'q'";
  const fs::path config = test::WriteFile(dir, title + ".yaml",
                                          "pulse: far25-562-test2\nduration_ms: 5\nsettle_ms: 0\n");
  const fs::path assets = fs::absolute(dir / "assets \"q\" #x: y \\ \u00fc, [z]\nline");
  fs::create_directory_symlink(test::SourcePath("assets"), assets);
  fs::create_directories(dir / "run");
  const SimConfigFile file = ReadSimConfig(config);
  RunSummary summary;
  WriteRun(file.config, config.stem().string(), config.string(), dir / "run", assets, false,
           &summary);

  const DocValue json = ParseJson(Slurp(dir / "run" / "summary.json"), "summary.json");
  EXPECT_EQ(json.Find("title")->AsString(), title);
  const SceneSpec scene = LoadScene(dir / "run" / "scene.yaml");
  EXPECT_EQ(scene.occupant.file, assets / "occupants" / "50th-male" / "occupant.yaml");
  ASSERT_EQ(scene.objects.size(), 2u);
  EXPECT_EQ(scene.objects[0].geometry, assets / "seats" / "seat.obj");
  EXPECT_EQ(scene.poses.file, dir / "run" / "poses.csv");
  // The comment with the title (which has a line break) is still a comment.
  EXPECT_THAT(Slurp(dir / "run" / "scene.yaml"), StartsWith("# run \"A\""));
  EXPECT_EQ(ReadPoseCsv(dir / "run" / "poses.csv").order.size(), 12u);
  EXPECT_NE(ReadChannelsCsv(dir / "run" / "channels.csv").Find("head_ax"), nullptr);
}

}  // namespace
}  // namespace crashreel::cli
