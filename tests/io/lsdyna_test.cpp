// LS-DYNA readers: Fortran numbers, ASCII nodout/rbdout (hand-typed text in LS-DYNA's layout
// and round trips through the project's writers), LSDA and binout (round trips through the
// LSDA writer, every truncation of a small binout), the Run they make in stated units, and
// the bad-input tables.

#include "io/lsdyna.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "io/binout.hpp"
#include "io/lsda.hpp"
#include "io/lsdyna_ascii.hpp"
#include "io/run_file.hpp"
#include "sim/kinematics/error.hpp"
#include "tests/test_support.hpp"

namespace crashreel {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

TEST(FortranReal, FormsLsDynaWrites) {
  EXPECT_EQ(ParseFortranReal("1.5000E+00"), 1.5);
  EXPECT_EQ(ParseFortranReal(" -1.50000E+00"), -1.5);
  EXPECT_EQ(ParseFortranReal("1.234-03"), 1.234e-3);  // exponent without E
  EXPECT_EQ(ParseFortranReal("4.50-01"), 0.45);
  EXPECT_EQ(ParseFortranReal("1.0+100"), 1e100);
  EXPECT_EQ(ParseFortranReal("1.5D+01"), 15.0);
  EXPECT_EQ(ParseFortranReal("3"), 3.0);
  EXPECT_EQ(ParseFortranReal(".5"), 0.5);
  const std::optional<double> tiny = ParseFortranReal("-1.5000-345");  // below the doubles
  ASSERT_TRUE(tiny);
  EXPECT_EQ(*tiny, 0.0);
  EXPECT_TRUE(std::signbit(*tiny));
  for (const char* bad : {"", "abc", "1.5E", "12-3", "1.5E+", "1..5", "1.0+400", "--1.0", "1.0x"})
    EXPECT_FALSE(ParseFortranReal(bad)) << bad;
}

// Three nodes, two states, in the layout of LS-DYNA's nodout (fields of the third row touch).
constexpr const char* kNodout =
    " TEST MESH\n"
    "                         ls-dyna smp d R13.1.1            date 10/29/2026\n"
    "\n"
    "{BEGIN LEGEND}\n"
    " Entity #        Title\n"
    "        7     HEAD_CG\n"
    "{END LEGEND}\n"
    "\n"
    " n o d a l   p r i n t   o u t   f o r   t i m e  s t e p       1                  "
    "            ( at time 0.0000000E+00 )\n"
    "\n"
    " nodal point  x-disp     y-disp      z-disp      x-vel       y-vel       z-vel      "
    "x-accl      y-accl      z-accl      x-coor      y-coor      z-coor\n"
    "        6   0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  "
    "0.0000E+00  0.0000E+00  0.0000E+00 -1.5000E+00  0.0000E+00 -3.0000E+00\n"
    "        7   0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  "
    "0.0000E+00  0.0000E+00  0.0000E+00 -1.5000-345  2.5000E+01 -3.0000E+00\n"
    "        8  0.00000E+00 0.00000E+00 0.00000E+00 0.00000E+00 0.00000E+00 0.00000E+00 "
    "0.00000E+00 0.00000E+00 0.00000E+00-1.50000E+00 0.00000E+00-3.00000E+00\n"
    "\n"
    " n o d a l   p r i n t   o u t   f o r   t i m e  s t e p     101                  "
    "            ( at time 1.0000000E+00 )\n"
    "\n"
    " nodal point  x-disp     y-disp      z-disp      x-vel       y-vel       z-vel      "
    "x-accl      y-accl      z-accl      x-coor      y-coor      z-coor\n"
    "        6   1.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  "
    "0.0000E+00  0.0000E+00  0.0000E+00 -5.0000E-01  0.0000E+00 -3.0000E+00\n"
    "        7   0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  "
    "0.0000E+00  0.0000E+00  0.0000E+00  1.2340-03  2.5000E+01 -3.0000E+00\n"
    "        8  0.00000E+00 0.00000E+00 0.00000E+00 0.00000E+00 0.00000E+00 0.00000E+00 "
    "0.00000E+00 0.00000E+00 0.00000E+00-1.50000E+00 1.00000E+00-3.00000E+00\n"
    "\n"
    " n o d a l   p r i n t   o u t   f o r   t i m e  s t e p     101                  "
    "            ( at time 1.0000000E+00 )\n"
    "\n"
    " nodal point  x-rot      y-rot       z-rot       x-rot vel   y-rot vel   z-rot vel   "
    "x-rot acc   y-rot acc   z-rot acc\n"
    "        6   0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  "
    "0.0000E+00  0.0000E+00  0.0000E+00\n"
    "        7   0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  "
    "0.0000E+00  0.0000E+00  0.0000E+00\n"
    "        8   0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  "
    "0.0000E+00  0.0000E+00  0.0000E+00\n";

TEST(Nodout, ReadsLsDynaLayout) {
  EXPECT_EQ(LsDynaAsciiKind(kNodout), "nodout");
  const LsDynaHistory h = ParseNodout(kNodout, "nodout");
  EXPECT_EQ(h.title, "TEST MESH");
  EXPECT_EQ(h.version, "ls-dyna smp d R13.1.1");
  EXPECT_EQ(h.date, "10/29/2026");
  EXPECT_EQ(h.node_times, (std::vector<double>{0.0, 1.0}));
  ASSERT_EQ(h.nodes.size(), 3u);
  EXPECT_EQ(h.nodes[0].id, 6);
  EXPECT_EQ(h.nodes[1].legend, "HEAD_CG");
  EXPECT_EQ(h.nodes[2].legend, "");
  EXPECT_EQ(h.nodes[0].position[1], Eigen::Vector3d(-0.5, 0, -3));
  EXPECT_EQ(h.nodes[1].position[0], Eigen::Vector3d(0, 25, -3));  // -1.5000-345 is -0
  EXPECT_EQ(h.nodes[1].position[1], Eigen::Vector3d(1.234e-3, 25, -3));
  EXPECT_EQ(h.nodes[2].position[1], Eigen::Vector3d(-1.5, 1, -3));  // touching fields

  LsDynaUnits mm_ms = ParseLsDynaUnits("mm-ms-kg");
  const crashreel::Run run = LsDynaRun(h, mm_ms, "nodout");
  ASSERT_EQ(run.points.size(), 3u);
  EXPECT_EQ(run.point_frame, PointFrame::kGround);
  EXPECT_EQ(run.points[0].name, "6");
  EXPECT_EQ(run.points[1].name, "HEAD_CG");
  EXPECT_EQ(run.points[0].time->times, (std::vector<double>{0.0, 1e-3}));
  EXPECT_TRUE(run.points[0].positions[1].isApprox(Eigen::Vector3d(-0.5e-3, 0, -3e-3)));
}

LsDynaHistory Example(std::size_t states) {
  LsDynaHistory h;
  h.title = "crashreel example";
  h.version = "ls-dyna test";
  h.date = "12/17/2026";
  for (std::size_t k = 0; k < states; ++k) {
    h.node_times.push_back(0.5 * static_cast<double>(k));
    h.body_times.push_back(0.25 * static_cast<double>(k));
  }
  for (int i = 0; i < 5; ++i) {
    LsDynaNode n;
    n.id = 1000 + i * 7;
    if (i == 2) n.legend = "chest node";
    for (std::size_t k = 0; k < states; ++k) {
      const double t = static_cast<double>(k);
      n.position.emplace_back(100.0 * i + 3.25 * t, -2.5e-7 * t, i == 4 ? 1.5e-120 : 12.0 - t);
    }
    h.nodes.push_back(n);
  }
  for (int b = 0; b < 2; ++b) {
    LsDynaRigidBody r;
    r.id = 5 + b;
    r.nodal = b == 1;
    if (b == 0) r.legend = "HEAD";
    for (std::size_t k = 0; k < states; ++k) {
      const double angle = 0.3 * static_cast<double>(k) + b;
      const Eigen::Matrix3d rot =
          Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
      r.position.emplace_back(10.0 * b, 1.0 * static_cast<double>(k), -500.0);
      r.rows.push_back(rot.transpose());  // rows: the body axes in global components
    }
    h.bodies.push_back(r);
  }
  return h;
}

void ExpectNear(const LsDynaHistory& a, const LsDynaHistory& b, double rel, bool nodes,
                bool bodies) {
  if (nodes) {
    ASSERT_EQ(a.node_times.size(), b.node_times.size());
    for (std::size_t k = 0; k < a.node_times.size(); ++k)
      EXPECT_NEAR(a.node_times[k], b.node_times[k], rel * (1 + std::abs(b.node_times[k])));
    ASSERT_EQ(a.nodes.size(), b.nodes.size());
    for (std::size_t i = 0; i < a.nodes.size(); ++i) {
      EXPECT_EQ(a.nodes[i].id, b.nodes[i].id);
      EXPECT_EQ(a.nodes[i].legend, b.nodes[i].legend);
      for (std::size_t k = 0; k < a.node_times.size(); ++k)
        for (int c = 0; c < 3; ++c) {
          const double x = b.nodes[i].position[k][c];
          EXPECT_NEAR(a.nodes[i].position[k][c], x, rel * std::abs(x) + 1e-300)
              << "node " << i << " state " << k;
        }
    }
  }
  if (bodies) {
    ASSERT_EQ(a.body_times.size(), b.body_times.size());
    ASSERT_EQ(a.bodies.size(), b.bodies.size());
    for (std::size_t i = 0; i < a.bodies.size(); ++i) {
      EXPECT_EQ(a.bodies[i].id, b.bodies[i].id);
      EXPECT_EQ(a.bodies[i].legend, b.bodies[i].legend);
      for (std::size_t k = 0; k < a.body_times.size(); ++k) {
        EXPECT_TRUE(a.bodies[i].position[k].isApprox(b.bodies[i].position[k], rel));
        EXPECT_LT((a.bodies[i].rows[k] - b.bodies[i].rows[k]).norm(), 10 * rel);
      }
    }
  }
}

TEST(Nodout, RoundTripThroughWriter) {
  const LsDynaHistory h = Example(4);
  const std::string text = FormatNodout(h);
  EXPECT_THAT(text, HasSubstr("1.50000-120"));  // a three-digit exponent, no E
  EXPECT_THAT(text, HasSubstr("     1014     chest node\n"));
  const LsDynaHistory back = ParseNodout(text, "nodout");
  EXPECT_EQ(back.title, h.title);
  ExpectNear(back, h, 1e-5, true, false);
  // More digits, wider fields, read the same way.
  ExpectNear(ParseNodout(FormatNodout(h, 12), "nodout"), h, 1e-12, true, false);
}

TEST(Rbdout, RoundTripAndPoses) {
  const LsDynaHistory h = Example(5);
  const std::string text = FormatRbdout(h);
  EXPECT_EQ(LsDynaAsciiKind(text), "rbdout");
  const LsDynaHistory back = ParseRbdout(text, "rbdout");
  ExpectNear(back, h, 1e-5, false, true);
  EXPECT_TRUE(back.bodies[1].nodal);
  const crashreel::Run run = LsDynaRun(ParseRbdout(FormatRbdout(h, 12), "rbdout"),
                                       ParseLsDynaUnits("mm-s-tonne"), "rbdout");
  ASSERT_EQ(run.poses.order, (std::vector<std::string>{"HEAD", "rb6"}));
  const SegmentTrack& head = run.poses.segments.at("HEAD");
  ASSERT_EQ(head.times.size(), 5u);
  EXPECT_DOUBLE_EQ(head.times[4], 1.0);
  // The body's local axes (the rows) are the columns of its rotation, composed here
  // independently from the angle and axis the example was made with.
  const Eigen::Matrix3d expected =
      Eigen::AngleAxisd(0.3 * 3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_LT((head.poses[3].q.toRotationMatrix() - expected).norm(), 1e-9);
  EXPECT_TRUE(head.poses[3].p.isApprox(Eigen::Vector3d(0, 3e-3, -0.5)));
}

TEST(LsDynaUnitsTest, NamedAndRefused) {
  const LsDynaUnits u = ParseLsDynaUnits("mm-ms-kg");
  EXPECT_DOUBLE_EQ(u.metres, 1e-3);
  EXPECT_DOUBLE_EQ(u.seconds, 1e-3);
  EXPECT_DOUBLE_EQ(u.kilograms, 1);
  EXPECT_EQ(u.Name(), "mm-ms-kg");
  EXPECT_DOUBLE_EQ(ParseLsDynaUnits("mm-s-tonne").kilograms, 1000);
  EXPECT_DOUBLE_EQ(ParseLsDynaUnits("in-s-lbm").metres, 0.0254);
  EXPECT_DOUBLE_EQ(ParseLsDynaUnits("cm-us-gram").seconds, 1e-6);
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {"mm-ms", "units must be LENGTH-TIME-MASS"},
           {"ms-mm-kg", "the length unit must be one of m, mm, cm, in, ft, got 'ms'"},
           {"mm-ms-N", "the mass unit must be one of"},
           {"mm-g-kg", "the time unit must be one of"}}) {
    try {
      ParseLsDynaUnits(text);
      ADD_FAILURE() << text;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(message)) << text;
    }
  }
}

