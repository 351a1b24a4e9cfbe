// Simulation config reader: the shipped configs, the values they set, and the error contract
// (file:line, a nearest-key suggestion, impossible values refused).
#include "io/sim_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "io/text.hpp"
#include "sim/kinematics/error.hpp"
#include "tests/test_support.hpp"

namespace crashreel {
namespace {

using ::testing::HasSubstr;
using namespace dynamics;

TEST(SimConfig, ShippedConfigsRead) {
  const std::filesystem::path runs = std::filesystem::path(CRASHREEL_SOURCE_DIR) / "assets/runs";
  const SimConfigFile test2 = ReadSimConfig(runs / "far25-562-test2.yaml");
  EXPECT_EQ(test2.pulse_name, "far25-562-test2");
  EXPECT_NEAR(test2.config.sled.initial_speed, 44 * 12 * kInch, 1e-12);
  EXPECT_NEAR(test2.config.sled.pulse.Peak(), 16 * kStandardGravity, 1e-9);
  EXPECT_EQ(test2.config.restraint, Restraint::kLap);
  EXPECT_EQ(test2.config.front, FrontKind::kNone);
  const SimConfigFile test1 = ReadSimConfig(runs / "far23-562-test1.yaml");
  EXPECT_NEAR(test1.config.sled.pitch, 60 * 3.14159265358979323846 / 180, 1e-12);
  const SimConfigFile bulkhead = ReadSimConfig(runs / "bulkhead-head-strike.yaml");
  const SimulationConfig& b = bulkhead.config;
  EXPECT_EQ(b.front, FrontKind::kBulkhead);
  EXPECT_NEAR(b.row_pitch, 35 * kInch, 1e-12);
  EXPECT_NEAR(b.sled.pulse.Peak(), 16.9 * kStandardGravity, 1e-9);
  EXPECT_NEAR(b.sled.pulse.End(), 0.160, 1e-12);
  EXPECT_EQ(b.front_contact.law.kind, ForceLaw::Kind::kExponential);
  EXPECT_NEAR(b.front_contact.law.A, 720 * kPoundForce, 1e-9);
  EXPECT_NEAR(b.front_contact.law.B, 0.71 / kInch, 1e-9);
  EXPECT_NEAR(b.front_contact.damping.viscous, 1.0 * kPoundForce / kInch, 1e-9);
  // The FAR runs are the dummy's (the Part 572 dummy the regulations name).
  for (const SimConfigFile* f : {&test2, &test1, &bulkhead}) {
    EXPECT_EQ(f->config.occupant_name, "hybrid2-50th");
    EXPECT_EQ(f->config.occupant.size(), HybridIi50th().size());
    EXPECT_NEAR(f->config.occupant[1].mass, 36 * kPoundMass, 1e-12);
  }
}

TEST(SimConfig, TablePulseFromAChannelFile) {
  const auto dir = std::filesystem::temp_directory_path() / "crashreel_sim_config_table";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "pulse.csv");
    f << "time_ms,decel_g\n0,0\n50,10\n100,0\n";
    std::ofstream g(dir / "run.yaml");
    g << "pulse: { table: pulse.csv }\ninitial_speed_ft_s: 30\n";
    std::ofstream b(dir / "bad.yaml");
    b << "pulse:\n  table: missing.csv\ninitial_speed_ft_s: 30\n";
  }
  const SimConfigFile c = ReadSimConfig(dir / "run.yaml");
  EXPECT_EQ(c.pulse_name, "table");
  EXPECT_NEAR(c.config.sled.pulse.Peak(), 10 * kStandardGravity, 1e-9);
  EXPECT_NEAR(c.config.sled.pulse.DeltaV(), 0.5 * 0.1 * 10 * kStandardGravity, 1e-9);
  try {
    ReadSimConfig(dir / "bad.yaml");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing.csv"));
  }
}

