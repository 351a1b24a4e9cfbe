#include "io/scene.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"
#include "tests/test_support.hpp"

namespace crashreel {
namespace {

using ::testing::HasSubstr;

constexpr const char* kOccupant =
    "units: in\n"
    "segments:\n"
    "  head: { geometry: box.obj, color: \"#ff8000\", position: [1, 0, 0], bryant_deg: [0, 90, 0] "
    "}\n"
    "  neck: { geometry: box.obj }\n";

class SceneFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::ScratchDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    test::WriteFile(dir_, "box.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    test::WriteFile(dir_, "poses.csv", "time_s,segment,x_m,y_m,z_m,phi1_deg,phi2_deg,phi3_deg\n");
    test::WriteFile(dir_, "occupant.yaml", kOccupant);
  }
  std::filesystem::path Scene(const std::string& text) {
    return test::WriteFile(dir_, "scene.yaml", text);
  }
  SceneSpec Load(const std::string& text) { return LoadScene(Scene(text)); }
  std::string ErrorOf(const std::string& text) {
    try {
      LoadScene(Scene(text));
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  }
  std::filesystem::path dir_;
};

TEST_F(SceneFiles, ReadsEveryKey) {
  const SceneSpec s = LoadScene(
      Scene("poses: poses.csv\n"
            "sled: poses.csv\n"
            "occupant: occupant.yaml\n"
            "units: mm\n"
            "objects:\n"
            "  - { name: seat, geometry: box.obj, attach: sled, position: [100, 0, 0], color: "
            "\"#102030\" }\n"
            "  - { geometry: box.obj, attach: ground, units: in, position: [1, 2, 3], bryant_deg: "
            "[0, 0, 90] }\n"
            "view: { mode: hidden-line, ref: ground, grid: false, background: \"#000000\" }\n"
            "camera:\n"
            "  preset: top\n"
            "  projection: perspective\n"
            "  zoom: 2\n"
            "  azimuth_deg: 30\n"
            "  elevation_deg: -10\n"
            "  pan: [0.1, -0.2]\n"
            "  eye: [0, -1000, 0]\n"
            "  target: [0, 0, 0]\n"
            "  up: [0, 0, -1]\n"
            "  fov_deg: 40\n"
            "  ortho_height: 500\n"
            "output: { size: [640, 360], fps: 25, slowdown: 10, crf: 20, preset: medium }\n"
            "overlay: { time: false, title: Test 2 }\n"));
  EXPECT_EQ(s.poses.file, dir_ / "poses.csv");
  ASSERT_TRUE(s.sled);
  EXPECT_DOUBLE_EQ(s.metres_per_unit, 0.001);
  ASSERT_EQ(s.occupant.segments.size(), 2u);
  const SegmentSpec& head = s.occupant.segments[0];
  EXPECT_EQ(head.name, "head");
  EXPECT_EQ(head.geometry, dir_ / "box.obj");
  EXPECT_DOUBLE_EQ(head.metres_per_unit, 0.0254);
  EXPECT_TRUE(head.offset.p.isApprox(Eigen::Vector3d(0.0254, 0, 0)));
  EXPECT_TRUE(head.offset.q.toRotationMatrix().isApprox(BryantToMatrix({0, kPi / 2, 0}), 1e-12));
  EXPECT_TRUE(head.color.isApprox(Eigen::Vector3f(1.0f, 128 / 255.0f, 0.0f)));
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].name, "seat");
  EXPECT_TRUE(s.objects[0].placement.p.isApprox(Eigen::Vector3d(0.1, 0, 0)));
  EXPECT_EQ(s.objects[1].name, "box");
  EXPECT_EQ(s.objects[1].attach, Attach::kGround);
  EXPECT_TRUE(s.objects[1].placement.p.isApprox(Eigen::Vector3d(0.0254, 0.0508, 0.0762)));
  EXPECT_EQ(s.view.mode, ViewMode::kHiddenLine);
  EXPECT_EQ(s.view.ref, RefFrame::kGround);
  EXPECT_FALSE(s.view.grid);
  EXPECT_EQ(s.view.background, Eigen::Vector3f::Zero());
  EXPECT_EQ(s.camera.preset, "top");
  EXPECT_TRUE(s.camera.perspective);
  EXPECT_TRUE(s.camera.eye->isApprox(Eigen::Vector3d(0, -1, 0)));
  EXPECT_DOUBLE_EQ(*s.camera.ortho_height, 0.5);
  EXPECT_EQ(s.camera.pan, Eigen::Vector2d(0.1, -0.2));
  EXPECT_EQ(s.output.width, 640);
  EXPECT_EQ(s.output.fps, 25);
  EXPECT_EQ(s.output.slowdown, 10);
  EXPECT_EQ(s.output.preset, "medium");
  EXPECT_FALSE(s.overlay.time);
  EXPECT_EQ(s.overlay.title, "Test 2");
}

