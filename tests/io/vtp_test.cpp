#include "io/vtp.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/geometry.hpp"
#include "io/text.hpp"
#include "sim/kinematics/error.hpp"
#include "tests/test_support.hpp"

namespace crashreel {
namespace {

using ::testing::HasSubstr;

// A unit cube of 6 quads with 4 points per face (as VTK writers repeat them for normals), a
// strip and a polyline.
VtpData Cube() {
  VtpData d;
  const Eigen::Vector3d c[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                           {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
  for (const auto& f : faces) {
    std::vector<std::uint32_t> poly;
    for (int k : f) {
      poly.push_back(static_cast<std::uint32_t>(d.points.size()));
      d.points.push_back(c[k] * 0.1);
    }
    d.polys.push_back(poly);
  }
  d.strips = {{0, 1, 3, 2}};
  d.lines = {{0, 6, 12}};
  return d;
}

void ExpectSame(const VtpData& a, const VtpData& b, double tolerance, const std::string& what) {
  ASSERT_EQ(a.points.size(), b.points.size()) << what;
  for (std::size_t i = 0; i < a.points.size(); ++i)
    EXPECT_TRUE(a.points[i].isApprox(b.points[i], tolerance) ||
                (a.points[i] - b.points[i]).norm() < tolerance)
        << what << " point " << i;
  EXPECT_EQ(a.polys, b.polys) << what;
  EXPECT_EQ(a.strips, b.strips) << what;
  EXPECT_EQ(a.lines, b.lines) << what;
}

TEST(Vtp, RoundTripsInEveryEncoding) {
  const VtpData cube = Cube();
  struct Case {
    const char* name;
    VtpWriteOptions options;
  };
  std::vector<Case> cases;
  for (VtpEncoding e : {VtpEncoding::kAscii, VtpEncoding::kBinary, VtpEncoding::kCompressed,
                        VtpEncoding::kAppendedRaw, VtpEncoding::kAppendedBase64})
    for (bool h64 : {false, true})
      for (bool big : {false, true}) {
        VtpWriteOptions o;
        o.encoding = e;
        o.uint64_header = h64;
        o.big_endian = big;
        o.int64_indices = h64;
        o.float64_points = big;
        o.block_size = 40;  // several zlib blocks, the last one partial
        cases.push_back({"case", o});
      }
  for (const Case& c : cases) {
    const std::string what = "encoding " + std::to_string(static_cast<int>(c.options.encoding)) +
                             (c.options.uint64_header ? " UInt64" : " UInt32") +
                             (c.options.big_endian ? " big" : " little");
    const VtpData back = ParseVtp(FormatVtp(cube, c.options), "cube.vtp");
    ExpectSame(cube, back, c.options.float64_points ? 1e-15 : 1e-7, what);
  }
}

TEST(Vtp, GeometryTriangulatesQuadsKeepsOutlinesAndWeldsCorners) {
  const auto dir = test::ScratchDir("vtp_geometry");
  VtpWriteOptions o;
  o.encoding = VtpEncoding::kCompressed;
  VtpData cube = Cube();
  cube.strips.clear();
  cube.lines.clear();
  const LoadedGeometry g = LoadGeometry(test::WriteFile(dir, "cube.vtp", FormatVtp(cube, o)), 2.0);
  EXPECT_EQ(g.format, "VTP");
  EXPECT_EQ(g.mesh.positions.size(), 8u);  // 24 points welded to the cube's 8 corners
  EXPECT_EQ(g.mesh.triangles.size(), 12u);
  EXPECT_EQ(g.mesh.edges.size(), 12u);  // the quads' outlines, no diagonals
  EXPECT_EQ(g.polygons, 6u);
  EXPECT_FALSE(g.zero_area);
  const Eigen::AlignedBox3d b = g.mesh.Bounds();
  EXPECT_NEAR(b.max().x(), 0.2, 1e-7);  // metres per unit 2
}

TEST(Vtp, ReadsAsciiBlockWithNormalsAndEmptyCellSections) {
  // The layout of OpenSim's geometry files: PointData normals, empty Verts/Lines/Strips.
  const std::string text = R"(<?xml version="1.0"?>
<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian" compressor="vtkZLibDataCompressor">
  <PolyData>
    <Piece NumberOfPoints="4" NumberOfVerts="0" NumberOfLines="0" NumberOfStrips="0" NumberOfPolys="1">
      <PointData Normals="Normals">
        <DataArray type="Float32" Name="Normals" NumberOfComponents="3" format="ascii">
          0 0 1 0 0 1 0 0 1 0 0 1
        </DataArray>
      </PointData>
      <Points>
        <DataArray type="Float32" Name="Array 1" NumberOfComponents="3" format="ascii">
          0 0 0 1 0 0 1 1 0 0 1 0
        </DataArray>
      </Points>
      <Verts>
        <DataArray type="Int32" Name="connectivity" format="ascii"></DataArray>
        <DataArray type="Int32" Name="offsets" format="ascii"></DataArray>
      </Verts>
      <Polys>
        <DataArray type="Int32" Name="connectivity" format="ascii">0 1 2 3</DataArray>
        <DataArray type="Int32" Name="offsets" format="ascii">4</DataArray>
      </Polys>
    </Piece>
  </PolyData>
</VTKFile>
)";
  const VtpData d = ParseVtp(text, "quad.vtp");
  EXPECT_EQ(d.points.size(), 4u);
  ASSERT_EQ(d.polys.size(), 1u);
  EXPECT_EQ(d.polys[0], (std::vector<std::uint32_t>{0, 1, 2, 3}));
}

struct BadVtp {
  const char* name;
  std::string text;
  const char* message;
};

std::string Ascii(const std::string& points, const std::string& conn, const std::string& offsets,
                  int n_points = 3, int n_polys = 1) {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\">\n<PolyData>\n<Piece "
         "NumberOfPoints=\"" +
         std::to_string(n_points) + "\" NumberOfPolys=\"" + std::to_string(n_polys) +
         "\">\n<Points>\n<DataArray type=\"Float32\" "
         "NumberOfComponents=\"3\" format=\"ascii\">" +
         points +
         "</DataArray>\n</Points>\n"
         "<Polys>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">" +
         conn + "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">" +
         offsets + "</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// The binary Points array's base64 text of a compressed or plain file.
std::string PointsText(const std::string& file) {
  const auto start = file.find("format=\"binary\">") + 16;
  const auto end = file.find("</DataArray>", start);
  return file.substr(start, end - start);
}

TEST(Vtp, BadInputNamesFileAndLine) {
  const std::string points = "0 0 0 1 0 0 0 1 0";
  VtpWriteOptions binary;
  binary.encoding = VtpEncoding::kBinary;
  VtpWriteOptions compressed;
  compressed.encoding = VtpEncoding::kCompressed;
  VtpData tri;
  tri.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.polys = {{0, 1, 2}};
  const std::string b = FormatVtp(tri, binary), z = FormatVtp(tri, compressed);
  const std::string bp_trim(Trim(PointsText(b)));
  const std::string zp_trim(Trim(PointsText(z)));
  const std::vector<BadVtp> cases = {
      {"past_points", Ascii(points, "0 1 3", "3"),
       "connectivity entry 3 (3) indexes past the 3 points"},
      {"offsets_order", Ascii(points, "0 1 2", "5"), "offsets entry 1 (5) is out of order or past"},
      {"offsets_count", Ascii(points, "0 1 2", "3", 3, 2),
       "offsets has 1 entries; the piece says 2"},
      {"points_count", Ascii("0 0 0 1 0 0", "0 1 2", "3"),
       "Points holds 6 numbers; NumberOfPoints=3 needs 9"},
      // Found by the fuzzer: three times the count overflowed int64 in this message.
      {"points_count_huge",
       Replace(Ascii("0 0 0 1 0 0", "0 1 2", "3"), "NumberOfPoints=\"3\"",
               "NumberOfPoints=\"9223372036854775807\""),
       "Points holds 6 numbers; NumberOfPoints=9223372036854775807 needs three times as many"},
      {"number", Ascii("0 0 0 1 0 x 0 1 0", "0 1 2", "3"), "DataArray: 'x' is not a number"},
      {"xml", Replace(Ascii(points, "0 1 2", "3"), "</Points>", "</Pionts>"),
       "XML: <Points> is closed by another element's end tag, or not at all"},
      {"truncated_base64", Replace(b, bp_trim, bp_trim.substr(0, bp_trim.size() - 5)),
       "truncated base64"},
      {"short_data", Replace(b, bp_trim, bp_trim.substr(0, bp_trim.size() - 8)),
       "binary data is shorter than its header says"},
      {"bad_char", Replace(b, bp_trim, "*" + bp_trim.substr(1)), "is not a base64 character"},
      {"zlib_truncated", Replace(z, zp_trim, zp_trim.substr(0, zp_trim.size() - 8)),
       "compressed data is shorter than its header says"},
      {"not_polydata", "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\"/>\n",
       "crashreel reads PolyData"},
  };
  for (const BadVtp& c : cases) {
    try {
      ParseVtp(c.text, std::string(c.name) + ".vtp");
      ADD_FAILURE() << c.name << ": no error";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(c.message)) << c.name;
      EXPECT_EQ(e.file(), std::string(c.name) + ".vtp");
      EXPECT_GT(e.line(), 0) << c.name << ": " << e.what();
    }
  }
}

TEST(Vtp, CorruptZlibBlockIsAnError) {
  VtpWriteOptions compressed;
  compressed.encoding = VtpEncoding::kCompressed;
  VtpData tri;
  tri.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.polys = {{0, 1, 2}};
  std::string z = FormatVtp(tri, compressed);
  // Flip a character of the first zlib block, past the header's 24 base64 characters (four
  // UInt32: 1 block, block size, last size, compressed size; 16 bytes, padded).
  const auto start = z.find("format=\"binary\">") + 16;
  const auto text_start = z.find_first_not_of(" \n", start);
  char& c = z[text_start + 24 + 4];
  c = c == 'A' ? 'B' : 'A';
  try {
    ParseVtp(z, "z.vtp");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("zlib block 1 of 1"));
  }
}

}  // namespace
}  // namespace crashreel