TEST(SimConfig, SeatContactsWithDefaultsFromTheModel) {
  const SimulationConfig defaults;
  const SimConfigFile f = ParseSimConfig(
      "pulse: far25-562-test2\n"
      "seat:\n"
      "  pan: { k1_lb_in: 200, k3_lb_in3: 100, restitution: 0.5, c_lb_s_in: 0.3, friction: 0.5 }\n"
      "  back: { k1_lb_in: 80 }\n"
      "  floor: { law: exponential, A_lb: 500, B_per_in: 0.5, C0_lb_s_in: 2 }\n"
      "  knees: { restitution: 0.3 }\n",
      "run.yaml");
  const SimulationConfig& c = f.config;
  EXPECT_EQ(c.pan.law.kind, ForceLaw::Kind::kPolynomial);
  EXPECT_NEAR(c.pan.law.k1, 35025.367049, 1e-5);        // N/m
  EXPECT_NEAR(c.pan.law.k3, 27144713.75263, 1e-4);      // N/m³
  EXPECT_NEAR(c.pan.damping.hysteresis, 0.75, 1e-12);   // 1 − e²
  EXPECT_NEAR(c.pan.damping.viscous, 52.538051, 1e-5);  // N·s/m
  EXPECT_NEAR(c.pan.friction, 0.5, 1e-12);
  // Keys not given keep the defaults.
  EXPECT_NEAR(c.back.law.k1, 14010.146820, 1e-5);
  EXPECT_NEAR(c.back.law.k3, defaults.back.law.k3, 1e-6);
  EXPECT_NEAR(c.back.damping.hysteresis, defaults.back.damping.hysteresis, 1e-12);
  EXPECT_NEAR(c.back.friction, defaults.back.friction, 1e-12);
  EXPECT_EQ(c.floor.law.kind, ForceLaw::Kind::kExponential);
  EXPECT_NEAR(c.floor.law.A, 2224.110808, 1e-5);  // N
  EXPECT_NEAR(c.floor.law.B, 19.685039, 1e-5);    // 1/m
  EXPECT_NEAR(c.floor.damping.viscous, 350.253670, 1e-5);
  EXPECT_NEAR(c.knee_contact.damping.hysteresis, 0.91, 1e-12);
  EXPECT_NEAR(c.knee_contact.law.k1, defaults.knee_contact.law.k1, 1e-9);
}

TEST(SimConfig, RestraintScalarOrMap) {
  const SimConfigFile scalar =
      ParseSimConfig("pulse: far25-562-test2\nrestraint: lap-shoulder\nbelt_slack_in: 1\n", "a");
  EXPECT_EQ(scalar.config.restraint, Restraint::kLapShoulder);
  EXPECT_NEAR(scalar.config.belt_slack, 0.0254, 1e-12);

  const SimConfigFile f = ParseSimConfig(
      "pulse: far25-562-test2\n"
      "restraint:\n"
      "  type: lap-shoulder\n"
      "  slack_in: 1.5\n"
      "  lap: { anchor_in: [-2, -13], stiffness_lb_in: 1200, k3_lb_in3: 10 }\n"
      "  shoulder: { anchor_in: [-8, -40], stiffness_lb_in: 900 }\n"
      "  restitution: 0.6\n"
      "  c_lb_s_in: 0.5\n",
      "run.yaml");
  const SimulationConfig& c = f.config;
  EXPECT_EQ(c.restraint, Restraint::kLapShoulder);
  EXPECT_NEAR(c.belt_slack, 0.0381, 1e-12);
  EXPECT_NEAR(c.lap_anchor.x(), -0.0508, 1e-12);  // x forward, z down (m)
  EXPECT_NEAR(c.lap_anchor.y(), -0.3302, 1e-12);
  EXPECT_NEAR(c.lap_law.k1, 210152.202296, 1e-5);   // N/m
  EXPECT_NEAR(c.lap_law.k3, 2714471.375263, 1e-5);  // N/m³
  EXPECT_NEAR(c.shoulder_anchor.x(), -0.2032, 1e-12);
  EXPECT_NEAR(c.shoulder_anchor.y(), -1.016, 1e-12);
  EXPECT_NEAR(c.shoulder_law.k1, 157614.151722, 1e-5);
  EXPECT_NEAR(c.shoulder_law.k3, 0, 1e-12);
  EXPECT_NEAR(c.belt_damping.hysteresis, 0.64, 1e-12);
  EXPECT_NEAR(c.belt_damping.viscous, 87.563418, 1e-5);  // N·s/m

  const SimConfigFile none =
      ParseSimConfig("pulse: far25-562-test2\nrestraint: { type: none }\n", "b");
  EXPECT_EQ(none.config.restraint, Restraint::kNone);
}