TEST(LsDynaRunTest, RepeatedTimesKeepTheFirst) {
  LsDynaHistory h = Example(3);
  h.node_times = {0, 1, 1};
  const crashreel::Run run = LsDynaRun(h, ParseLsDynaUnits("m-s-kg"), "x");
  EXPECT_EQ(run.points[0].time->times.size(), 2u);
  ASSERT_FALSE(run.warnings.empty());
  EXPECT_THAT(run.warnings[0], HasSubstr("1 node state(s) repeat the time before them"));
  h.node_times = {0, 2, 1};
  EXPECT_THROW(LsDynaRun(h, ParseLsDynaUnits("m-s-kg"), "x"), Error);
  h = Example(2);
  h.bodies[0].rows[1](0, 0) = 3;  // not a rotation
  try {
    LsDynaRun(h, ParseLsDynaUnits("m-s-kg"), "x");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("x: rigid body 5 at time 0.25"));
  }
}

struct BadText {
  const char* name;
  std::string text;
  const char* message;
};

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  if (at == std::string::npos) return s;
  return s.replace(at, from.size(), to);
}

std::string NodoutText() { return kNodout; }
std::string SecondRow() {
  return "        7   0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  "
         "0.0000E+00  0.0000E+00  0.0000E+00  1.2340-03  2.5000E+01 -3.0000E+00\n";
}

