#include "io/geometry.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "io/internal/dxf_scan.hpp"
#include "io/internal/polygon.hpp"
#include "sim/kinematics/error.hpp"
#include "tests/test_support.hpp"

namespace crashreel {
namespace {

using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

// The fixtures are written by tests/data/geometry/make_fixtures.py; its docstring gives the
// "house" solid: box 0..4 x 0..2 x 0..1 with a roof apex at (3, 0.5, 2.5), 5 quads and 4
// triangles, 9 vertices, 16 polygon edges, 14 triangles.
std::filesystem::path Fixture(const std::string& name) {
  return test::SourcePath("tests/data/geometry/" + name);
}

LoadedGeometry Load(const std::string& name, double metres_per_unit = 1.0) {
  return LoadGeometry(Fixture(name), metres_per_unit);
}

using Point = std::array<float, 3>;
using Segment = std::pair<Point, Point>;

Point At(const Mesh& mesh, std::uint32_t i) {
  const auto& p = mesh.positions.at(i);
  return {p.x(), p.y(), p.z()};
}

std::set<Segment> EdgeSet(const Mesh& mesh) {
  std::set<Segment> edges;
  for (const auto& e : mesh.edges) {
    auto a = At(mesh, e[0]), b = At(mesh, e[1]);
    if (b < a) std::swap(a, b);
    EXPECT_TRUE(edges.insert({a, b}).second) << "edge twice";
  }
  return edges;
}

Segment Seg(Point a, Point b) { return a < b ? Segment{a, b} : Segment{b, a}; }

// Unsigned area and area-weighted centroid: equal for two triangulations of the same surface,
// whatever diagonals or windings they chose.
struct Surface {
  double area = 0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
};

Surface SurfaceOf(const Mesh& mesh) {
  Surface s;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.positions.at(t[0]).cast<double>();
    const Eigen::Vector3d b = mesh.positions.at(t[1]).cast<double>();
    const Eigen::Vector3d c = mesh.positions.at(t[2]).cast<double>();
    const double area = 0.5 * (b - a).cross(c - a).norm();
    s.area += area;
    s.moment += area * (a + b + c) / 3.0;
  }
  return s;
}

const double kHouseArea =
    20.0 + 0.5 * (std::sqrt(40.0) + std::sqrt(13.0) + std::sqrt(72.0) + std::sqrt(45.0));

void ExpectHouse(const LoadedGeometry& g, const std::string& what) {
  SCOPED_TRACE(what);
  const Mesh& m = g.mesh;
  EXPECT_EQ(m.positions.size(), 9u) << "welded vertices";
  EXPECT_EQ(m.triangles.size(), 14u);
  // Exact authored coordinates: assimp's DXF rotation would give y 0..2.5, z -2..0.
  const Eigen::AlignedBox3d box = m.Bounds();
  EXPECT_EQ(box.min(), Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(box.max(), Eigen::Vector3d(4, 2, 2.5));
  const Surface s = SurfaceOf(m);
  EXPECT_NEAR(s.area, kHouseArea, 1e-9);
  for (const auto& t : m.triangles) {
    EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) << "degenerate triangle";
  }
}

TEST(Geometry, ObjHouse) {
  const auto g = Load("house.obj");
  EXPECT_EQ(g.format, "OBJ");
  EXPECT_EQ(g.polygons, 9u);
  EXPECT_EQ(g.lines, 0u);
  EXPECT_THAT(g.warnings, ElementsAre());
  ExpectHouse(g, "obj");
  EXPECT_EQ(g.mesh.edges.size(), 16u);
}

TEST(Geometry, DxfFormsGiveTheObjHouse) {
  const auto obj = Load("house.obj");
  const auto obj_edges = EdgeSet(obj.mesh);
  const auto obj_surface = SurfaceOf(obj.mesh);
  for (const char* name : {"house_3dface.dxf", "house_polyface.dxf"}) {
    SCOPED_TRACE(name);
    const auto g = Load(name);
    EXPECT_EQ(g.format, "DXF");
    EXPECT_EQ(g.polygons, 9u);
    EXPECT_EQ(g.lines, 0u);
    EXPECT_THAT(g.warnings, ElementsAre());
    ExpectHouse(g, name);
    EXPECT_EQ(EdgeSet(g.mesh), obj_edges);
    const auto s = SurfaceOf(g.mesh);
    EXPECT_NEAR(s.area, obj_surface.area, 1e-9);
    EXPECT_TRUE(s.moment.isApprox(obj_surface.moment, 1e-12)) << s.moment.transpose();
  }
}

TEST(Geometry, QuadsKeepFourEdgesAndNoDiagonal) {
  for (const char* name : {"house.obj", "house_3dface.dxf", "house_polyface.dxf"}) {
    SCOPED_TRACE(name);
    const auto edges = EdgeSet(Load(name).mesh);
    // The bottom quad: its 4 sides, neither diagonal.
    EXPECT_THAT(edges, Contains(Seg({0, 0, 0}, {4, 0, 0})));
    EXPECT_THAT(edges, Contains(Seg({4, 0, 0}, {4, 2, 0})));
    EXPECT_THAT(edges, Contains(Seg({4, 2, 0}, {0, 2, 0})));
    EXPECT_THAT(edges, Contains(Seg({0, 2, 0}, {0, 0, 0})));
    EXPECT_THAT(edges, Not(Contains(Seg({0, 0, 0}, {4, 2, 0}))));
    EXPECT_THAT(edges, Not(Contains(Seg({4, 0, 0}, {0, 2, 0}))));
    // A side quad's diagonal.
    EXPECT_THAT(edges, Not(Contains(Seg({0, 0, 0}, {4, 0, 1}))));
    // The roof edges to the apex.
    EXPECT_THAT(edges, Contains(Seg({0, 0, 1}, {3, 0.5f, 2.5f})));
  }
}

TEST(Geometry, StlHouseIsTheSameSurfaceWithTriangleEdges) {
  const auto g = Load("house.stl");
  EXPECT_EQ(g.format, "STL");
  EXPECT_EQ(g.polygons, 14u);
  ExpectHouse(g, "stl");
  // STL has only triangles: the 5 quad diagonals are edges there.
  EXPECT_EQ(g.mesh.edges.size(), 21u);
  const auto s = SurfaceOf(g.mesh);
  EXPECT_TRUE(s.moment.isApprox(SurfaceOf(Load("house.obj").mesh).moment, 1e-12));
}

TEST(Geometry, ScalesByMetresPerUnit) {
  for (const char* name : {"house.obj", "house_polyface.dxf"}) {
    SCOPED_TRACE(name);
    const auto g = Load(name, 0.0254);
    const auto box = g.mesh.Bounds();
    EXPECT_EQ(box.min(), Eigen::Vector3d(0, 0, 0));
    EXPECT_EQ(box.max().cast<float>(),
              Eigen::Vector3f(static_cast<float>(4 * 0.0254), static_cast<float>(2 * 0.0254),
                              static_cast<float>(2.5 * 0.0254)));
    EXPECT_NEAR(SurfaceOf(g.mesh).area, kHouseArea * 0.0254 * 0.0254, 1e-9);
  }
}

TEST(Geometry, DxfLinesAreEdgesOnly) {
  const auto g = Load("lines.dxf");
  EXPECT_TRUE(g.mesh.triangles.empty());
  EXPECT_EQ(g.polygons, 0u);
  EXPECT_EQ(g.lines, 5u);
  EXPECT_THAT(g.warnings, ElementsAre());
  const std::set<Segment> expected = {Seg({0, 0, 0}, {4, 0, 0}), Seg({4, 0, 0}, {4, 2, 0}),
                                      Seg({4, 2, 0}, {0, 2, 0}), Seg({0, 2, 0}, {0, 0, 0}),
                                      Seg({0, 0, 0}, {0, 0, 1})};  // the 3DLINE, along +z
  EXPECT_EQ(EdgeSet(g.mesh), expected);
  EXPECT_EQ(g.mesh.positions.size(), 5u);
}

TEST(Geometry, DxfPolylinesKeepEverySegment) {
  // assimp alone gives 5 segments: (0,1),(2,3) of the open one, (0,1),(2,3),(3,0) of the closed.
  const auto g = Load("polylines.dxf");
  EXPECT_EQ(g.lines, 8u);
  EXPECT_THAT(g.warnings, ElementsAre());
  const std::set<Segment> expected = {Seg({0, 0, 0}, {1, 0, 0}), Seg({1, 0, 0}, {1, 1, 0}),
                                      Seg({1, 1, 0}, {1, 1, 1}), Seg({1, 1, 1}, {2, 1, 1}),
                                      Seg({5, 0, 0}, {6, 0, 0}), Seg({6, 0, 0}, {6, 1, 0}),
                                      Seg({6, 1, 0}, {5, 1, 0}), Seg({5, 1, 0}, {5, 0, 0})};
  EXPECT_EQ(EdgeSet(g.mesh), expected);
}

TEST(Geometry, DxfDroppedEntitiesAreWarnedByTypeAndCount) {
  const auto path = Fixture("mixed.dxf");
  const auto g = LoadGeometry(path, 1.0);
  EXPECT_THAT(g.warnings,
              ElementsAre(path.string() + ": DXF: 3 CIRCLE, 1 LWPOLYLINE entities dropped (assimp "
                                          "does not import them)"));
  EXPECT_EQ(g.polygons, 1u);
  EXPECT_EQ(g.mesh.triangles.size(), 2u);
  EXPECT_EQ(g.mesh.edges.size(), 4u);
}

TEST(Geometry, DxfOnlyDroppedEntitiesIsAnError) {
  const auto path = Fixture("circles_only.dxf");
  try {
    LoadGeometry(path, 1.0);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), (path.string() +
                            ": nothing drawable: DXF: 2 CIRCLE entities dropped (assimp does not "
                            "import them)")
                               .c_str());
    EXPECT_EQ(e.file(), path.string());
  }
}