TEST(SimConfig, OccupantSegmentsAndJoints) {
  const SimulationConfig defaults;
  const SimConfigFile f = ParseSimConfig(
      "pulse: far25-562-test2\n"
      "occupant:\n"
      "  segments:\n"
      "    right_thigh: { Iyy_lb_s2_in: 1.5 }\n"  // refines thighs whatever the order
      "    head: { weight_lb: 10, Iyy_lb_s2_in: 0.25 }\n"
      "    thighs: { weight_lb: 22 }\n"
      "  joints:\n"
      "    head: { linear_in_lb_deg: 5, quadratic_in_lb_deg2: 6, viscous_in_lb_s_deg: 0.2,\n"
      "            dissipation: 0.5 }\n"
      "    lower_legs: { range_deg: [-140, -10] }\n"
      "    right_lower_leg: { stop_deg: 50 }\n"
      "    upper_arms: { range_deg: [-60, 170], range_quadratic_in_lb_deg2: 50 }\n",
      "run.yaml");
  auto segment = [&](const SimulationConfig& c, const std::string& name) -> const SegmentData& {
    for (const SegmentData& s : c.occupant)
      if (s.name == name) return s;
    ADD_FAILURE() << name;
    return c.occupant.front();
  };
  const SimulationConfig& c = f.config;
  ASSERT_EQ(c.occupant.size(), 12u);
  const SegmentData& head = segment(c, "head");
  EXPECT_NEAR(head.mass, 4.5359237, 1e-12);              // kg
  EXPECT_NEAR(head.inertia(1, 1), 0.0282462073, 1e-10);  // kg·m²
  EXPECT_NEAR(head.inertia(0, 0), segment(defaults, "head").inertia(0, 0), 1e-15);
  EXPECT_NEAR(head.joint.linear, 32.367769, 1e-5);       // N·m/rad
  EXPECT_NEAR(head.joint.quadratic, 2225.443885, 1e-5);  // N·m/rad²
  EXPECT_NEAR(head.joint.viscous, 1.294711, 1e-5);       // N·m·s/rad
  EXPECT_NEAR(head.joint.dissipation, 0.5, 1e-12);
  EXPECT_NEAR(head.joint.stop, segment(defaults, "head").joint.stop, 1e-12);
  for (const char* side : {"right_", "left_"}) {
    const std::string s = side;
    EXPECT_NEAR(segment(c, s + "thigh").mass, 9.97903214, 1e-10) << s;
    EXPECT_NEAR(segment(c, s + "lower_leg").joint.limit_low, -2.443460953, 1e-9) << s;
    EXPECT_NEAR(segment(c, s + "lower_leg").joint.limit_high, -0.174532925, 1e-9) << s;
    EXPECT_NEAR(segment(c, s + "upper_arm").joint.limit_quadratic, 18545.365709, 1e-5) << s;
  }
  EXPECT_NEAR(segment(c, "right_thigh").inertia(1, 1), 0.1694772435, 1e-10);
  EXPECT_NEAR(segment(c, "left_thigh").inertia(1, 1), segment(defaults, "left_thigh").inertia(1, 1),
              1e-15);
  EXPECT_NEAR(segment(c, "right_lower_leg").joint.stop, 0.872664626, 1e-9);
  EXPECT_NEAR(segment(c, "left_lower_leg").joint.stop,
              segment(defaults, "left_lower_leg").joint.stop, 1e-12);
  EXPECT_NEAR(segment(c, "neck").mass, segment(defaults, "neck").mass, 1e-15);
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseSimConfig(text, "run.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SimConfig, ErrorsNameFileAndLine) {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"pulse: far25-562-test2\nduraton_ms: 100\n",
       "run.yaml:2: unknown key 'duraton_ms' in the simulation config (did you mean "
       "'duration_ms'?)"},
      {"pulse: far25-562-tset2\n", "run.yaml:1"},
      {"pulse: far25-562-test2\nrestraint: lap-shoulders\n", "did you mean 'lap-shoulder'?"},
      {"pulse: far25-562-test2\nstep_ms: 0\n", "run.yaml:2: step_ms must be from"},
      {"pulse: far25-562-test2\nduration_ms: -5\n", "run.yaml:2: duration_ms must be from"},
      {"pulse: { triangle: { peak_g: 16, rise_ms: 90 } }\ninitial_speed_ft_s: 44\n",
       "triangle needs duration_ms"},
      {"pulse: { triangle: { peak_g: 16, rise_ms: 90, duration_ms: 50 } }\n"
       "initial_speed_ft_s: 44\n",
       "duration_ms must exceed rise_ms"},
      {"pulse: { triangle: { peak_g: 16, rise_ms: 40, duration_ms: 80 } }\n",
       "initial_speed_ft_s is required"},
      // A fuzzer's find: a rise of 8.9e87 ms swallowed the plateau (rise + plateau == rise).
      {"pulse: { trapezoid: { peak_g: 16, rise_ms: 8888888888888888888888888888888888888888888888"
       "8888888888888888888888888888888888888888840, plateau_ms: 60, fall_ms: 40 } }\n"
       "initial_speed_ft_s: 44\n",
       "run.yaml:1: rise_ms must be at most 10000 (10 s), got 8888888888"},
      {"pulse: { trapezoid: { peak_g: 16, rise_ms: 8, plateau_ms: 0, fall_ms: 40 } }\n"
       "initial_speed_ft_s: 44\n",
       "run.yaml:1: plateau_ms must be greater than 0, got 0"},
      {"pulse: far25-562-test2\ninitial_speed_ft_s: 20\n", "below the pulse's delta-v"},
      {"pulse: far25-562-test2\nahead: { kind: wall }\n", "run.yaml:2: ahead kind must be one of"},
      {"pulse: far25-562-test2\nahead:\n  contact: { law: exponential, k1_lb_in: 5 }\n",
       "run.yaml:3: k1_lb_in does not apply to the exponential law"},
      {"pulse: far25-562-test2\nahead:\n  contact: { law: exponential, A_lb: 720 }\n",
       "needs A_lb and B_per_in"},
      {"pulse: far25-562-test2\nahead: { contact: { restitution: 1.5 } }\n",
       "restitution must be from 0 to 1"},
      {"pulse: far25-562-test2\npulse: far25-562-test1\n",
       "run.yaml:2: key 'pulse' repeats line 1"},
      {"restraint: lap\n", "needs a pulse"},
      // The seat ahead must clear the seated occupant's knees (they reach about 28 in).
      {"pulse: far25-562-test2\nahead:\n  kind: seat\n  row_pitch_in: 24\n",
       "run.yaml:4: the seat ahead at 24 in overlaps the seated occupant (right_thigh thigh 4.91 "
       "in, right_lower_leg shank 4.76 in"},
      {"pulse: far25-562-test2\nahead: { kind: bulkhead, row_pitch_in: 20 }\n",
       "run.yaml:2: the bulkhead at 20 in overlaps the seated occupant"},
      {"pulse: [1, 2\n", "run.yaml:2: YAML syntax error"},
      // YAML allows a list or map as a key (yaml-cpp threw its own exception: exit 2).
      {"pulse: far25-562-test2\n[a, b]: 1\n",
       "run.yaml:2: a key must be text, not a list, a map or nothing"},
      {"pulse: far25-562-test2\nseat: { ? { a: 1 } : 2 }\n", "run.yaml:2: a key must be text"},
  };
  for (const Case& c : cases) EXPECT_THAT(ErrorOf(c.text), HasSubstr(c.message)) << c.text;
}