const std::vector<BadText>& BadNodout() {
  static const std::vector<BadText> rows = {
      {"no_state", " TITLE\n version\n", "n:1: no nodout state"},
      {"short_block",
       Replace(NodoutText(),
               "        8  0.00000E+00 0.00000E+00 0.00000E+00 0.00000E+00 0.00000E+00 "
               "0.00000E+00 0.00000E+00 0.00000E+00 0.00000E+00-1.50000E+00 1.00000E+00"
               "-3.00000E+00\n",
               ""),
       "n:21: time step 2 (line 16) lists 2 nodes; time step 1 (line 9) listed 3"},
      {"other_node",
       Replace(NodoutText(), SecondRow(), Replace(SecondRow(), "        7", "        9")),
       "n:20: time step 2 lists node 9 where time step 1 (line 9) listed node 7"},
      {"short_row",
       Replace(NodoutText(), "  2.5000E+01 -3.0000E+00\n        8  0.00000E+00",
               "\n        8  0.00000E+00"),
       "n:13: node 7's row (the column line, line 11, names 12) has 10 numbers; 12 expected"},
      {"text_in_row", Replace(NodoutText(), "-1.5000E+00", "-1.5000Q+00"),
       "n:12: node 6's row (the column line, line 11, names 12): '-1.5000Q+00' is not a number"},
      {"bad_time", Replace(NodoutText(), "at time 1.0000000E+00", "at time one"),
       "n:16: state header: 'one' after 'at time' is not a number"},
      {"backwards", Replace(NodoutText(), "at time 1.0000000E+00", "at time -1.0000000E+00"),
       "n:16: state time goes backwards"},
      {"no_columns",
       Replace(
           NodoutText(),
           " nodal point  x-disp     y-disp      z-disp      x-vel       y-vel       z-vel      "
           "x-accl      y-accl      z-accl      x-coor      y-coor      z-coor\n        6",
           "        6"),
       "n:11: a nodout state header must be followed by the column line"},
      {"bad_id", Replace(NodoutText(), "        8  0.00000E+00", "       8x  0.00000E+00"),
       "n:14: node id '8x' is not a whole number"},
      {"legend_open", Replace(NodoutText(), "{END LEGEND}", "{END}"),
       "n:4: {BEGIN LEGEND} without {END LEGEND}"},
      {"rotations_short",
       Replace(
           NodoutText(),
           "        8   0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  0.0000E+00  "
           "0.0000E+00  0.0000E+00  0.0000E+00\n",
           ""),
       "n:27: rotations of time step 2 (line 23) lists 2 nodes; time step 1 (line 9) listed 3"},
  };
  return rows;
}

