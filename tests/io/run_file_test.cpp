#include "io/run_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io/output_file.hpp"
#include "io/points_csv.hpp"
#include "io/text.hpp"
#include "sim/kinematics/error.hpp"
#include "tests/hostile_strings.hpp"
#include "tests/test_support.hpp"

namespace crashreel {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// A run with a bit of everything: two segments, a sled track, channels at two rates, points
// with a gap, events.
Run SampleRun() {
  Run run;
  run.poses.order = {"head", "lower_torso"};
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.001 * k;
    for (const std::string& s : run.poses.order) {
      run.poses.segments[s].times.push_back(t);
      run.poses.segments[s].poses.push_back(
          Pose::FromBryant({0.1 * k, s == "head" ? 0.0 : 0.05, -0.8}, {0, 0.1 * k, 0.02 * k}));
    }
  }
  SegmentTrack sled;
  for (int k = 0; k <= 10; ++k) {
    sled.times.push_back(0.001 * k);
    sled.poses.push_back(Pose::FromBryant({0.013 * k, 0, 0}, {0, 0, 0}));
  }
  run.sled = sled;
  const auto fast = TimeBase::Uniform(0, 1e-4, 101), slow = TimeBase::Uniform(0, 1e-3, 11);
  Channel head{"head_ax", "", "", Quantity::kAcceleration, "g", 0, "", fast, {}};
  Channel belt{"lap_belt", "", "", Quantity::kForce, "lb", 0, "", slow, {}};
  for (int k = 0; k < 101; ++k) head.values.push_back(9.80665 * std::sin(0.1 * k));
  for (int k = 0; k < 11; ++k) belt.values.push_back(100.0 * k);
  run.channels = {head, belt};
  PointTrack marker{"HEAD_F", "", slow, {}};
  for (int k = 0; k < 11; ++k) marker.positions.emplace_back(0.01 * k, 0.02, -0.9);
  marker.positions[4].setConstant(std::numeric_limits<double>::quiet_NaN());
  run.points = {marker};
  run.events = {{"head_strike", 0.118, 0.135, "seat_back", 12.8, Quantity::kVelocity},
                {"note", 0.05, {}, "", {}, Quantity::kDimensionless}};
  return run;
}