// DXF snippets for the BLOCK/INSERT cases, built like make_fixtures.py builds its files.
std::string Pairs(std::initializer_list<std::pair<int, std::string>> items) {
  std::string s;
  for (const auto& [code, value] : items) s += std::to_string(code) + "\n" + value + "\n";
  return s;
}

std::string Face(std::initializer_list<Eigen::Vector3i> corners) {
  std::string s = Pairs({{0, "3DFACE"}, {8, "0"}});
  int i = 0;
  for (const auto& c : corners) {
    s += Pairs({{10 + i, std::to_string(c.x())},
                {20 + i, std::to_string(c.y())},
                {30 + i, std::to_string(c.z())}});
    ++i;
  }
  return s;
}

std::string Block(const std::string& name, const std::string& body) {
  return Pairs({{0, "BLOCK"}, {8, "0"}, {2, name}, {70, "0"}, {10, "0"}, {20, "0"}, {30, "0"}}) +
         body + Pairs({{0, "ENDBLK"}});
}

std::string Insert(const std::string& name, int x, int rotation = 0) {
  return Pairs({{0, "INSERT"},
                {8, "0"},
                {2, name},
                {10, std::to_string(x)},
                {20, "0"},
                {30, "0"},
                {50, std::to_string(rotation)}});
}