class NodoutBadInput : public ::testing::TestWithParam<BadText> {};
TEST_P(NodoutBadInput, NamesFileLineAndProblem) {
  try {
    ParseNodout(GetParam().text, "n");
    FAIL() << "accepted bad input";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(GetParam().message));
  }
}
INSTANTIATE_TEST_SUITE_P(Table, NodoutBadInput, ::testing::ValuesIn(BadNodout()),
                         [](const auto& row) { return std::string(row.param.name); });

std::string RbdoutText() {
  LsDynaHistory h = Example(2);
  h.bodies.resize(1);
  return FormatRbdout(h);
}

const std::vector<BadText>& BadRbdout() {
  static const std::vector<BadText> rows = {
      {"no_state", " TITLE\n version\n", "r:1: no rbdout state"},
      {"no_coordinates", Replace(RbdoutText(), "   coordinates:", "   coordinate:"),
       "rigid body 5 has no coordinates:"},
      {"two_rows", Replace(RbdoutText(), "     row 3", "     wor 3"),
       "rigid body 5 has 2 direction rows; 3 expected"},
      {"rows_order", Replace(RbdoutText(), "     row 2", "     row 3"),
       "'row 3' out of order (row 2 expected)"},
      {"text", Replace(RbdoutText(), "-5.00000E+02", "-5.00000X+02"),
       "coordinates: '-5.00000X+02' is not a number"},
      {"other_body",
       Replace(Replace(RbdoutText(), " rigid body       5", " rigid body       9"),
               " rigid body       5", " rigid body       5"),
       "time step 2 lists rigid body 5 where time step 1 (line 10) listed rigid body 9"},
      {"body_first", "title\nversion\n rigid body 3\n",
       "r:3: rigid body before the first state header"},
  };
  return rows;
}