TEST(RunFile, RunFolderRoundTrip) {
  const fs::path dir = test::ScratchDir("run_folder_round_trip");
  const crashreel::Run run = SampleRun();
  {
    OutputSet files(dir);
    AddRunFiles(run, &files);
    files.Commit();
  }
  for (const char* f :
       {"poses.csv", "sled.csv", "channels.csv", "channels-2.csv", "points.csv", "events.csv"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const crashreel::Run back = ReadRunFile(dir);
  ASSERT_EQ(back.poses.order, run.poses.order);
  for (const std::string& s : run.poses.order)
    for (std::size_t k = 0; k < 11; ++k) {
      EXPECT_LT((back.poses.Find(s)->poses[k].p - run.poses.Find(s)->poses[k].p).norm(), 1e-7);
      EXPECT_LT(back.poses.Find(s)->poses[k].q.angularDistance(run.poses.Find(s)->poses[k].q),
                2e-6);
    }
  ASSERT_TRUE(back.sled);
  EXPECT_NEAR(back.sled->poses[10].p.x(), 0.13, 1e-7);
  ASSERT_EQ(back.channels.size(), 2u);
  EXPECT_EQ(back.channels[0].name, "head_ax");
  EXPECT_EQ(back.channels[0].times().size(), 101u);
  EXPECT_NEAR(back.channels[0].values[7], run.channels[0].values[7], 1e-5);
  EXPECT_EQ(back.channels[1].name, "lap_belt");
  EXPECT_EQ(back.channels[1].times().size(), 11u);
  EXPECT_NEAR(back.channels[1].values[3], 300, 1e-3);
  ASSERT_EQ(back.points.size(), 1u);
  EXPECT_FALSE(back.points[0].Valid(4));
  EXPECT_TRUE(back.points[0].Valid(5));
  EXPECT_LT((back.points[0].positions[5] - run.points[0].positions[5]).norm(), 1e-9);
  ASSERT_EQ(back.events.size(), 2u);
  EXPECT_EQ(back.events[0].detail, "seat_back");
  EXPECT_DOUBLE_EQ(*back.events[0].end, 0.135);
  EXPECT_DOUBLE_EQ(*back.events[0].value, 12.8);
  EXPECT_EQ(back.events[0].quantity, Quantity::kVelocity);
  EXPECT_FALSE(back.events[1].end);
  EXPECT_FALSE(back.events[1].value);
}

TEST(RunFile, HostileNamesRoundTrip) {
  for (const std::string& name : test::HostileStrings()) {
    if (name.empty()) continue;
    // Names are trimmed fields where not quoted; a name of blanks only is no name.
    if (Trim(name).empty()) continue;
    std::vector<Event> events = {{name, 0.1, 0.2, name, {}, Quantity::kDimensionless}};
    const std::vector<Event> back = ParseEventsCsv(FormatEventsCsv(events), "e.csv");
    ASSERT_EQ(back.size(), 1u) << name;
    EXPECT_EQ(back[0].name, name);
    EXPECT_EQ(back[0].detail, name);
    std::vector<PointTrack> points = {{name,
                                       "",
                                       TimeBase::Uniform(0, 1, 2),
                                       {Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6)}}};
    const std::vector<PointTrack> p = ParsePointsCsv(FormatPointsCsv(points), "p.csv");
    ASSERT_EQ(p.size(), 1u) << name;
    EXPECT_EQ(p[0].name, name);
  }
}

TEST(RunFile, FormatsFromExtensionAndContents) {
  const fs::path dir = test::ScratchDir("run_file_formats");
  const fs::path poses =
      test::WriteFile(dir, "p.csv", "# c\ntime_s,segment,x_m,y_m,z_m,phi1_deg,phi2_deg,phi3_deg\n");
  const fs::path channels = test::WriteFile(dir, "c.csv", "time_ms,head_ax_g\n0,1\n1,2\n");
  const fs::path points = test::WriteFile(dir, "m.csv", "point,time_s,x_mm,y_mm,z_mm\n");
  EXPECT_EQ(RunFormatOf(poses), "poses");
  EXPECT_EQ(RunFormatOf(channels), "channels");
  EXPECT_EQ(RunFormatOf(points), "points");
  EXPECT_EQ(RunFormatOf(dir), "run");
  const crashreel::Run c = ReadRunFile(channels);
  ASSERT_EQ(c.channels.size(), 1u);
  EXPECT_DOUBLE_EQ(c.channels[0].values[1], 2 * 9.80665);
  try {
    RunFormatOf(test::WriteFile(dir, "odd.csv", "a,b\n1,2\n"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("odd.csv: cannot tell what this CSV holds"));
  }
  try {
    RunFormatOf(test::WriteFile(dir, "x.bin", "??"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("x.bin: unknown kind of file '.bin'"));
  }
  try {
    RunFormatOf(channels, {"chanels", {}, "", "", {}, {}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'channels'"));
  }
  try {
    ReadRunFolder(test::ScratchDir("run_file_empty"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("not a run folder"));
  }
}

struct BadInput {
  const char* name;
  std::string text;
  const char* message;
};

const BadInput kBadPoints[] = {
    {"empty", "", "m.csv: empty file"},
    {"no_rows", "time_s,point,x_m,y_m,z_m\n", "m.csv: no point rows after the header"},
    {"missing_column", "time_s,point,x_m,y_m\n", "m.csv:1: missing column z"},
    {"unit", "time_s,point,x_furlong,y_m,z_m\n", "m.csv:1: column 'x_furlong': unknown unit"},
    {"no_unit", "time_s,point,x,y_m,z_m\n", "m.csv:1: column 'x': no unit"},
    {"unknown_column", "time_s,point,x_m,y_m,z_m,w_m\n", "m.csv:1: unknown column 'w_m'"},
    {"repeat", "time_s,point,x_m,y_m,z_m,x_mm\n", "m.csv:1: column 'x_mm' repeats column 'x_m'"},
    {"partial_gap", "time_s,point,x_m,y_m,z_m\n0,A,1,,\n",
     "m.csv:2: point 'A': give x, y and z, or leave all three empty"},
    {"not_number", "time_s,point,x_m,y_m,z_m\n0,A,1,2,three\n", "m.csv:2: z_m is not a number"},
    {"time_order", "time_s,point,x_m,y_m,z_m\n0.1,A,1,2,3\n0.1,A,1,2,3\n",
     "m.csv:3: times of point 'A' must increase"},
    {"fields", "time_s,point,x_m,y_m,z_m\n0,A,1,2\n", "m.csv:2: expected 5 fields, found 4"},
    {"no_name", "time_s,point,x_m,y_m,z_m\n0,,1,2,3\n", "m.csv:2: empty point name"},
};

class PointsCsvBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(PointsCsvBadInput, NamesFileLineAndProblem) {
  try {
    ParsePointsCsv(GetParam().text, "m.csv");
    FAIL() << "accepted bad input";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(GetParam().message));
  }
}

INSTANTIATE_TEST_SUITE_P(Table, PointsCsvBadInput, ::testing::ValuesIn(kBadPoints),
                         [](const auto& row) { return std::string(row.param.name); });

const BadInput kBadEvents[] = {
    {"empty", "", "e.csv: empty file"},
    {"header", "name,time\n", "e.csv:1: expected the header event,time_s,end_s,detail,value,unit"},
    {"fields", "event,time_s,end_s,detail,value,unit\nx,1\n", "e.csv:2: expected 6 fields"},
    {"time", "event,time_s,end_s,detail,value,unit\nx,soon,,,,\n",
     "e.csv:2: time_s is not a number: 'soon'"},
    {"end_before", "event,time_s,end_s,detail,value,unit\nx,0.2,0.1,,,\n",
     "e.csv:2: end_s is before time_s"},
    {"unit", "event,time_s,end_s,detail,value,unit\nx,0.2,,,3,parsecs\n",
     "e.csv:2: unknown unit 'parsecs'"},
};

class EventsCsvBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(EventsCsvBadInput, NamesFileLineAndProblem) {
  try {
    ParseEventsCsv(GetParam().text, "e.csv");
    FAIL() << "accepted bad input";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(GetParam().message));
  }
}

INSTANTIATE_TEST_SUITE_P(Table, EventsCsvBadInput, ::testing::ValuesIn(kBadEvents),
                         [](const auto& row) { return std::string(row.param.name); });

}  // namespace
}  // namespace crashreel