std::string Dxf(const std::string& blocks, const std::string& entities) {
  return Pairs({{0, "SECTION"}, {2, "BLOCKS"}}) + blocks +
         Pairs({{0, "ENDSEC"}, {0, "SECTION"}, {2, "ENTITIES"}}) + entities +
         Pairs({{0, "ENDSEC"}, {0, "EOF"}});
}

const std::string kUnitSquare = Face({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});

TEST(Geometry, DxfInsertRotationIsWarnedOnceNotPerPolyline) {
  const auto dir = test::ScratchDir("geometry_insert");
  const auto path = test::WriteFile(
      dir, "rotated.dxf",
      Dxf(Block("B", kUnitSquare + kUnitSquare), Insert("B", 10, 90) + Insert("B", 20)));
  const auto g = LoadGeometry(path, 1.0);
  EXPECT_THAT(g.warnings,
              ElementsAre(path.string() + ": DXF: 1 INSERT entity has a rotation (group 50) that "
                                          "assimp ignores; drawn unrotated"));
  // assimp applies the translation only.
  EXPECT_EQ(g.mesh.Bounds().min(), Eigen::Vector3d(10, 0, 0));
  EXPECT_EQ(g.mesh.Bounds().max(), Eigen::Vector3d(21, 1, 0));
}