class RbdoutBadInput : public ::testing::TestWithParam<BadText> {};
TEST_P(RbdoutBadInput, NamesFileLineAndProblem) {
  try {
    ParseRbdout(GetParam().text, "r");
    FAIL() << "accepted bad input";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(GetParam().message));
  }
}
INSTANTIATE_TEST_SUITE_P(Table, RbdoutBadInput, ::testing::ValuesIn(BadRbdout()),
                         [](const auto& row) { return std::string(row.param.name); });

// ---- LSDA and binout ------------------------------------------------------------------------

class LsdaLayouts : public ::testing::TestWithParam<LsdaWriter::Layout> {};

TEST_P(LsdaLayouts, RoundTripOfEveryType) {
  LsdaWriter w(GetParam());
  w.Cd("/a/metadata");
  w.WriteText("title", "hello  ");
  w.WriteInts("ids", {1, -2, 300000}, LsdaType::kI4);
  w.WriteInts("big", {1, -(std::int64_t{1} << 40)}, LsdaType::kI8);
  w.WriteInts("small", {-5, 7}, LsdaType::kI2);
  w.WriteInts("u", {250}, LsdaType::kU1);
  w.Flush();
  w.Cd("../d000001");
  w.WriteReals("time", {0.125}, LsdaType::kR8);
  w.WriteReals("x", {1.5, -2.25e-3}, LsdaType::kR4);
  w.Flush();
  w.Cd("/a/d000002");
  w.WriteReals("time", {0.25}, LsdaType::kR8);
  w.Cd("/a/metadata");
  w.WriteText("title", "replaced");
  const LsdaFile f = LsdaFile::FromBytes(w.Bytes(), "t.binout");
  EXPECT_EQ(f.directories().size(), 3u);
  EXPECT_EQ(f.Text("/a/metadata", "title"), "replaced");  // the later entry wins
  EXPECT_EQ(f.Integers("/a/metadata", "ids"), (std::vector<std::int64_t>{1, -2, 300000}));
  EXPECT_EQ(f.Integers("/a/metadata", "big"),
            (std::vector<std::int64_t>{1, -(std::int64_t{1} << 40)}));
  EXPECT_EQ(f.Integers("/a/metadata", "small"), (std::vector<std::int64_t>{-5, 7}));
  EXPECT_EQ(f.Integers("/a/metadata", "u"), (std::vector<std::int64_t>{250}));
  EXPECT_EQ(f.Numbers("/a/d000001", "time"), (std::vector<double>{0.125}));
  EXPECT_EQ(f.Numbers("/a/d000001", "x"),
            (std::vector<double>{1.5, static_cast<double>(static_cast<float>(-2.25e-3))}));
  EXPECT_EQ(f.Numbers("/a/d000002", "time"), (std::vector<double>{0.25}));
  EXPECT_EQ(f.Find("/a/d000001", "y"), nullptr);
}

