// `crashreel study`: the real program in child processes (it spawns itself for each variant):
// tables identical whatever -j, a refused combination recorded as that variant's failure,
// resume after an interrupt, --collect, the contact sheet's layout, bad input refused with
// nothing written, and the Slurm batch scripts of --dry-run.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "io/json.hpp"
#include "io/png.hpp"
#include "io/study.hpp"
#include "tests/test_support.hpp"
#include "tests/tools/cli_runner.hpp"
#include "tools/crashreel/simulate_command.hpp"

namespace crashreel {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// Four variants of a short bulkhead run (A zipped with the pulse's rise and duration); variant
// 2's rise is past its duration, which the config reader refuses (each value alone is fine): a
// failure of that variant only.
fs::path WriteStudy(const fs::path& dir, const std::string& extra = "") {
  test::WriteFile(dir, "base.yaml",
                  "pulse: { triangle: { peak_g: 16.9, rise_ms: 80, duration_ms: 160 } }\n"
                  "initial_speed_ft_s: 44\nduration_ms: 150\noccupant: hybrid2-50th\n"
                  "restraint: lap\nahead:\n  kind: bulkhead\n  row_pitch_in: 35\n"
                  "  contact: { law: exponential, A_lb: 720, B_per_in: 0.71, C0_lb_s_in: 1.0 }\n");
  return test::WriteFile(
      dir, "study.yaml",
      "base: base.yaml\ntitle: test study\ncombine: zip\nvary:\n"
      "  ahead.contact.A_lb: [540, 720, 900, 1080]\n"
      "  pulse.triangle.rise_ms: [80, 80, 120, 80]\n"
      "  pulse.triangle.duration_ms: [160, 160, 100, 160]\n"
      "results: [far.hic, hic36.hic, max_head_excursion_in, head_strike.max_deflection_in]\n"
      "plots:\n  - { x: ahead.contact.A_lb, y: [far.hic, head_strike.t] }\n"
      "  - { x: ahead.contact.A_lb, y: far.hic, right: head_strike.max_deflection_in }\n" +
          extra);
}

struct Outcome {
  int status = 0;
  std::string err;
};

// Runs build/crashreel with `args`; `signal_when` (if given) is polled and SIGTERM sent once it
// holds.
Outcome Crashreel(const std::vector<std::string>& args,
                  const std::function<bool()>& signal_when = nullptr) {
  const std::string program = std::string(CRASHREEL_BINARY_DIR) + "/crashreel";
  const fs::path err_file = test::ScratchDir("study_err") / "err.txt";
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!freopen(err_file.c_str(), "w", stderr)) ::_exit(126);
    if (!freopen("/dev/null", "w", stdout)) ::_exit(126);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  Outcome o;
  if (signal_when) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(300);
    while (std::chrono::steady_clock::now() < give_up) {
      if (::waitpid(pid, &o.status, WNOHANG) == pid) {
        o.err = test::Slurp(err_file);
        return o;
      }
      if (signal_when()) {
        ::kill(pid, SIGTERM);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  ::waitpid(pid, &o.status, 0);
  o.err = test::Slurp(err_file);
  return o;
}

int ExitCode(const Outcome& o) { return WIFEXITED(o.status) ? WEXITSTATUS(o.status) : -1; }

TEST(StudyCommand, TablesIdenticalWhateverJobsAndAFailureRecorded) {
  const fs::path dir = test::ScratchDir("study_jobs");
  const fs::path study = WriteStudy(dir);
  const Outcome one = Crashreel({"study", study.string(), "-o", (dir / "j1").string(), "-j", "1"});
  ASSERT_EQ(ExitCode(one), 0) << one.err;
  const Outcome two = Crashreel({"study", study.string(), "-o", (dir / "j2").string(), "-j", "2"});
  ASSERT_EQ(ExitCode(two), 0) << two.err;
  const std::string csv = test::Slurp(dir / "j1" / "study.csv");
  EXPECT_EQ(csv, test::Slurp(dir / "j2" / "study.csv"));
  EXPECT_EQ(test::Slurp(dir / "j1" / "study.json"), test::Slurp(dir / "j2" / "study.json"));
  // Header, four rows; variant 2 failed with the reader's message naming its config's line.
  EXPECT_THAT(csv, HasSubstr("variant,ahead.contact.A_lb,pulse.triangle.rise_ms,"
                             "pulse.triangle.duration_ms,far.hic,hic36.hic,max_head_excursion_in,"
                             "head_strike.max_deflection_in,head_strike.t,status,message\n"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  const DocValue json = ParseJson(test::Slurp(dir / "j1" / "study.json"), "study.json");
  const auto& rows = json.Find("variants")->Items();
  ASSERT_EQ(rows.size(), 4u);
  for (int k : {0, 1, 3}) {
    EXPECT_EQ(rows[k].Find("status")->AsString(), "ok");
    // Each row's figures are its run's summary.json.
    const DocValue summary =
        ParseJson(test::Slurp(dir / "j1" / "variants" / std::to_string(k) / "summary.json"), "s");
    EXPECT_EQ(rows[k].Find("results")->Find("hic36.hic")->AsNumber(),
              summary.Find("hic36")->Find("hic")->AsNumber());
    EXPECT_EQ(rows[k].Find("results")->Find("max_head_excursion_in")->AsNumber(),
              summary.Find("max_head_excursion_in")->AsNumber());
  }
  EXPECT_EQ(rows[2].Find("status")->AsString(), "failed");
  EXPECT_THAT(rows[2].Find("message")->AsString(), HasSubstr("variants/2/config.yaml:"));
  EXPECT_THAT(rows[2].Find("message")->AsString(),
              HasSubstr("triangle duration_ms must exceed rise_ms"));
  EXPECT_TRUE(rows[2].Find("results")->Find("far.hic")->IsNull());
  // A stiffer padding (A 540 -> 720 -> 1080 lb) is crushed less by the head.
  const auto crush = [&](int k) {
    return rows[k].Find("results")->Find("head_strike.max_deflection_in")->AsNumber();
  };
  EXPECT_GT(crush(0), crush(1));
  EXPECT_GT(crush(1), crush(3));
  EXPECT_GT(crush(3), 0.1);
  // The figures a study can name are the summary's: every number and boolean of a run's
  // summary.json (outside lists) is one, and each resolves on this run that struck the bulkhead
  // with a lap belt (no shoulder strap, no head-knee contact).
  const DocValue summary0 =
      ParseJson(test::Slurp(dir / "j1" / "variants" / "0" / "summary.json"), "summary.json");
  const std::vector<std::string>& figures = cli::SummaryFigures();
  std::function<void(const DocValue&, const std::string&)> walk = [&](const DocValue& v,
                                                                      const std::string& at) {
    if (v.type() == DocValue::Type::kObject) {
      for (const auto& [key, member] : v.Members()) walk(member, at.empty() ? key : at + "." + key);
    } else if (v.type() == DocValue::Type::kNumber || v.type() == DocValue::Type::kBool) {
      EXPECT_NE(std::find(figures.begin(), figures.end(), at), figures.end()) << at;
    }
  };
  walk(summary0, "");
  for (const std::string& f : figures)
    if (f.rfind("head_knee_contact.", 0) != 0 && f != "far.upper_torso_strap") {
      EXPECT_FALSE(cli::SummaryFigure(summary0, f).IsNull()) << f;
    }
  EXPECT_EQ(cli::SummaryFigure(summary0, "far.hic").AsNumber(),
            rows[0].Find("results")->Find("far.hic")->AsNumber());

  // The plot, as PNG and SVG.
  EXPECT_GT(fs::file_size(dir / "j1" / "plots" / "far.hic+head_strike.t-vs-ahead.contact.A_lb.png"),
            1000u);
  EXPECT_THAT(test::Slurp(dir / "j1" / "plots" / "far.hic+head_strike.t-vs-ahead.contact.A_lb.svg"),
              HasSubstr("<svg"));
  // The plot with a right axis: one plot of the two figures.
  EXPECT_THAT(test::Slurp(dir / "j1" / "plots" /
                          "far.hic+head_strike.max_deflection_in-vs-ahead.contact.A_lb.svg"),
              HasSubstr("<svg"));
  EXPECT_EQ(test::Slurp(dir / "j1" / "plots" /
                        "far.hic+head_strike.max_deflection_in-vs-ahead.contact.A_lb.svg"),
            test::Slurp(dir / "j2" / "plots" /
                        "far.hic+head_strike.max_deflection_in-vs-ahead.contact.A_lb.svg"));
  // No staging folder or log left.
  for (const auto& e : fs::directory_iterator(dir / "j1" / "variants"))
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();

  // --collect rewrites the same tables from the folders.
  fs::remove(dir / "j1" / "study.csv");
  const test::Result collect =
      test::Cli({"study", study.string(), "-o", (dir / "j1").string(), "--collect"});
  ASSERT_EQ(collect.code, 0) << collect.err;
  EXPECT_THAT(collect.out, HasSubstr("4 variants, 3 ok, 1 failed"));
  EXPECT_EQ(test::Slurp(dir / "j1" / "study.csv"), csv);
}

TEST(StudyCommand, ResumesAfterAnInterrupt) {
  const fs::path dir = test::ScratchDir("study_resume");
  const fs::path study = WriteStudy(dir);
  const Outcome whole = Crashreel({"study", study.string(), "-o", (dir / "whole").string()});
  ASSERT_EQ(ExitCode(whole), 0) << whole.err;
  // Interrupted once the first variant is in place.
  const fs::path out = dir / "cut";
  const Outcome cut = Crashreel({"study", study.string(), "-o", out.string(), "-j", "1"},
                                [&] { return fs::exists(out / "variants" / "0" / "status.json"); });
  ASSERT_TRUE(WIFEXITED(cut.status)) << cut.err;
  ASSERT_EQ(WEXITSTATUS(cut.status), 128 + SIGTERM) << cut.err;
  EXPECT_FALSE(fs::exists(out / "study.csv"));
  ASSERT_TRUE(fs::exists(out / "variants" / "0" / "summary.json"));
  const auto first_time = fs::last_write_time(out / "variants" / "0" / "summary.json");
  for (const auto& e : fs::directory_iterator(out / "variants"))
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
  const Outcome again = Crashreel({"study", study.string(), "-o", out.string(), "-j", "2"});
  ASSERT_EQ(ExitCode(again), 0) << again.err;
  EXPECT_THAT(again.err, HasSubstr("variants finished before"));
  EXPECT_EQ(fs::last_write_time(out / "variants" / "0" / "summary.json"), first_time);
  EXPECT_EQ(test::Slurp(out / "study.csv"), test::Slurp(dir / "whole" / "study.csv"));
  EXPECT_EQ(test::Slurp(out / "study.json"), test::Slurp(dir / "whole" / "study.json"));
}

TEST(StudyCommand, ContactSheetTilesEveryVariant) {
  const fs::path dir = test::ScratchDir("study_sheet");
  const fs::path study = WriteStudy(dir, "stills: { at: [head-strike, 0.05], size: [160, 90] }\n");
  const Outcome o = Crashreel({"study", study.string(), "-o", (dir / "out").string()});
  ASSERT_EQ(ExitCode(o), 0) << o.err;
  for (int k : {0, 1, 3}) {
    const Image still =
        ReadPng(dir / "out" / "variants" / std::to_string(k) / "stills" / "head-strike.png");
    EXPECT_EQ(still.width, 160);
    EXPECT_EQ(still.height, 90);
  }
  // 4 tiles in 2 columns: margin 8 + 2 x (160 + 8) wide; each tile 90 px of picture, 4 label
  // lines (the variant and its 3 parameters) of ceil(1.3 x 10) px, and the margin.
  const Image sheet = ReadPng(dir / "out" / "contact-sheet.png");
  EXPECT_EQ(sheet.width, 8 + 2 * (160 + 8));
  EXPECT_EQ(sheet.height, 8 + 2 * (90 + 4 * 13 + 8 + 8));
  // Variant 2 failed: its tile (second row, first column) is the grey box.
  const int y2 = 8 + (90 + 4 * 13 + 8 + 8);
  const std::uint8_t* grey = sheet.Pixel(8 + 80, y2 + 45);
  EXPECT_EQ(grey[0], 217);
  EXPECT_EQ(grey[1], 217);
  // Variant 0's tile is its still, scaled 1:1.
  const Image still0 = ReadPng(dir / "out" / "variants" / "0" / "stills" / "head-strike.png");
  int differing = 0;
  for (int y = 0; y < 90; ++y)
    for (int x = 0; x < 160; ++x)
      for (int c = 0; c < 3; ++c)
        differing += std::abs(sheet.Pixel(8 + x, 8 + y)[c] - still0.Pixel(x, y)[c]) > 2;
  EXPECT_LT(differing, 160 * 90 * 3 / 100);
}

TEST(StudyCommand, BadInputWritesNothing) {
  const fs::path dir = test::ScratchDir("study_bad");
  WriteStudy(dir);
  const fs::path bad =
      test::WriteFile(dir, "bad.yaml", "base: base.yaml\nvary:\n  ahead.contact.A_ib: [720]\n");
  const test::Result r = test::Cli({"study", bad.string(), "-o", (dir / "out").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("bad.yaml:3: unknown key path 'ahead.contact.A_ib' (did you mean "
                               "'ahead.contact.A_lb'?)"));
  EXPECT_FALSE(fs::exists(dir / "out"));
  const test::Result j =
      test::Cli({"study", (dir / "study.yaml").string(), "-o", (dir / "out").string(), "-j", "0"});
  EXPECT_EQ(j.code, 1);
  EXPECT_THAT(j.err, HasSubstr("-j needs a whole number from 1"));
  EXPECT_FALSE(fs::exists(dir / "out"));
  const test::Result dry = test::Cli(
      {"study", (dir / "study.yaml").string(), "-o", (dir / "out").string(), "--dry-run"});
  EXPECT_EQ(dry.code, 1);
  EXPECT_THAT(dry.err, HasSubstr("--dry-run goes with --slurm"));
}

TEST(StudyCommand, ShippedStudiesRead) {
  int studies = 0;
  for (const auto& e : fs::directory_iterator(test::SourcePath("assets/studies"))) {
    SCOPED_TRACE(e.path().string());
    const StudySpec spec = ReadStudy(e.path(), cli::SummaryFigures());
    EXPECT_GE(ExpandStudy(spec).size(), 5u);
    EXPECT_FALSE(spec.plots.empty());
    EXPECT_FALSE(spec.stills.empty());
    ++studies;
  }
  EXPECT_EQ(studies, 4);
}

TEST(StudyCommand, SlurmDryRunScripts) {
  const fs::path dir = test::ScratchDir("study_slurm");
  const fs::path study = WriteStudy(dir);
  const test::Result r =
      test::Cli({"study", study.string(), "-o", (dir / "out").string(), "--slurm", "--dry-run",
                 "--chunk", "3", "--max-running", "2", "--partition", "short", "--time", "00:10:00",
                 "--mem", "2G", "--sbatch", "--qos=normal"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string out_dir = fs::absolute(dir / "out").lexically_normal().string();
  // 4 variants, 3 per task: 2 tasks, at most 2 at once.
  EXPECT_THAT(r.out, HasSubstr("#SBATCH --array=0-1%2\n"));
  EXPECT_THAT(r.out, HasSubstr("#SBATCH --partition=short\n"));
  EXPECT_THAT(r.out, HasSubstr("#SBATCH --time=00:10:00\n"));
  EXPECT_THAT(r.out, HasSubstr("#SBATCH --mem=2G\n"));
  EXPECT_THAT(r.out, HasSubstr("#SBATCH --qos=normal\n"));
  EXPECT_THAT(r.out, HasSubstr("#SBATCH --output=" + out_dir + "/slurm/task-%a.log\n"));
  EXPECT_THAT(r.out,
              HasSubstr(" study '" + fs::absolute(study).lexically_normal().string() + "' -o '" +
                        out_dir + "' --task \"$SLURM_ARRAY_TASK_ID\" --chunk 3 --quiet\n"));
  EXPECT_THAT(r.out, HasSubstr("' -o '" + out_dir + "' --collect --quiet\n"));
  EXPECT_THAT(r.out, HasSubstr("--dependency=afterany:<array job id>"));
  EXPECT_FALSE(fs::exists(dir / "out"));  // a dry run writes nothing
  // The scripts are shell: the sbatch header first, then one exec line each.
  EXPECT_EQ(r.out.find("# "), 0u);
  EXPECT_THAT(r.out, HasSubstr("#!/bin/sh\n#SBATCH --job-name=crashreel-study\n"));
  EXPECT_THAT(r.out, HasSubstr("#!/bin/sh\n#SBATCH --job-name=crashreel-study-collect\n"));
  const test::Result bad = test::Cli({"study", study.string(), "-o", (dir / "out").string(),
                                      "--slurm", "--dry-run", "--sbatch", "qos=normal"});
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.err, HasSubstr("--sbatch takes one sbatch option (--name=value)"));
}

}  // namespace
}  // namespace crashreel