TEST(Geometry, DxfNestedInsertAndBlockBaseShiftAreWarned) {
  const auto dir = test::ScratchDir("geometry_nested");
  const std::string circle =
      Pairs({{0, "CIRCLE"}, {8, "0"}, {10, "5"}, {20, "5"}, {30, "0"}, {40, "1"}});
  const std::string blocks =
      Block("B", kUnitSquare) + Block("S", circle + kUnitSquare) +
      Block("N", kUnitSquare + Insert("B", 0) + Face({{7, 7, 7}, {8, 7, 7}, {8, 8, 7}})) +
      Block("UNUSED", circle);
  const auto path =
      test::WriteFile(dir, "nested.dxf", Dxf(blocks, Insert("S", 20) + Insert("N", 30)));
  const auto g = LoadGeometry(path, 1.0);
  const std::string f = path.string() + ": ";
  EXPECT_THAT(g.warnings,
              ElementsAre(f + "DXF: 1 CIRCLE entity dropped (assimp does not import them)",
                          f + "DXF: block \"N\": an INSERT inside a BLOCK is dropped together "
                              "with the 1 entity after it (assimp does not import nested blocks)",
                          f + "DXF: block \"S\": assimp takes the position of a dropped CIRCLE "
                              "as the block's base point, so the block is drawn shifted"));
  // What assimp 5.2 really does: S's square lands at (20,0)-(5,5) = (15,-5); N keeps its own
  // square only.
  EXPECT_EQ(g.mesh.Bounds().min(), Eigen::Vector3d(15, -5, 0));
  EXPECT_EQ(g.mesh.Bounds().max(), Eigen::Vector3d(31, 1, 0));
  EXPECT_EQ(g.polygons, 2u);
}

TEST(Geometry, DxfNegativePolyfaceIndicesAreWarned) {
  const auto dir = test::ScratchDir("geometry_negative");
  std::string e = Pairs({{0, "POLYLINE"}, {8, "0"}, {66, "1"}, {70, "64"}, {71, "4"}, {72, "1"}});
  for (const auto& [x, y] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
    e += Pairs({{0, "VERTEX"},
                {8, "0"},
                {10, std::to_string(x)},
                {20, std::to_string(y)},
                {30, "0"},
                {70, "192"}});
  }
  e += Pairs({{0, "VERTEX"}, {8, "0"}, {70, "128"}, {71, "1"}, {72, "2"}, {73, "-3"}, {74, "4"}});
  e += Pairs({{0, "SEQEND"}, {8, "0"}});
  const auto path = test::WriteFile(dir, "negative.dxf", Dxf("", e));
  const auto g = LoadGeometry(path, 1.0);
  EXPECT_THAT(
      g.warnings,
      Contains(path.string() + ": DXF: 1 polyface mesh face has negative vertex indices (invisible "
                               "edges); assimp drops those corners"));
  // assimp's own log line comes through the logger bridge.
  EXPECT_THAT(g.warnings,
              Contains(path.string() + ": DXF: invalid vertex index, indices are one-based."));
  EXPECT_EQ(g.mesh.triangles.size(), 1u);  // the quad lost its corner 3
}