INSTANTIATE_TEST_SUITE_P(Layouts, LsdaLayouts,
                         ::testing::Values(LsdaWriter::Layout{8, 8, true},
                                           LsdaWriter::Layout{8, 8, false},
                                           LsdaWriter::Layout{4, 4, true},
                                           LsdaWriter::Layout{4, 8, false}));

TEST(Binout, RoundTripOfSplitPieces) {
  const LsDynaHistory h = Example(6);
  const fs::path dir = test::ScratchDir("binout_pieces");
  BinoutLayout layout;
  layout.pieces = 2;
  layout.double_coordinates = true;
  const std::vector<std::string> pieces = FormatBinout(h, layout);
  ASSERT_EQ(pieces.size(), 2u);
  test::WriteFile(dir, "binout0000", pieces[0]);
  test::WriteFile(dir, "binout0001", pieces[1]);
  EXPECT_EQ(BinoutPieces(dir / "binout0000").size(), 2u);
  EXPECT_TRUE(LooksLikeBinout(dir / "binout0001"));
  const LsDynaHistory back = ReadBinout(dir / "binout0000");
  EXPECT_EQ(back.title, h.title);
  // MPP pieces deal the nodes out: 1000, 1014, 1028 in one, 1007, 1021 in the other.
  ASSERT_EQ(back.nodes.size(), 5u);
  EXPECT_EQ(back.nodes[1].id, 1014);
  LsDynaHistory sorted = h;
  sorted.nodes = {h.nodes[0], h.nodes[2], h.nodes[4], h.nodes[1], h.nodes[3]};
  ExpectNear(back, sorted, 1e-15, true, false);
  ExpectNear(back, h, 1e-15, false, true);

  const BinoutContents c = ReadBinoutContents(dir / "binout0000");
  ASSERT_EQ(c.branches.size(), 2u);
  EXPECT_EQ(c.branches[0].name, "nodout");
  EXPECT_EQ(c.branches[0].ids, 5u);  // over both pieces
  EXPECT_EQ(c.branches[0].states, 6u);
  EXPECT_DOUBLE_EQ(c.branches[0].last, 2.5);
  EXPECT_EQ(c.branches[1].name, "rbdout");
  EXPECT_EQ(c.branches[1].legend, (std::vector<std::string>{"HEAD"}));

  RunFileOptions options;
  EXPECT_EQ(RunFormatOf(dir / "binout0000", options), "binout");
  try {
    ReadRunFile(dir / "binout0000", options);
    ADD_FAILURE() << "read without units";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("binout0000: an LS-DYNA file does not record its units"));
  }
  options.units = ParseLsDynaUnits("mm-ms-kg");
  const crashreel::Run run = ReadRunFile(dir / "binout0000", options);
  EXPECT_EQ(run.points.size(), 5u);
  EXPECT_EQ(run.poses.order.size(), 2u);
}

