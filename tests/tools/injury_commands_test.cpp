// The injury commands end to end through Run(): hic (text and the exact JSON shape), criteria,
// padding, and their error contract (exit 1, one message naming the file or flag).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "io/json.hpp"
#include "io/text.hpp"
#include "sim/kinematics/units.hpp"
#include "tests/hostile_strings.hpp"
#include "tests/test_support.hpp"
#include "tests/tools/cli_runner.hpp"
#include "tools/crashreel/cli.hpp"

namespace crashreel::cli {
namespace {

using ::testing::EndsWith;
using ::testing::HasSubstr;
using ::testing::StartsWith;

using test::Cli;
using test::Result;

class InjuryCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::ScratchDir(std::string("injury_") +
                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    // The published example on head_ax (sin(20 pi t), 0..0.05 s at 0.1 ms), zero head_ay/az,
    // and loads in mixed units.
    std::string csv = "time_s,head_ax_g,head_ay_mps2,head_az_g,lumbar_fz_N,torso_strap_lb\n";
    for (int k = 0; k <= 500; ++k) {
      const double t = k * 1e-4;
      char line[200];
      std::snprintf(line, sizeof line, "%.4f,%.12f,0,0,%.6f,%.6f\n", t, std::sin(20 * kPi * t),
                    -7000 * std::sin(20 * kPi * t), 1800 * std::sin(20 * kPi * t));
      csv += line;
    }
    channels_ = test::WriteFile(dir_, "channels.csv", csv).string();
  }
  std::string channels_;
  std::filesystem::path dir_;
};

TEST_F(InjuryCli, HicJsonHasExactlyTheFourKeys) {
  const Result r = Cli({"hic", channels_, "--column", "head_ax", "--window", "30", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  // The published example: 0.02048 on [0.010, 0.040]; one line.
  EXPECT_THAT(r.out, StartsWith("{\"hic\":0.02048"));
  EXPECT_THAT(r.out, EndsWith(",\"t1\":0.01,\"t2\":0.04,\"window_ms\":30}\n"));
  const DocValue json = ParseJson(r.out, "stdout");
  ASSERT_EQ(json.Members().size(), 4u);
  EXPECT_NEAR(json.Find("hic")->AsNumber(), 0.02048, 1e-6);
}

TEST_F(InjuryCli, HicDefaultsAndWindows) {
  // Default: the head resultant, 36 ms.
  Result r = Cli({"hic", channels_, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"window_ms\":36}"));
  // The resultant of head_ax with zero components is |head_ax|: the same as the column here.
  EXPECT_EQ(Cli({"hic", channels_, "--columns", "head_ax,head_ay,head_az", "--json"}).out, r.out);
  EXPECT_EQ(Cli({"hic", channels_, "--column", "head_ax_g", "--json"}).out, r.out);
  r = Cli({"hic", channels_, "--window", "none", "--json"});
  EXPECT_THAT(r.out, HasSubstr("\"window_ms\":null}"));
  // An interval alone means no window limit (the FAR head-contact HIC).
  r = Cli({"hic", channels_, "--from", "0.012", "--to", "38ms", "--json"});
  EXPECT_THAT(r.out, HasSubstr("\"t1\":0.012,\"t2\":0.038,\"window_ms\":null}"));
  r = Cli({"hic", channels_, "--window", "15"});
  EXPECT_THAT(r.out, HasSubstr("HIC15 "));
  EXPECT_THAT(r.out, HasSubstr("resultant of head_ax_g, head_ay_mps2, head_az_g, unfiltered"));
  r = Cli({"hic", channels_, "--cfc", "1000", "--iso6487"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("CFC 1000"));
}

TEST_F(InjuryCli, Criteria) {
  Result r = Cli({"criteria", channels_, "--no-filter"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("HIC36"));
  EXPECT_THAT(r.out, HasSubstr("3 ms clip, cumulative"));
  EXPECT_THAT(r.out, HasSubstr("3 ms clip, continuous"));
  // 7000 N = 1573.7 lb of compression: over 1500 lb; one strap at 1800 lb: over 1750 lb.
  EXPECT_THAT(r.out, HasSubstr("lumbar compression       1573.7 lb > 1500 lb  FAIL"));
  EXPECT_THAT(r.out, HasSubstr("upper-torso strap        1800.0 lb > 1750 lb  FAIL"));
  EXPECT_THAT(r.out, HasSubstr("overall                  FAIL"));
  r = Cli({"criteria", channels_, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const DocValue json = ParseJson(r.out, "stdout");
  EXPECT_EQ(json.Find("file")->AsString(), channels_);
  EXPECT_FALSE(json.Find("far")->Find("pass")->AsBool());
}

// The upper neck: a flexion moment of 150 lb·ft then an extension of 30 lb·ft (half sines,
// in in·lb as simulate writes them), checked against the seed report's 144 and 42 lb·ft.
TEST_F(InjuryCli, NeckMomentsAgainstTheSeedReportsTolerances) {
  std::string csv = "time_s,neck_upper_my_inlb,neck_upper_fz_N,neck_upper_fx_lb\n";
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * 1e-4;
    const double my = t < 0.05 ? 1800 * std::sin(20 * kPi * t) : 360 * std::sin(20 * kPi * t);
    char line[200];
    std::snprintf(line, sizeof line, "%.4f,%.9f,%.9f,%.9f\n", t, my, 500 * std::cos(20 * kPi * t),
                  -40 * std::sin(10 * kPi * t));
    csv += line;
  }
  const std::string file = test::WriteFile(dir_, "neck.csv", csv).string();
  Result r = Cli({"criteria", file, "--no-filter"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("flexion moment           150.0 lb·ft (203 N·m) at 0.02500 s; "
                               "> 144 lb·ft  FAIL"));
  EXPECT_THAT(r.out, HasSubstr("extension moment         30.0 lb·ft (41 N·m) at 0.07500 s; "
                               "<= 42 lb·ft  pass"));
  EXPECT_THAT(r.out, HasSubstr("tension                  112.4 lb at 0.00000 s"));  // 500 N
  EXPECT_THAT(r.out, HasSubstr("shear                    40.0 lb at 0.05000 s"));
  r = Cli({"criteria", file, "--no-filter", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const DocValue json = ParseJson(r.out, "stdout");
  const DocValue* neck = json.Find("neck");
  ASSERT_NE(neck, nullptr);
  EXPECT_NEAR(neck->Find("flexion")->Find("lb_ft")->AsNumber(), 150, 1e-6);
  EXPECT_FALSE(neck->Find("flexion")->Find("pass")->AsBool());
  EXPECT_NEAR(neck->Find("extension")->Find("lb_ft")->AsNumber(), 30, 1e-6);
  EXPECT_TRUE(neck->Find("extension")->Find("pass")->AsBool());
}

TEST_F(InjuryCli, PaddingTables) {
  Result r = Cli({"padding", "--speeds", "10:30:10ft/s", "--mass", "10lb"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("allowable padding stiffness for HIC 1000; head mass 10.00 lb"));
  EXPECT_THAT(r.out, HasSubstr("1000.0\n"));
  r = Cli({"padding", "--speed", "9.144m/s", "--stiffness", "500lb/in", "--csv"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, StartsWith("speed_ft/s,peak_g,duration_ms,crush_in,hic\n30.00,"));
  const auto pads = test::WriteFile(dir_, "pads.csv",
                                    "name,stiffness_N/mm,thickness_mm\nsoft,20,200\nhard,400,200\n"
                                    "thin,20,10\n");
  r = Cli({"padding", "--speed", "30ft/s", "--table", pads.string(), "--units", "si", "--csv"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\nsoft,20,200.000,9.14,"));
  EXPECT_THAT(r.out, HasSubstr(",pass\nhard,"));
  EXPECT_THAT(r.out, HasSubstr(",fail: HIC\nthin,"));
  EXPECT_THAT(r.out, HasSubstr(",fail: bottoms out\n"));
}

// --csv quotes what needs it ("fail: HIC, bottoms out" has a comma; pad names are the user's)
// and the CSV reader takes every field back.
TEST_F(InjuryCli, PaddingCsvReadsBack) {
  std::string table = "name,stiffness_N/mm,thickness_mm\n";
  std::vector<std::string> names;
  for (const std::string& s : test::HostileStrings()) {
    if (s.empty()) continue;
    names.push_back(s);
    table += CsvField(s) + ",400,10\n";  // fails on HIC and bottoms out: the comma verdict
  }
  const auto pads = test::WriteFile(dir_, "hostile.csv", table);
  const Result r = Cli({"padding", "--speed", "30ft/s", "--table", pads.string(), "--csv"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::vector<std::string>> rows;
  ForEachCsvRow(r.out, "stdout", [&](int, const std::vector<std::string_view>& fields) {
    rows.emplace_back(fields.begin(), fields.end());
  });
  ASSERT_EQ(rows.size(), names.size() + 1) << r.out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    ASSERT_EQ(rows[i + 1].size(), rows[0].size()) << r.out;
    EXPECT_EQ(rows[i + 1].front(), names[i]);
    EXPECT_EQ(rows[i + 1].back(), "fail: HIC, bottoms out");
  }
}

struct BadRun {
  const char* name;
  std::vector<std::string> args;  // "{channels}" and "{dir}" are replaced
  const char* message;
};

const BadRun kBadRuns[] = {
    {"hic_no_file", {"hic"}, "'hic' needs a channel file"},
    {"hic_missing_file", {"hic", "{dir}/none.csv"}, "none.csv: cannot open"},
    {"hic_unknown_column",
     {"hic", "{channels}", "--column", "head_xa"},
     "no channel 'head_xa'; --column must be one of"},
    {"hic_force_column",
     {"hic", "{channels}", "--column", "lumbar_fz"},
     "channel 'lumbar_fz_N' is not an acceleration; HIC needs one"},
    {"hic_both_columns",
     {"hic", "{channels}", "--column", "head_ax", "--columns", "head_ax,head_ay"},
     "give --column or --columns, not both"},
    {"hic_bad_window", {"hic", "{channels}", "--window", "wide"}, "--window needs 15, 36, none"},
    {"hic_bad_cfc", {"hic", "{channels}", "--cfc", "100"}, "--cfc must be one of 60, 180, 600"},
    {"hic_interval_outside",
     {"hic", "{channels}", "--from", "0.04", "--to", "0.09"},
     "is outside the record"},
    {"hic_to_before_from",
     {"hic", "{channels}", "--from", "0.04", "--to", "0.02"},
     "--to must be after --from"},
    {"hic_unknown_flag", {"hic", "{channels}", "--colum", "x"}, "did you mean '--column'?"},
    {"criteria_nothing",
     {"criteria", "{dir}/other.csv"},
     "other.csv: no channel allows a criterion"},
    {"criteria_bad_file", {"criteria", "{dir}/bad.csv"}, "bad.csv:3: head_ax_g is not a number"},
    {"padding_no_speed", {"padding"}, "'padding' needs --speed V"},
    {"padding_no_unit",
     {"padding", "--speed", "30"},
     "--speed needs a number greater than 0 with "
     "a unit (ft/s, m/s, km/h, mph)"},
    {"padding_bad_range", {"padding", "--speeds", "10-30ft/s"}, "--speeds needs FROM:TO:STEP"},
    {"padding_bad_table",
     {"padding", "--speed", "30ft/s", "--table", "{dir}/badpads.csv"},
     "badpads.csv:1: column 'stiffness_psi': unknown stiffness unit 'psi'"},
};

class InjuryCliBadRun : public InjuryCli, public ::testing::WithParamInterface<BadRun> {};

TEST_P(InjuryCliBadRun, ExitsOneWithAMessage) {
  test::WriteFile(dir_, "other.csv", "time_s,neck_my_Nm\n0,1\n0.001,2\n");
  test::WriteFile(dir_, "bad.csv", "time_s,head_ax_g\n0,1\n0.001,x\n");
  test::WriteFile(dir_, "badpads.csv", "stiffness_psi,thickness_in\n1,1\n");
  std::vector<std::string> args = GetParam().args;
  for (std::string& arg : args) {
    if (arg == "{channels}") arg = channels_;
    if (arg.starts_with("{dir}")) arg = dir_.string() + arg.substr(5);
  }
  const Result r = Cli(args);
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, StartsWith("crashreel: "));
  EXPECT_THAT(r.err, HasSubstr(GetParam().message));
  EXPECT_TRUE(r.out.empty()) << r.out;
}

INSTANTIATE_TEST_SUITE_P(Table, InjuryCliBadRun, ::testing::ValuesIn(kBadRuns),
                         [](const auto& row) { return std::string(row.param.name); });

TEST(InjuryCliUsage, HelpListsTheCommands) {
  const Result r = Cli({"--help"});
  EXPECT_THAT(r.out, HasSubstr("  hic FILE.csv"));
  EXPECT_THAT(r.out, HasSubstr("  criteria CHANNELS.csv"));
  EXPECT_THAT(r.out, HasSubstr("  padding --speed V"));
  EXPECT_THAT(Cli({"hoc"}).err, HasSubstr("did you mean 'hic'?"));
}

}  // namespace
}  // namespace crashreel::cli
