// LS-DYNA keyword deck: hand-typed cards in the manual's layouts (fixed 8/16/10-wide, free
// comma format, long and I10 formats), includes, round trips through the project's writer,
// part surfaces (outer solid faces only) and the bad-input table.

#include "io/lsdyna_deck.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "sim/kinematics/error.hpp"
#include "tests/test_support.hpp"

namespace crashreel {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// Fixed-width cards as LS-PrePost writes them: *NODE I8 E16 E16 E16 I8 I8, elements I8, *PART
// I10, a triangle shell (N4 = N3), a hexahedron, a rigid material and a skipped keyword.
constexpr const char* kDeck =
    "$ a test deck\n"
    "*KEYWORD\n"
    "*TITLE\n"
    "sled with a plate\n"
    "*CONTROL_TERMINATION\n"
    "     100.0\n"
    "*NODE\n"
    "$#   nid               x               y               z      tc      rc\n"
    "       1             0.0             0.0             0.0       0       0\n"
    "       2           100.0             0.0             0.0       0       0\n"
    "       3           100.0           100.0             0.0\n"
    "       4        0.000E+0         1.0E+02             0.0\n"
    "       5             0.0             0.0           100.0\n"
    "       6           100.0             0.0           100.0\n"
    "       7           100.0           100.0           100.0\n"
    "       8             0.0           100.0           100.0\n"
    "*PART\n"
    "$# title\n"
    "plate\n"
    "$#     pid     secid       mid\n"
    "         1         1         1\n"
    "*PART\n"
    "block\n"
    "         2         2         5\n"
    "*MAT_RIGID_TITLE\n"
    "steel block\n"
    "         5   7.85E-6     210.0       0.3\n"
    "       0.0       0.0       0.0\n"
    "*SECTION_SHELL\n"
    "         1\n"
    "*ELEMENT_SHELL\n"
    "$#   eid     pid      n1      n2      n3      n4\n"
    "       1       1       1       2       3       4\n"
    "       2       1       1       3       4       4\n"
    "*ELEMENT_SOLID\n"
    "      10       2       1       2       3       4       5       6       7       8\n"
    "*END\n"
    "*NODE\n"
    "this is after *END and not read\n";

TEST(KeywordDeck, ReadsFixedWidthCards) {
  const KeywordDeck d = ParseKeywordDeck(kDeck, "m.k");
  EXPECT_EQ(d.title, "sled with a plate");
  ASSERT_EQ(d.nodes.size(), 8u);
  EXPECT_EQ(d.nodes[3].id, 4);
  EXPECT_EQ(d.nodes[3].x, Eigen::Vector3d(0, 100, 0));
  EXPECT_EQ(d.nodes[6].x, Eigen::Vector3d(100, 100, 100));
  ASSERT_EQ(d.parts.size(), 2u);
  EXPECT_EQ(d.parts[0].title, "plate");
  EXPECT_EQ(d.parts[0].material, 1);
  EXPECT_FALSE(d.parts[0].rigid);
  EXPECT_EQ(d.parts[1].title, "block");
  EXPECT_TRUE(d.parts[1].rigid);
  EXPECT_EQ(d.parts[1].line, 24);
  ASSERT_EQ(d.shells.size(), 2u);
  EXPECT_EQ(d.shells[1].nodes[3], 4);
  ASSERT_EQ(d.solids.size(), 1u);
  EXPECT_EQ(d.solids[0].nodes[7], 8);
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_THAT(d.warnings[0], HasSubstr("*CONTROL_TERMINATION, *SECTION_SHELL"));
}

TEST(KeywordDeck, FreeLongAndI10Formats) {
  const KeywordDeck d = ParseKeywordDeck(
      "*KEYWORD\n"
      "*NODE\n"
      "1, 0.5, -2, 3e1\n"
      "2,1,0,0\n"
      "*NODE %\n"
      "1234567890            1.25             2.5            -1.0\n"
      "*NODE +\n"
      "                   7                 1.0                 2.0                 3.0\n"
      "*PART\n"
      "p\n"
      "3,0,0\n"
      "*ELEMENT_SHELL\n"
      "9,3,1,2,7,7\n",
      "f.k");
  ASSERT_EQ(d.nodes.size(), 4u);
  EXPECT_EQ(d.nodes[0].x, Eigen::Vector3d(0.5, -2, 30));
  EXPECT_EQ(d.nodes[2].id, 1234567890);
  EXPECT_EQ(d.nodes[2].x, Eigen::Vector3d(1.25, 2.5, -1));
  EXPECT_EQ(d.nodes[3].id, 7);
  EXPECT_EQ(d.nodes[3].x, Eigen::Vector3d(1, 2, 3));
  ASSERT_EQ(d.shells.size(), 1u);
  EXPECT_EQ(d.shells[0].nodes[2], 7);
  EXPECT_EQ(d.shells[0].nodes[3], 7);
}

TEST(KeywordDeck, TwoCardSolidAndIncludes) {
  const fs::path dir = test::ScratchDir("deck_include");
  fs::create_directories(dir / "sub");
  test::WriteFile(dir / "sub", "nodes.k",
                  "*KEYWORD\n*NODE\n1,0,0,0\n2,1,0,0\n3,0,1,0\n4,0,0,1\n*INCLUDE\nmore.k\n*END\n");
  test::WriteFile(dir / "sub", "more.k", "*NODE\n5,1,1,1\n");
  const fs::path main = test::WriteFile(dir, "main.k",
                                        "*KEYWORD\n*INCLUDE\nsub/nodes.k\n*PART\ntet\n1,1,1\n"
                                        "*ELEMENT_SOLID\n       1       1\n"
                                        "       1       2       3       4       4       4       4"
                                        "       4\n*ELEMENT_SOLID\n2,1\n2,3,4,5,5,5,5,5\n");
  const KeywordDeck d = ReadKeywordDeck(main);
  EXPECT_EQ(d.nodes.size(), 5u);
  ASSERT_EQ(d.solids.size(), 2u);
  EXPECT_EQ(d.solids[1].nodes[3], 5);
  EXPECT_EQ(d.files.size(), 3u);
  // Two tetrahedra sharing the face (2, 3, 4): 8 faces, 6 outside.
  const DeckPartMesh m = PartMesh(d, 1, 1.0);
  EXPECT_EQ(m.solids, 2u);
  EXPECT_EQ(m.solid_faces, 6u);
  EXPECT_EQ(m.mesh.triangles.size(), 6u);
  EXPECT_EQ(m.mesh.positions.size(), 5u);
  EXPECT_EQ(m.mesh.edges.size(), 9u);  // the first's 6 and the second's 3 to node 5

  // A 10-node tetrahedron (N9, N10 given): its corners' four triangles.
  const KeywordDeck ten = ParseKeywordDeck(
      "*KEYWORD\n*NODE\n1,0,0,0\n2,1,0,0\n3,0,1,0\n4,0,0,1\n5,.5,0,0\n6,.5,.5,0\n7,0,.5,0\n"
      "8,0,0,.5\n9,.5,0,.5\n10,0,.5,.5\n*PART\nt10\n1,1,1\n*ELEMENT_SOLID\n1,1\n"
      "1,2,3,4,5,6,7,8,9,10\n",
      "t10.k");
  const DeckPartMesh t10 = PartMesh(ten, 1, 1.0);
  EXPECT_EQ(t10.mesh.triangles.size(), 4u);
  EXPECT_EQ(t10.vertex_node.size(), 4u);
}

TEST(KeywordDeck, PartSurfaces) {
  KeywordDeck d = ParseKeywordDeck(kDeck, "m.k");
  const DeckPartMesh plate = PartMesh(d, 1, 0.001);
  EXPECT_EQ(plate.shells, 2u);
  EXPECT_EQ(plate.mesh.triangles.size(), 3u);  // a quad (2) and a triangle (1)
  EXPECT_EQ(plate.mesh.positions.size(), 4u);
  EXPECT_EQ(plate.mesh.edges.size(), 5u);  // the quad's outline and its diagonal 1-3
  EXPECT_EQ(plate.vertex_node, (std::vector<std::int64_t>{1, 2, 3, 4}));
  EXPECT_TRUE(plate.mesh.positions[2].isApprox(Eigen::Vector3f(0.1f, 0.1f, 0)));
  const DeckPartMesh block = PartMesh(d, 2, 0.001);
  EXPECT_EQ(block.solid_faces, 6u);
  EXPECT_EQ(block.mesh.triangles.size(), 12u);
  EXPECT_EQ(block.mesh.edges.size(), 12u);

  // Two hexahedra side by side (x 0..2) and a pentahedron on top of the second: the shared
  // face of the hexahedra is not drawn, nor the one under the pentahedron.
  KeywordDeck two;
  std::int64_t id = 1;
  for (int z = 0; z <= 1; ++z)
    for (int y = 0; y <= 1; ++y)
      for (int x = 0; x <= 2; ++x) two.nodes.push_back({id++, Eigen::Vector3d(x, y, z)});
  two.nodes.push_back({13, Eigen::Vector3d(1, 0.5, 2)});
  two.nodes.push_back({14, Eigen::Vector3d(2, 0.5, 2)});
  for (std::size_t k = 0; k < two.nodes.size(); ++k) two.node_index[two.nodes[k].id] = k;
  two.parts.push_back({7, "bricks", 0, 0, false, "", 0});
  // Node numbers: n(x, y, z) = 1 + x + 3 y + 6 z.
  two.solids.push_back({1, 7, {1, 2, 5, 4, 7, 8, 11, 10}, 0, 0});
  two.solids.push_back({2, 7, {2, 3, 6, 5, 8, 9, 12, 11}, 0, 0});
  two.solids.push_back({3, 7, {8, 9, 12, 11, 13, 13, 14, 14}, 0, 0});
  const DeckPartMesh bricks = PartMesh(two, 7, 1.0);
  // 6 + 6 + 5 faces, less 2 x 2 shared: 13 outside, 11 quads and 2 triangles.
  EXPECT_EQ(bricks.solid_faces, 13u);
  // Quads 2 triangles each, the pentahedron's two end triangles 1 each.
  EXPECT_EQ(bricks.mesh.triangles.size(), 2u * 11u + 2u);
  std::set<std::uint32_t> used;
  for (const auto& t : bricks.mesh.triangles) used.insert(t.begin(), t.end());
  EXPECT_EQ(used.size(), 14u);
}

TEST(KeywordDeck, MergedRigidBodies) {
  const KeywordDeck d = ParseKeywordDeck(
      "*KEYWORD\n*PART\na\n1,1,1\n*PART\nb\n2,1,1\n*PART\nc\n3,1,1\n*PART\nd\n4,1,1\n"
      "*MAT_RIGID\n1,7.8e-6,210,.3\n*CONSTRAINED_RIGID_BODIES\n         1         2\n"
      "2,3\n",
      "merge.k");
  ASSERT_EQ(d.merged.size(), 2u);
  EXPECT_EQ(d.RigidBodyOf(1), 1);
  EXPECT_EQ(d.RigidBodyOf(2), 1);
  EXPECT_EQ(d.RigidBodyOf(3), 1);  // through 2
  EXPECT_EQ(d.RigidBodyOf(4), 4);
  const KeywordDeck e = ParseKeywordDeck(FormatKeywordDeck(d), "w.k");
  ASSERT_EQ(e.merged.size(), 2u);
  EXPECT_EQ(e.merged[1].main, 2);
  EXPECT_EQ(e.merged[1].secondary, 3);
}

TEST(KeywordDeck, RoundTripThroughWriter) {
  const KeywordDeck d = ParseKeywordDeck(kDeck, "m.k");
  for (bool free_format : {false, true}) {
    const std::string text = FormatKeywordDeck(d, free_format);
    const KeywordDeck e = ParseKeywordDeck(text, "w.k");
    EXPECT_EQ(e.title, d.title);
    ASSERT_EQ(e.nodes.size(), d.nodes.size());
    for (std::size_t k = 0; k < d.nodes.size(); ++k) {
      EXPECT_EQ(e.nodes[k].id, d.nodes[k].id);
      EXPECT_EQ(e.nodes[k].x, d.nodes[k].x);
    }
    ASSERT_EQ(e.parts.size(), 2u);
    EXPECT_EQ(e.parts[1].rigid, true);
    EXPECT_EQ(e.parts[0].rigid, false);
    ASSERT_EQ(e.shells.size(), 2u);
    EXPECT_EQ(e.shells[0].nodes, d.shells[0].nodes);
    ASSERT_EQ(e.solids.size(), 1u);
    EXPECT_EQ(e.solids[0].nodes, d.solids[0].nodes);
    EXPECT_TRUE(e.warnings.empty());
  }
}

TEST(KeywordDeck, BadInputTable) {
  const std::string head = "*KEYWORD\n*NODE\n1,0,0,0\n2,1,0,0\n3,0,1,0\n*PART\np\n1,1,1\n";
  struct Row {
    std::string text;
    int line;
    const char* message;
  };
  const std::vector<Row> rows = {
      {"*NODE\n1,0,0,0\n", 1, "starts with *KEYWORD"},
      {"1,0,0\n*KEYWORD\n", 1, "starts with *KEYWORD"},
      {head + "*ELEMENT_SHELL\n1,1,1,2,9\n", 10, "names node 9, which no *NODE defines"},
      {head + "*ELEMENT_SHELL\n1,4,1,2,3\n", 10, "names part 4, which no *PART defines"},
      {head + "*ELEMENT_SHELL\n1,1,1,2\n", 10, "needs at least three nodes"},
      {head + "*ELEMENT_SHELL\n1,1,1,x2,3\n", 10, "node must be an integer, got 'x2'"},
      // Beyond int64 or not a number (found by the fuzzer: converting them was undefined).
      {head + "*ELEMENT_SHELL\n1,1,1,2.2e24,3\n", 10, "node must be an integer, got '2.2e24'"},
      {head + "*ELEMENT_SHELL\n1,1,1,nan,3\n", 10, "node must be an integer, got 'nan'"},
      {head + "*NODE\n4,0,abc,0\n", 10, "*NODE: Y must be a number, got 'abc'"},
      {head + "*NODE\n       5      1.0.0\n", 10, "*NODE: X must be a number"},
      {head + "*NODE\n2,5,5,5\n", 10, "node 2 is defined twice"},
      {head + "*NODE\n-3,5,5,5\n", 10, "NID must be a positive integer"},
      {head + "*PART\nheading only\n*NODE\n", 10, "has no card (PID, SECID, MID) after it"},
      {head + "*PART\nheading at the end\n", 10, "has no card"},
      {head + "*PART\nq\n1,1,1\n", 11, "part 1 is defined twice"},
      {head + "*ELEMENT_SOLID\n7,1\n", 10, "element 7 has no node card after it"},
      {head + "*ELEMENT_SOLID\n7,1,1,2,3\n", 10, "needs nodes N1..N4"},
      {head + "*MAT_RIGID\nsteel,7.8e-6\n", 10, "MID must be an integer, got 'steel'"},
      {head + "*CONSTRAINED_RIGID_BODIES\n1,5\n", 10, "part 5 is not defined by any *PART"},
      {head + "*CONSTRAINED_RIGID_BODIES\n1\n", 10, "needs two part ids"},
      {head + "*INCLUDE\nno_such_file.k\n", 0, "cannot open"},
  };
  for (const Row& row : rows) {
    SCOPED_TRACE(row.text);
    try {
      ParseKeywordDeck(row.text, "bad.k");
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(row.message));
      if (row.line > 0) {
        EXPECT_EQ(e.file(), "bad.k");
        EXPECT_EQ(e.line(), row.line);
      } else {
        EXPECT_THAT(e.file(), HasSubstr("no_such_file.k"));
      }
    }
  }
}

}  // namespace
}  // namespace crashreel