struct ErrorCase {
  const char* text;
  const char* message;
};

// Misspelt keys, impossible values, friction between segments.
// Measured force-deflection tables (inches and pounds) for a contact and for a belt's webbing.
TEST(SimConfig, ForceDeflectionTables) {
  const SimConfigFile f = ParseSimConfig(
      "pulse: far25-562-test2\n"
      "restraint:\n"
      "  type: lap-shoulder\n"
      "  shoulder: { table_in_lb: [[0.5, 200], [1, 700]] }\n"
      "seat:\n"
      "  pan: { law: table, table_in_lb: [[1, 100], [2, 500]], restitution: 0.6 }\n",
      "run.yaml");
  const SimulationConfig& c = f.config;
  ASSERT_EQ(c.pan.law.kind, ForceLaw::Kind::kTable);
  ASSERT_EQ(c.pan.law.table_x.size(), 2u);
  EXPECT_NEAR(c.pan.law.table_x[1], 0.0508, 1e-12);                     // 2 in, m
  EXPECT_NEAR(c.pan.law.table_f[1], 2224.1108076, 1e-6);                // 500 lbf, N
  EXPECT_NEAR(c.pan.damping.hysteresis, 1 - 0.36, 1e-12);               // restitution 0.6
  EXPECT_NEAR(c.pan.friction, SimulationConfig().pan.friction, 1e-12);  // kept
  ASSERT_EQ(c.shoulder_law.kind, ForceLaw::Kind::kTable);
  EXPECT_NEAR(c.shoulder_law.Force(0.75 * kInch) / kPoundForce, 450, 1e-9);
  EXPECT_EQ(c.lap_law.kind, ForceLaw::Kind::kPolynomial);  // the default strap
}