TEST_F(SceneFiles, DefaultsForAMinimalScene) {
  const SceneSpec s = LoadScene(Scene("poses: poses.csv\noccupant: occupant.yaml\n"));
  EXPECT_FALSE(s.sled);
  EXPECT_EQ(s.view.mode, ViewMode::kShaded);
  EXPECT_EQ(s.output.width, 1280);
  EXPECT_EQ(s.output.fps, 30);
  EXPECT_EQ(s.camera.preset, "side");
  EXPECT_FALSE(s.camera.Explicit());
}

struct BadScene {
  const char* name;
  const char* text;
  const char* message;
};

const BadScene kBadScenes[] = {
    {"misspelt_top_key", "poses: poses.csv\noccupant: occupant.yaml\ncamra: { zoom: 2 }\n",
     "scene.yaml:3: unknown key 'camra' in the scene (did you mean 'camera'?)"},
    {"misspelt_nested_key", "poses: poses.csv\noccupant: occupant.yaml\ncamera:\n  azimuth: 20\n",
     "scene.yaml:4: unknown key 'azimuth' in camera (did you mean 'azimuth_deg'?)"},
    {"unknown_far_key", "poses: poses.csv\noccupant: occupant.yaml\nview: { colour_scheme: 2 }\n",
     "scene.yaml:3: unknown key 'colour_scheme' in view (known keys: mode, ref, grid, background)"},
    {"repeated_key",
     "poses: poses.csv\noccupant: occupant.yaml\nview: { mode: shaded }\nview: { grid: false }\n",
     "scene.yaml:4: key 'view' repeats line 3"},
    {"key_not_increasing",
     "poses: poses.csv\noccupant: occupant.yaml\ncamera:\n  keys:\n    - { t: 0.1 }\n    - { t: "
     "0.1, zoom: 2 }\n",
     "scene.yaml:6: camera keys must have increasing t: 0.1 does not follow line 5"},
    {"key_without_t",
     "poses: poses.csv\noccupant: occupant.yaml\ncamera:\n  keys:\n    - { zoom: 2 }\n",
     "scene.yaml:5: camera key without t"},
    {"key_bad_percent",
     "poses: poses.csv\noccupant: occupant.yaml\ncamera:\n  keys:\n    - { t: 120% }\n",
     "scene.yaml:5: t must be seconds or a percentage of the run from 0% to 100%, got '120%'"},
    {"key_mixed_kinds",
     "poses: poses.csv\noccupant: occupant.yaml\ncamera:\n  keys:\n    - { t: 0, preset: side }\n"
     "    - { t: 1, eye: [0, -1, 0], target: [0, 0, 0] }\n",
     "scene.yaml:6: camera keys mix explicit eye/target with presets and dials"},
    {"key_misspelt",
     "poses: poses.csv\noccupant: occupant.yaml\ncamera:\n  keys:\n    - { t: 0, zom: 2 }\n",
     "scene.yaml:5: unknown key 'zom' in camera.keys entry (did you mean 'zoom'?)"},
    {"bad_fit", "poses: poses.csv\noccupant: occupant.yaml\ncamera: { fit: everything }\n",
     "camera.fit must be one of animation, initial, got 'everything'"},
    {"bad_bounds", "poses: poses.csv\noccupant: occupant.yaml\ncamera: { bounds: [1, 2] }\n",
     "camera.bounds must be [[x, y, z], [x, y, z]]"},
    {"bad_seat2", "poses: poses.csv\noccupant: occupant.yaml\nseat2: { pitch: 35 }\n",
     "scene.yaml:3: unknown key 'pitch' in seat2 (did you mean 'row_pitch'?)"},
    {"bad_grid", "poses: poses.csv\noccupant: occupant.yaml\nview: { grid: { spacing: -1 } }\n",
     "view.grid.spacing must be greater than 0"},
    {"yaml_syntax", "poses: poses.csv\noccupant: [occupant.yaml\n",
     "scene.yaml:3: YAML syntax error"},
    {"empty", "", "scene.yaml: empty file"},
    {"not_a_map", "- a\n- b\n", "scene.yaml:1: expected a map of keys at the top level"},
    {"missing_poses", "occupant: occupant.yaml\n", "scene.yaml:1: missing key 'poses'"},
    {"missing_file", "poses: nothere.csv\noccupant: occupant.yaml\n",
     "scene.yaml:1: poses: file '"},
    {"bad_mode", "poses: poses.csv\noccupant: occupant.yaml\nview: { mode: wirefame }\n",
     "scene.yaml:3: view.mode must be one of shaded, wireframe, hidden-line, got 'wirefame' (did "
     "you mean 'wireframe'?)"},
    {"bad_ref", "poses: poses.csv\noccupant: occupant.yaml\nview:\n  ref: car\n",
     "scene.yaml:4: view.ref must be one of sled, ground, got 'car'"},
    {"bad_color", "poses: poses.csv\noccupant: occupant.yaml\nview: { background: white }\n",
     "scene.yaml:3: view.background must be a colour \"#rrggbb\""},
    {"bad_units", "poses: poses.csv\noccupant: occupant.yaml\nunits: inch\n",
     "scene.yaml:3: units: unknown length unit 'inch' (use m, mm, cm, in, ft)"},
    {"text_number", "poses: poses.csv\noccupant: occupant.yaml\ncamera:\n  zoom: big\n",
     "scene.yaml:4: camera.zoom is not a number: 'big'"},
    {"nan_number", "poses: poses.csv\noccupant: occupant.yaml\ncamera:\n  zoom: .nan\n",
     "scene.yaml:4: camera.zoom is not a number: '.nan'"},
    {"negative_zoom", "poses: poses.csv\noccupant: occupant.yaml\ncamera:\n  zoom: -1\n",
     "scene.yaml:4: camera.zoom must be greater than 0"},
    {"bad_size", "poses: poses.csv\noccupant: occupant.yaml\noutput:\n  size: [640]\n",
     "scene.yaml:4: output.size must be [width, height]"},
    {"fractional_fps", "poses: poses.csv\noccupant: occupant.yaml\noutput:\n  fps: 29.97\n",
     "scene.yaml:4: output.fps must be a whole number from 1 to 240, got 29.97"},
    {"bad_preset", "poses: poses.csv\noccupant: occupant.yaml\ncamera: { preset: sied }\n",
     "camera.preset must be one of side, right, front, rear, top, iso, got 'sied' (did you mean "
     "'side'?)"},
    {"eye_without_target", "poses: poses.csv\noccupant: occupant.yaml\ncamera:\n  eye: [0, 1, 0]\n",
     "scene.yaml:4: camera.eye needs camera.target"},
    {"short_vector", "poses: poses.csv\noccupant: occupant.yaml\ncamera:\n  eye: [0, 1]\n",
     "scene.yaml:4: camera.eye must be a list of three numbers"},
    {"object_no_geometry",
     "poses: poses.csv\noccupant: occupant.yaml\nobjects:\n  - { name: seat }\n",
     "scene.yaml:4: objects entry at line 4 has no geometry"},
    {"object_bad_attach",
     "poses: poses.csv\noccupant: occupant.yaml\nobjects:\n  - { geometry: box.obj, attach: seat "
     "}\n",
     "scene.yaml:4: attach must be one of sled, ground, got 'seat'"},
    {"object_attach_and_segment",
     "poses: poses.csv\noccupant: occupant.yaml\nobjects:\n  - { geometry: box.obj, segment: "
     "seat_pan, attach: sled }\n",
     "scene.yaml:4: objects entry at line 4: attach and segment exclude each other"},
    {"object_misspelt",
     "poses: poses.csv\noccupant: occupant.yaml\nobjects:\n  - geometry: box.obj\n    postion: [0, "
     "0, 0]\n",
     "scene.yaml:5: unknown key 'postion' in objects entry at line 4 (did you mean 'position'?)"},
    {"poses_map_without_file", "poses: { format: c3d }\noccupant: occupant.yaml\n",
     "scene.yaml:1: poses needs file:"},
    {"poses_map_misspelt", "poses: { file: poses.csv, fromat: poses }\n",
     "scene.yaml:1: unknown key 'fromat' in poses (did you mean 'format'?)"},
    {"points_misspelt", "poses: poses.csv\npoints: { colour: \"#ff0000\" }\n",
     "scene.yaml:2: unknown key 'colour' in points (did you mean 'color'?)"},
    {"points_names_empty", "poses: poses.csv\npoints: { names: [] }\n",
     "scene.yaml:2: points.names must be all or a list of point names"},
    {"points_bad_size", "poses: poses.csv\npoints: { size: 0 }\n",
     "scene.yaml:2: points.size must be greater than 0"},
    {"points_bad_frame", "poses: poses.csv\npoints: { frame: lab }\n",
     "scene.yaml:2: points.frame must be one of sled, ground, got 'lab'"},
    {"traces_not_a_list", "poses: poses.csv\ntraces: { segment: head }\n",
     "scene.yaml:2: traces must be a list of"},
    {"traces_both", "poses: poses.csv\ntraces:\n  - { segment: head, marker: A }\n",
     "scene.yaml:3: a traces entry needs segment: (with an optional point:) or marker:, not both"},
    {"traces_neither", "poses: poses.csv\ntraces:\n  - { trail: 0.02 }\n",
     "scene.yaml:3: a traces entry needs segment:"},
    {"traces_marker_point", "poses: poses.csv\ntraces:\n  - { marker: A, point: [0, 0, 0] }\n",
     "scene.yaml:3: traces.point is a point of a segment: a marker needs none"},
    {"traces_bad_width", "poses: poses.csv\ntraces:\n  - { segment: head, width: 40 }\n",
     "scene.yaml:3: traces.width must be"},
    {"traces_misspelt", "poses: poses.csv\ntraces:\n  - { segment: head, trial: 0.02 }\n",
     "scene.yaml:3: unknown key 'trial' in traces entry (did you mean 'trail'?)"},
    {"follow_without_segment", "poses: poses.csv\ncamera:\n  follow: { smoothing: 0.01 }\n",
     "scene.yaml:3: camera.follow needs segment:"},
    {"follow_bad_smoothing",
     "poses: poses.csv\ncamera:\n  follow: { segment: head, smoothing: 2 }\n",
     "scene.yaml:3: camera.follow.smoothing must be"},
    {"tiles_bad_layout", "poses: poses.csv\ntiles: { layout: 3x3, views: [side] }\n",
     "scene.yaml:2: tiles.layout must be one of 1x2, 2x1, 2x2 (columns x rows), got '3x3'"},
    {"tiles_bad_preset", "poses: poses.csv\ntiles: { layout: 1x2, views: [side, sdie] }\n",
     "scene.yaml:2: tiles.views.preset must be one of"},
    {"tiles_no_views", "poses: poses.csv\ntiles: { layout: 1x2 }\n",
     "scene.yaml:2: tiles needs views:"},
    {"compare_without_run", "poses: poses.csv\ncompare: { alpha: 0.3 }\n",
     "scene.yaml:2: compare needs run:"},
    {"compare_bad_alpha", "poses: poses.csv\ncompare: { run: poses.csv, alpha: 1 }\n",
     "scene.yaml:2: compare.alpha must be"},
    {"compare_bad_style", "poses: poses.csv\ncompare: { run: poses.csv, style: side }\n",
     "scene.yaml:2: compare.style must be one of ghost, tiles, got 'side'"},
    {"compare_tiles_and_tiles",
     "poses: poses.csv\ncompare: { run: poses.csv, style: tiles }\ntiles: { layout: 1x2, views: "
     "[side, front] }\n",
     "scene.yaml:2: compare.style tiles makes its own two tiles: not with tiles:"},
    {"belts_not_a_list", "poses: poses.csv\nbelts: { name: lap }\n",
     "scene.yaml:2: belts must be a list of"},
    {"belts_one_point", "poses: poses.csv\nbelts:\n  - path: [{ sled: [0, 0, 0] }]\n",
     "scene.yaml:3: belts.path must be a list of two or more points"},
    {"belts_two_kinds",
     "poses: poses.csv\nbelts:\n  - path:\n      - { sled: [0, 0, 0], segment: head }\n      - "
     "{ sled: [1, 0, 0] }\n",
     "scene.yaml:4: a belts.path point is one of"},
    {"belts_anchor_point",
     "poses: poses.csv\nbelts:\n  - path:\n      - { sled: [0, 0, 0], point: [1, 0, 0] }\n      "
     "- { sled: [1, 0, 0] }\n",
     "scene.yaml:4: belts.path.point goes with segment:, not with an anchor"},
    {"belts_no_path", "poses: poses.csv\nbelts:\n  - { name: lap }\n",
     "scene.yaml:3: a belts entry needs path:"},
    {"belts_full_without_tension",
     "poses: poses.csv\nbelts:\n  - path: [{ sled: [0, 0, 0] }, { sled: [1, 0, 0] }]\n    "
     "tension_full: 100\n",
     "scene.yaml:4: belts.tension_full goes with tension:"},
    {"belts_full_not_a_force",
     "poses: poses.csv\nbelts:\n  - path: [{ sled: [0, 0, 0] }, { sled: [1, 0, 0] }]\n    "
     "tension: lap_belt\n    tension_full: 3 in\n",
     "scene.yaml:5: belts.tension_full must be a positive force"},
    // YAML allows a list, a map or nothing as a key (yaml-cpp threw its own exception).
    {"list_key", "poses: poses.csv\noccupant: occupant.yaml\n[view]: 1\n",
     "scene.yaml:3: a key must be text, not a list, a map or nothing"},
    {"null_key", "poses: poses.csv\noccupant: occupant.yaml\ncamera:\n  ? \n  : 2\n",
     "scene.yaml:5: a key must be text"},  // yaml-cpp marks an empty key at its ":"
};

