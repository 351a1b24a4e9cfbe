// `crashreel plot`: time histories of runs for reports.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "io/png.hpp"
#include "io/run_file.hpp"
#include "pipeline/plots.hpp"
#include "tests/test_support.hpp"
#include "tests/tools/cli_runner.hpp"

namespace crashreel {
namespace {

using test::Cli;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

// An 80 g half-sine over 10..20 ms on x, and y at 3/4 of it: resultant 100 g at the peak.
fs::path WriteHeadPulse(const fs::path& dir, const std::string& name, double scale) {
  std::string csv = "time_s,head_ax_g,head_ay_g,lap_belt_lb\n";
  for (int k = 0; k <= 400; ++k) {
    const double t = k * 1e-4;
    const double a =
        t > 0.01 && t < 0.02 ? scale * 80 * std::sin(std::acos(-1.0) * (t - 0.01) / 0.01) : 0;
    char row[160];
    std::snprintf(row, sizeof row, "%.4f,%.9g,%.9g,%.9g\n", t, a, 0.75 * a, 10.0 * k);
    csv += row;
  }
  return test::WriteFile(dir, name, csv);
}

TEST(CliPlot, WritesPngSvgAndPdf) {
  const fs::path dir = test::ScratchDir("cli_plot");
  const fs::path a = WriteHeadPulse(dir, "a.csv", 1), b = WriteHeadPulse(dir, "b.csv", 0.8);
  for (const char* ext : {".png", ".svg", ".pdf"}) {
    const fs::path out = dir / (std::string("head") + ext);
    const test::Result r =
        Cli({"plot", a.string(), b.string(), "--label", "test,model", "--channels", "head_ar",
             "--channels", "lap_belt", "-o", out.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_THAT(r.out, HasSubstr("2 plots of 2 runs"));
    ASSERT_TRUE(fs::exists(out));
    EXPECT_GT(fs::file_size(out), 1000u);
  }
  const Image png = ReadPng(dir / "head.png");
  EXPECT_EQ(png.width, 1200);
  EXPECT_EQ(png.height, 960);
}

TEST(CliPlot, ResultantAndHicWindowFromTheComponents) {
  const fs::path dir = test::ScratchDir("cli_plot_resultant");
  const crashreel::Run run = ReadRunFile(WriteHeadPulse(dir, "a.csv", 1));
  pipeline::ChannelPlotSpec spec;
  spec.channels = {"head_ar"};
  const render::Plot p = pipeline::BuildChannelPlot(spec, {{&run, "a"}});
  ASSERT_EQ(p.series.size(), 1u);
  double peak = 0;
  for (double v : p.series[0].y) peak = std::max(peak, v);
  EXPECT_NEAR(peak, 100, 1e-6);  // sqrt(80^2 + 60^2), in g
  EXPECT_EQ(p.y_label, "acceleration (g)");
  // The shaded window is the HIC36 window of the resultant: centred on the pulse, 6.7 ms wide
  // (the half-sine's 0.670 of its duration, on the 0.1 ms grid).
  ASSERT_EQ(p.bands.size(), 1u);
  EXPECT_NEAR((p.bands[0].t0 + p.bands[0].t1) / 2, 0.015, 1e-4);
  EXPECT_NEAR(p.bands[0].t1 - p.bands[0].t0, 0.0067, 2e-4);
  // One run: the note says the window; the band is not labelled as well.
  EXPECT_EQ(p.bands[0].label, "");
  ASSERT_EQ(p.notes.size(), 1u);
  EXPECT_THAT(p.notes[0], HasSubstr("HIC36 "));
  // SI units on request.
  const render::Plot si = pipeline::BuildChannelPlot(spec, {{&run, "a"}}, {true});
  EXPECT_EQ(si.y_label, "acceleration (mps2)");
}

TEST(CliPlot, BadRequestsSayWhatIsWrongAndWriteNothing) {
  const fs::path dir = test::ScratchDir("cli_plot_errors");
  const fs::path a = WriteHeadPulse(dir, "a.csv", 1);
  const fs::path out = dir / "x.svg";
  struct Row {
    std::vector<std::string> args;
    const char* message;
  };
  const Row rows[] = {
      {{"plot", a.string(), "--channels", "head_arr", "-o", out.string()},
       "a.csv has no channel 'head_arr' (did you mean 'head_ar'?)"},
      {{"plot", a.string(), "--channels", "head_ax,lap_belt", "-o", out.string()},
       "lap_belt is a force, the plot's first channel an acceleration"},
      {{"plot", a.string(), "--channels", "head_ax", "-o", (dir / "x.gif").string()},
       "-o extension must be one of .png, .svg, .pdf, got '.gif'"},
      {{"plot", a.string(), "-o", out.string()}, "plot needs --channels"},
      {{"plot", a.string(), "--channels", "head_ax", "--cfc", "100", "-o", out.string()},
       "--cfc must be one of 60, 180, 600, 1000, none"},
      {{"plot", a.string(), "--channels", "head_ax", "--label", "a,b", "-o", out.string()},
       "--label gives 2 labels for 1 runs"},
      {{"plot", (dir / "none.csv").string(), "--channels", "head_ax", "-o", out.string()},
       "none.csv: cannot open"},
  };
  for (const Row& row : rows) {
    const test::Result r = Cli(row.args);
    EXPECT_EQ(r.code, 1) << row.message;
    EXPECT_THAT(r.err, HasSubstr(row.message));
    EXPECT_FALSE(fs::exists(out));
  }
}

}  // namespace
}  // namespace crashreel