TEST(SimConfig, SeatErrors) {
  const ErrorCase cases[] = {
      {"pulse: far25-562-test2\nseat:\n  pan: { k1_lb_in: 100 }\n  bak: { k1_lb_in: 50 }\n",
       "run.yaml:4: unknown key 'bak' in seat (did you mean 'back'?)"},
      {"pulse: far25-562-test2\nseat:\n  pan: { k1_lb_in: 100, restitutoin: 0.5 }\n",
       "run.yaml:3: unknown key 'restitutoin' in seat pan (did you mean 'restitution'?)"},
      {"pulse: far25-562-test2\nseat: { pan: { k1_lb_in: -100 } }\n",
       "run.yaml:2: k1_lb_in must be greater than 0, got -100"},
      {"pulse: far25-562-test2\nseat:\n  floor: { law: exponential, A_lb: 500 }\n",
       "run.yaml:3: the exponential law needs A_lb and B_per_in"},
      {"pulse: far25-562-test2\nseat:\n  knees: { friction: 0.2 }\n",
       "run.yaml:3: friction does not apply to seat knees"},
      {"pulse: far25-562-test2\nseat:\n  pan: { law: table }\n",
       "run.yaml:3: the table law needs table_in_lb ([[deflection_in, force_lb], ...])"},
      {"pulse: far25-562-test2\nseat:\n  pan: { law: table, table_in_lb: [[1, 9]], k1_lb_in: 5 }\n",
       "run.yaml:3: k1_lb_in does not apply to the table law"},
      {"pulse: far25-562-test2\nseat:\n  pan: { table_in_lb: [[1, 100]] }\n",
       "run.yaml:3: table_in_lb does not apply to the polynomial law"},
      {"pulse: far25-562-test2\nseat:\n  pan:\n    law: table\n    table_in_lb:\n"
       "      - [1, 100]\n      - [0.5, 200]\n",
       "run.yaml:7: seat pan table_in_lb: deflections must increase"},
      {"pulse: far25-562-test2\nseat:\n  pan:\n    law: table\n    table_in_lb:\n"
       "      - [1, 100]\n      - [2, 50]\n",
       "run.yaml:7: seat pan table_in_lb: forces must not fall"},
      {"pulse: far25-562-test2\nseat:\n  pan: { law: table, table_in_lb: [[0, 100]] }\n",
       "run.yaml:3: seat pan table_in_lb deflection must be from 0.001 to 100"},
      {"pulse: far25-562-test2\nseat:\n  pan: { law: table, table_in_lb: [] }\n",
       "run.yaml:3: seat pan table_in_lb must be a list of [deflection_in, force_lb] points"},
      {"pulse: far25-562-test2\nseat:\n  pan: { law: table, table_in_lb: [[1, 1e9]] }\n",
       "run.yaml:3: seat pan table_in_lb force must be from 0 to 1e+06"},
  };
  for (const ErrorCase& c : cases) EXPECT_THAT(ErrorOf(c.text), HasSubstr(c.message)) << c.text;
}