class SceneBadInput : public SceneFiles, public ::testing::WithParamInterface<BadScene> {};

TEST_P(SceneBadInput, NamesFileLineAndProblem) {
  EXPECT_THAT(ErrorOf(GetParam().text), HasSubstr(GetParam().message));
}

INSTANTIATE_TEST_SUITE_P(Table, SceneBadInput, ::testing::ValuesIn(kBadScenes),
                         [](const auto& row) { return std::string(row.param.name); });

TEST_F(SceneFiles, PosesAsAMapAndPoints) {
  test::WriteFile(dir_, "map.yaml", "time: t\n");
  const SceneSpec s = Load(
      "units: mm\nposes: { file: poses.csv, format: poses, map: map.yaml, seat: '1' }\n"
      "points: { names: [HEAD_F, HEAD_L], size: 10, color: \"#00ff00\", frame: ground }\n");
  EXPECT_EQ(s.poses.file, dir_ / "poses.csv");
  EXPECT_EQ(s.poses.format, "poses");
  EXPECT_EQ(*s.poses.map, dir_ / "map.yaml");
  EXPECT_EQ(s.poses.seat, "1");
  EXPECT_TRUE(s.occupant.segments.empty());  // no occupant: a run of points
  ASSERT_TRUE(s.points);
  EXPECT_EQ(s.points->names, (std::vector<std::string>{"HEAD_F", "HEAD_L"}));
  EXPECT_DOUBLE_EQ(s.points->size, 0.010);
  EXPECT_EQ(s.points->color, Eigen::Vector3f(0, 1, 0));
  EXPECT_EQ(s.points->frame, RefFrame::kGround);
  EXPECT_FALSE(Load("poses: poses.csv\npoints: false\n").points);
  EXPECT_DOUBLE_EQ(Load("poses: poses.csv\npoints: true\n").points->size, 0.02);
}

TEST_F(SceneFiles, OccupantErrorsNameTheOccupantFile) {
  test::WriteFile(dir_, "occupant.yaml",
                  "units: in\nsegments:\n  head: { geometry: box.obj, colr: \"#ffffff\" }\n");
  EXPECT_THAT(
      ErrorOf("poses: poses.csv\noccupant: occupant.yaml\n"),
      HasSubstr("occupant.yaml:3: unknown key 'colr' in segment 'head' (did you mean 'color'?)"));
  test::WriteFile(dir_, "occupant.yaml", "segments:\n  head: { geometry: box.obj }\n");
  EXPECT_THAT(ErrorOf("poses: poses.csv\noccupant: occupant.yaml\n"),
              HasSubstr("occupant.yaml:1: missing key 'units'"));
  test::WriteFile(dir_, "occupant.yaml", "units: in\nsegments:\n  head: { geometry: gone.dxf }\n");
  EXPECT_THAT(ErrorOf("poses: poses.csv\noccupant: occupant.yaml\n"),
              HasSubstr("occupant.yaml:3: geometry: file '"));
}

}  // namespace
}  // namespace crashreel