TEST(Binout, EveryTruncationIsAnErrorWithAByteOffset) {
  LsDynaHistory h = Example(2);
  h.nodes.resize(2);
  const std::string bytes = FormatBinout(h)[0];
  std::size_t refused = 0;
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    try {
      // Opening reads the symbol tables; the values are read from their records.
      const LsdaFile f = LsdaFile::FromBytes(bytes.substr(0, n), "cut");
      for (const auto& [dir, vars] : f.directories())
        for (const auto& [name, v] : vars)
          if (v.type != LsdaType::kI1) f.Numbers(dir, name);
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("cut: byte ")) << n;
      ++refused;
    }
  }
  EXPECT_EQ(refused, bytes.size());
  // Through the file reader too: a binout cut in its last state.
  const fs::path p =
      test::WriteFile(test::ScratchDir("binout_cut"), "binout", bytes.substr(0, bytes.size() - 30));
  try {
    ReadBinout(p);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("binout: byte "));
    EXPECT_THAT(e.what(), HasSubstr("truncated"));
  }
}

TEST(Binout, CorruptHeaderAndRecords) {
  const std::string good = FormatBinout(Example(2))[0];
  auto fails = [&](std::string bytes, const std::string& message) {
    try {
      LsdaFile::FromBytes(std::move(bytes), "b");
      ADD_FAILURE() << message;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(message));
    }
  };
  std::string s = good;
  s[1] = 3;
  fails(s, "b: byte 1: field size 3 in the header is not 1, 2, 4 or 8");
  s = good;
  s[6] = 1;
  fails(s, "b: byte 6: floating-point format 1 is not IEEE (0)");
  s = good;
  s[16] = 2;  // the first record's command
  fails(s, "b: byte 8: the first record is command 2, not the symbol table offset (7)");
  s = good;
  s[24] = 0x7f;  // the first table's offset (bytes 17-24) points far past the end
  fails(s, "b: byte 17: truncated: the symbol table it points to");
  fails(good.substr(0, 5), "b: byte 0: too short for an LSDA header");
  // A data record whose type disagrees with its table entry.
  LsdaWriter w;
  w.Cd("/x");
  w.WriteReals("v", {1.0}, LsdaType::kR8);
  std::string bytes = w.Bytes();
  const std::size_t data = bytes.find(std::string("\x0a\x01v", 3));
  ASSERT_NE(data, std::string::npos);
  bytes[data] = 9;
  const LsdaFile f = LsdaFile::FromBytes(bytes, "b");
  try {
    f.Numbers("/x", "v");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("b: byte " + std::to_string(data) +
                                    ": /x/v: type 9 in its data, 10 in the symbol table"));
  }
}

TEST(LsDynaRunFile, AsciiFilesByName) {
  const fs::path dir = test::ScratchDir("lsdyna_ascii_run");
  const LsDynaHistory h = Example(3);
  test::WriteFile(dir, "nodout", FormatNodout(h));
  test::WriteFile(dir, "rbdout", FormatRbdout(h));
  EXPECT_EQ(RunFormatOf(dir / "nodout"), "nodout");
  EXPECT_EQ(RunFormatOf(dir / "rbdout"), "rbdout");
  RunFileOptions o;
  o.units = ParseLsDynaUnits("m-s-kg");
  EXPECT_EQ(ReadRunFile(dir / "nodout", o).points.size(), 5u);
  EXPECT_EQ(ReadRunFile(dir / "rbdout", o).poses.order.size(), 2u);
}

}  // namespace
}  // namespace crashreel