// Misspelt keys, bad anchors and stiffness, the slack given twice, belt settings the type does
// not have.
TEST(SimConfig, RestraintErrors) {
  const ErrorCase cases[] = {
      {"pulse: far25-562-test2\nrestraint:\n  type: lap\n  lap: { anchr_in: [0, -12] }\n",
       "run.yaml:4: unknown key 'anchr_in' in restraint lap (did you mean 'anchor_in'?)"},
      {"pulse: far25-562-test2\nrestraint:\n  type: lap\n  lap: { anchor_in: [1, 2, 3] }\n",
       "run.yaml:4: restraint lap anchor_in must be a list of two numbers [x, z]"},
      {"pulse: far25-562-test2\nrestraint:\n  type: lap\n  lap: { anchor_in: -12 }\n",
       "run.yaml:4: restraint lap anchor_in must be a list of two numbers"},
      {"pulse: far25-562-test2\nrestraint:\n  type: lap\n  lap:\n    anchor_in: [-1, 150]\n",
       "run.yaml:5: restraint lap anchor_in z must be from -100 to 100, got 150"},
      {"pulse: far25-562-test2\nrestraint:\n  type: lap\n  lap: { anchor_in: [x, -12] }\n",
       "run.yaml:4: restraint lap anchor_in is not a number: 'x'"},
      {"pulse: far25-562-test2\nrestraint:\n  type: lap\n"
       "  lap: { stiffness_lb_in: 900, table_in_lb: [[1, 900]] }\n",
       "run.yaml:4: restraint lap takes table_in_lb or stiffness_lb_in and k3_lb_in3, not both"},
      {"pulse: far25-562-test2\nrestraint:\n  type: lap\n  lap: { table_in_lb: [[1, 900], [1, "
       "950]] }\n",
       "run.yaml:4: restraint lap table_in_lb: deflections must increase"},
      {"pulse: far25-562-test2\nrestraint:\n  type: lap\n  lap: { stiffness_lb_in: -5 }\n",
       "run.yaml:4: restraint lap stiffness_lb_in must be greater than 0, got -5"},
      {"pulse: far25-562-test2\nbelt_slack_in: 1\nrestraint: { type: lap, slack_in: 2 }\n",
       "run.yaml:3: the belt slack is given twice (belt_slack_in on line 2, restraint slack_in on "
       "line 3); give one"},
      {"pulse: far25-562-test2\nrestraint:\n  type: lap\n  slack_in: 2\nbelt_slack_in: 1\n",
       "run.yaml:5: the belt slack is given twice"},
      {"pulse: far25-562-test2\nrestraint:\n  type: lap\n  shoulder: { stiffness_lb_in: 800 }\n",
       "run.yaml:4: restraint shoulder needs type lap-shoulder (the type is lap)"},
      {"pulse: far25-562-test2\nrestraint:\n  type: none\n  lap: { stiffness_lb_in: 800 }\n",
       "run.yaml:4: restraint lap does not apply to type none"},
      {"pulse: far25-562-test2\nrestraint:\n  slack_in: 1\n", "run.yaml:3: restraint needs a type"},
      {"pulse: far25-562-test2\nrestraint: { type: lap-sholder }\n",
       "run.yaml:2: restraint type must be one of none, lap, lap-shoulder, got 'lap-sholder' (did "
       "you mean 'lap-shoulder'?)"},
  };
  for (const ErrorCase& c : cases) EXPECT_THAT(ErrorOf(c.text), HasSubstr(c.message)) << c.text;
}