TEST(Geometry, AssimpLogWarningsBecomeWarnings) {
  const auto dir = test::ScratchDir("geometry_log");
  std::string text = Dxf("", kUnitSquare);
  text.erase(text.find("0\nEOF\n"));
  const auto path = test::WriteFile(dir, "no_eof.dxf", text);
  const auto g = LoadGeometry(path, 1.0);
  EXPECT_THAT(g.warnings, ElementsAre(path.string() +
                                      ": DXF: EOF reached, but did not encounter DXF EOF marker"));
  // The logger is gone after the load: a clean file has no warnings.
  EXPECT_THAT(Load("house_3dface.dxf").warnings, ElementsAre());
}

TEST(Geometry, DegenerateFacesAreHandled) {
  const auto dir = test::ScratchDir("geometry_degenerate");
  const auto path = test::WriteFile(dir, "degenerate.obj",
                                    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 0 0\n"
                                    "f 1 2 3 4\n"  // 4th corner repeats the 1st: a triangle
                                    "f 1 2 2\n"    // a line
                                    "f 1 4 1\n"    // a point: dropped
                                    "l 3 1\n");
  const auto g = LoadGeometry(path, 1.0);
  EXPECT_EQ(g.polygons, 1u);
  EXPECT_EQ(g.lines, 1u);
  EXPECT_EQ(g.mesh.triangles.size(), 1u);
  EXPECT_EQ(g.mesh.edges.size(), 3u);
  EXPECT_THAT(g.warnings,
              ElementsAre(path.string() + ": OBJ: 2 degenerate faces (fewer than 3 distinct "
                                          "corners) kept as edges or dropped"));
}

TEST(Triangulate, ConcaveQuadStaysInside) {
  // A dart, reflex at corner 1; a fan from corner 0 or 2 would cover area outside it.
  const std::vector<Eigen::Vector3d> dart = {{0, 0, 0}, {2, 1, 0}, {4, 0, 0}, {2, 3, 0}};
  for (int start = 0; start < 4; ++start) {
    for (bool reverse : {false, true}) {
      std::vector<Eigen::Vector3d> p;
      for (int k = 0; k < 4; ++k) p.push_back(dart[(start + (reverse ? 4 - k : k)) % 4]);
      SCOPED_TRACE(::testing::Message() << "start " << start << " reverse " << reverse);
      const auto tris = internal::TriangulatePolygon(p);
      ASSERT_EQ(tris.size(), 2u);
      double area = 0;
      for (const auto& t : tris) {
        const double z = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]).z();
        EXPECT_GT(reverse ? -z : z, 0) << "winding kept";
        area += 0.5 * std::abs(z);
      }
      EXPECT_DOUBLE_EQ(area, 4.0);
    }
  }
}

TEST(Triangulate, PentagonInATiltedPlane) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  std::vector<Eigen::Vector3d> p;
  for (const auto& q :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(2, 2, 0),
        Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(0, 2, 0)}) {
    p.push_back(r * q);
  }
  const auto tris = internal::TriangulatePolygon(p);
  ASSERT_EQ(tris.size(), 3u);
  double area = 0;
  for (const auto& t : tris) area += 0.5 * (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]).norm();
  EXPECT_NEAR(area, 3.0, 1e-12);  // 4 minus the notch (1)
}

// Bad input -> message (after "file: "), one row per way a file can be wrong.
struct BadFile {
  const char* name;
  const char* text;  // nullptr: the file does not exist
  const char* message;
};