// Unknown segment names, impossible values, joint ranges.
TEST(SimConfig, OccupantErrors) {
  const ErrorCase cases[] = {
      {"pulse: far25-562-test2\noccupant:\n  segments:\n    right_thig: { weight_lb: 20 }\n",
       "run.yaml:4: unknown key 'right_thig' in occupant segments (did you mean 'right_thigh'?)"},
      {"pulse: far25-562-test2\noccupant:\n  joints:\n    thigh: { stop_deg: 60 }\n",
       "run.yaml:4: unknown key 'thigh' in occupant joints (did you mean 'thighs'?)"},
      {"pulse: far25-562-test2\noccupant:\n  joints:\n    lower_torso: { stop_deg: 60 }\n",
       "run.yaml:4: lower_torso has no joint"},
      {"pulse: far25-562-test2\noccupant:\n  segments:\n    head: { weight_lb: 0 }\n",
       "run.yaml:4: occupant segment head weight_lb must be greater than 0, got 0"},
      {"pulse: far25-562-test2\noccupant:\n  joints:\n    neck: { dissipation: 1.5 }\n",
       "run.yaml:4: occupant joint neck dissipation must be from 0 to 1, got 1.5"},
      {"pulse: far25-562-test2\noccupant:\n  joints:\n    head: { range_deg: [20, -10] }\n",
       "run.yaml:4: occupant joint head range_deg low must be below high, got [20, -10]"},
      {"pulse: far25-562-test2\noccupant:\n  joints:\n    head: { range_deg: [10, 10] }\n",
       "run.yaml:4: occupant joint head range_deg low must be below high"},
      {"pulse: far25-562-test2\noccupant:\n  joints:\n    lower_legs: { range_deg: [-50, 0] }\n",
       "run.yaml:4: occupant joint lower_legs range_deg must contain the seated posture's angle "
       "of right_lower_leg (-81.5 deg)"},
      {"pulse: far25-562-test2\noccupant:\n  joints:\n    upper_arms:\n"
       "      range_deg: [-60, 170]\n",
       "run.yaml:5: occupant joint upper_arms range_deg needs range_quadratic_in_lb_deg2"},
  };
  for (const ErrorCase& c : cases) EXPECT_THAT(ErrorOf(c.text), HasSubstr(c.message)) << c.text;
}

// `posture:` a pose CSV (the shipped seated posture reads back as the default), or a map that
// changes the root and some pitches; the file's positions must follow the joint chain.
TEST(SimConfig, PostureFromAFileOrChanged) {
  constexpr double kDeg = 3.14159265358979323846 / 180;
  const std::string seated = test::SourcePath("assets/postures/seated.csv").string();
  const Posture defaults = DefaultSeatedPosture();
  const SimulationConfig c =
      ParseSimConfig("pulse: far25-562-test2\nposture: " + seated + "\n", "run.yaml").config;
  EXPECT_NEAR((c.posture.root - defaults.root).norm(), 0, 1e-6);  // 4 decimals of an inch
  for (const auto& [segment, pitch] : defaults.pitch)
    EXPECT_NEAR(c.posture.pitch.at(segment), pitch, 1e-6) << segment;
  const SimulationConfig m = ParseSimConfig(
                                 "pulse: far25-562-test2\nposture:\n  root_in: [4, -21]\n"
                                 "  pitch_deg: { right_lower_leg: -5, left_lower_leg: -5 }\n",
                                 "run.yaml")
                                 .config;
  EXPECT_NEAR(m.posture.root.x(), 4 * kInch, 1e-12);
  EXPECT_NEAR(m.posture.root.y(), -21 * kInch, 1e-12);
  EXPECT_NEAR(m.posture.pitch.at("left_lower_leg"), -5 * kDeg, 1e-12);
  EXPECT_NEAR(m.posture.pitch.at("head"), defaults.pitch.at("head"), 1e-12);
  // Tucking the feet back lets a bulkhead at 30 in clear them.
  EXPECT_THAT(ErrorOf("pulse: far25-562-test2\nahead: { kind: bulkhead, row_pitch_in: 30 }\n"),
              HasSubstr("right_lower_leg foot"));
  EXPECT_NO_THROW(
      ParseSimConfig("pulse: far25-562-test2\nahead: { kind: bulkhead, row_pitch_in: 30 }\n"
                     "posture: { pitch_deg: { right_lower_leg: 0, left_lower_leg: 0 } }\n",
                     "run.yaml"));
}

TEST(SimConfig, PostureErrors) {
  const auto dir = test::ScratchDir("sim_config_posture");
  const std::string seated = ReadTextFile(test::SourcePath("assets/postures/seated.csv").string());
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = seated;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  const auto moved = test::WriteFile(dir, "moved.csv", replaced("head,3.1307", "head,3.5307"));
  const auto rolled = test::WriteFile(
      dir, "rolled.csv",
      replaced("head,3.1307,0.0000,-44.2374,0.0000", "head,3.1307,0.0000,-44.2374,5.0000"));
  std::string no_head;  // the posture without its head rows (it holds two samples)
  for (std::size_t at = 0, next = 0; at < seated.size(); at = next) {
    const std::size_t end = seated.find('\n', at);
    next = end == std::string::npos ? seated.size() : end + 1;
    const std::string line = seated.substr(at, next - at);
    if (line.find(",head,") == std::string::npos) no_head += line;
  }
  const auto headless = test::WriteFile(dir, "headless.csv", no_head);
  auto with = [](const std::filesystem::path& f) {
    return "pulse: far25-562-test2\nposture: " + f.string() + "\n";
  };
  EXPECT_THAT(ErrorOf(with(moved)),
              HasSubstr(moved.string() +
                        ":5: head at (3.531, 0.000, -44.237) in is 0.400 in from where the joints "
                        "put it"));
  EXPECT_THAT(ErrorOf(with(rolled)),
              HasSubstr(rolled.string() + ":5: head has roll or yaw: the planar model takes a "
                                          "pitch (phi2) only"));
  EXPECT_THAT(ErrorOf(with(headless)),
              HasSubstr(headless.string() + ": the posture has no pose for segment head"));
  EXPECT_THAT(ErrorOf("pulse: far25-562-test2\nposture:\n  pitch_deg: { right_lower_lag: 5 }\n"),
              HasSubstr("run.yaml:3: unknown key 'right_lower_lag' in posture pitch_deg (did you "
                        "mean 'right_lower_leg'?)"));
  EXPECT_THAT(ErrorOf("pulse: far25-562-test2\nposture: { root_in: [4] }\n"),
              HasSubstr("run.yaml:2: posture root_in"));
  EXPECT_THAT(ErrorOf("pulse: far25-562-test2\nposture: { tilt: 3 }\n"),
              HasSubstr("run.yaml:2: unknown key 'tilt' in posture"));
}

}  // namespace
}  // namespace crashreel