constexpr BadFile kBadFiles[] = {
    {"missing.obj", nullptr, "cannot open: No such file or directory"},
    {"empty.obj", "", "empty file"},
    {"garbage.dxf", "hello\nworld\n", "not an ASCII DXF file (no SECTION)"},
    {"garbage.stl", "hello\nworld\n", "Failed to determine STL storage representation"},
    {"garbage.obj", "this is not an OBJ file at all\n", "nothing drawable: no faces or lines"},
    {"points.obj", "v 0 0 0\nv 1 0 0\np 1\np 2\n", "nothing drawable: 2 points but no faces"},
    {"unknown.xyz", "hello\nworld\n", "No suitable reader found for the file format"},
    {"binary.dxf", "AutoCAD Binary DXF\r\n\x1a", "binary DXF is not supported"},
    {"no_entities.dxf", "0\nSECTION\n2\nENTITIES\n0\nENDSEC\n0\nEOF\n",
     "DXF: this file contains no 3d data"},
    {"bad_index.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 7\n", "OBJ: vertex index out of range"},
    {"bad_index.dxf",
     "0\nSECTION\n2\nENTITIES\n0\nPOLYLINE\n70\n64\n"
     "0\nVERTEX\n10\n0\n20\n0\n30\n0\n70\n192\n0\nVERTEX\n10\n1\n20\n0\n30\n0\n70\n192\n"
     "0\nVERTEX\n10\n1\n20\n1\n30\n0\n70\n192\n0\nVERTEX\n70\n128\n71\n1\n72\n2\n73\n9\n"
     "0\nSEQEND\n0\nENDSEC\n0\nEOF\n",
     "DXF: vertex index out of bounds"},
};

class GeometryBadFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(GeometryBadFile, ErrorNamesTheFile) {
  const BadFile& row = GetParam();
  const auto dir = test::ScratchDir("geometry_bad");
  const auto path = row.text ? test::WriteFile(dir, row.name, row.text) : dir / row.name;
  try {
    LoadGeometry(path, 1.0);
    FAIL() << "no error for " << row.name;
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), StartsWith(path.string() + ": "));
    EXPECT_THAT(e.what(), HasSubstr(row.message));
  }
}

INSTANTIATE_TEST_SUITE_P(Rows, GeometryBadFile, ::testing::ValuesIn(kBadFiles),
                         [](const auto& row_info) {
                           std::string n = row_info.param.name;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(Geometry, OtherBadArguments) {
  EXPECT_THROW(LoadGeometry(Fixture("house.obj"), 0.0), Error);
  EXPECT_THROW(LoadGeometry(Fixture("house.obj"), -1.0), Error);
  try {
    LoadGeometry(test::SourcePath("tests/data/geometry"), 1.0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("geometry: cannot open: is a directory"));
  }
}

TEST(DxfScan, CountsDroppedTypesInReferencedBlocksOnly) {
  // Centred on the block's base point: assimp's base point stays put, so no shift note.
  const std::string circle =
      Pairs({{0, "CIRCLE"}, {8, "0"}, {10, "0"}, {20, "0"}, {30, "0"}, {40, "1"}});
  const auto scan = internal::ScanDxf(Dxf(Block("USED", circle + circle) + Block("UNUSED", circle),
                                          Insert("USED", 0) + Pairs({{0, "SPLINE"}, {8, "0"}})));
  EXPECT_TRUE(scan.has_section);
  EXPECT_EQ(internal::DroppedSummary(scan),
            "DXF: 2 CIRCLE, 1 SPLINE entities dropped (assimp does not import them)");
  EXPECT_THAT(scan.notes, ElementsAre());
}

TEST(DxfScan, DoublesInteriorPolylineVertices) {
  std::string e = Pairs({{0, "POLYLINE"}, {8, "0"}, {70, "0"}});
  for (int i = 0; i < 4; ++i) e += Pairs({{0, "VERTEX"}, {10, std::to_string(i)}});
  e += Pairs({{0, "SEQEND"}});
  const std::string text = Dxf("", e);
  const auto scan = internal::ScanDxf(text);
  ASSERT_EQ(scan.doubled_vertices.size(), 2u);
  const std::string doubled = internal::DoublePolylineVertices(text, scan);
  EXPECT_THAT(doubled,
              HasSubstr("0\nVERTEX\n10\n0\n0\nVERTEX\n10\n1\n0\nVERTEX\n10\n1\n"
                        "0\nVERTEX\n10\n2\n0\nVERTEX\n10\n2\n0\nVERTEX\n10\n3\n0\nSEQEND"));
}

}  // namespace
}  // namespace crashreel
