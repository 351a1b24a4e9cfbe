#include "tests/fuzz/targets.hpp"

#include <fstream>
#include <system_error>

#include "io/binout.hpp"
#include "io/c3d.hpp"
#include "io/channels_csv.hpp"
#include "io/csv_map.hpp"
#include "io/internal/dxf_scan.hpp"
#include "io/iso_mme.hpp"
#include "io/lsda.hpp"
#include "io/lsdyna_ascii.hpp"
#include "io/lsdyna_deck.hpp"
#include "io/opensim_model.hpp"
#include "io/opensim_storage.hpp"
#include "io/padding_csv.hpp"
#include "io/pose_csv.hpp"
#include "io/scene.hpp"
#include "io/sim_config.hpp"
#include "io/trc.hpp"
#include "io/vtp.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel::fuzz {
namespace {

namespace fs = std::filesystem;
using Dir = const fs::path&;

// The input as a file beside the scratch fixtures, for the readers that take a path.
fs::path Input(std::string_view data, Dir dir) {
  const fs::path path = dir / "input.yaml";
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(data.data(), data.size());
  return path;
}

// An ISO-MME test whose one channel file is the input (the .mme and .chn fixed), read whole.
void ReadIsoMmeChannel(std::string_view data, Dir dir) {
  const fs::path test = dir / "iso-mme";
  fs::create_directories(test / "Channel");
  std::ofstream(test / "t.mme", std::ios::binary | std::ios::trunc)
      << "Data format edition number  :1.6\r\nTitle                       :fuzz\r\n";
  std::ofstream(test / "Channel" / "t.chn", std::ios::binary | std::ios::trunc)
      << "Number of channels          :1\r\n"
         "Name of channel 001         :11HEAD0000H3ACXA / head x\r\n";
  std::ofstream(test / "Channel" / "t.001", std::ios::binary | std::ios::trunc)
      .write(data.data(), static_cast<std::streamsize>(data.size()));
  (void)ReadIsoMme(test);
}

void ScanDxf(std::string_view data) {
  const internal::DxfScan scan = internal::ScanDxf(data);
  (void)internal::DoublePolylineVertices(data, scan);
  (void)internal::DroppedSummary(scan);
}

// A CSV through both shipped mapping files (a MADYMO-style wide export, crashreel's own long
// pose file); each may refuse it.
void ReadMapped(std::string_view data) {
  static const fs::path maps = fs::path(CRASHREEL_SOURCE_DIR) / "assets" / "maps";
  static const CsvMap madymo = ReadCsvMap(maps / "madymo-style.map.yaml");
  static const CsvMap own = ReadCsvMap(maps / "crashreel-poses.map.yaml");
  for (const CsvMap* map : {&madymo, &own}) {
    try {
      (void)ParseMappedCsv(data, "fuzz.csv", *map);
    } catch (const Error&) {
    }
  }
}

// A mapping file, and when it parses, a small CSV through it (columns by name or number).
void ReadMap(std::string_view data) {
  const CsvMap map = ParseCsvMap(data, "fuzz.map.yaml");
  (void)ParseMappedCsv(
      "t,x,y,z,a,b,c,d,e,f,g,h,i,j,k,l,Body\n0,1,2,3,0.1,0.2,0.3,0,0,1,0,1,0,-1,0,0,head\n"
      "1,1,2,3,0.1,0.2,0.3,0,0,1,0,1,0,-1,0,0,head\n",
      "fuzz.csv", map);
}

void OsimModelInput(std::string_view data, Dir dir) {
  const OsimModel model = ParseOsimModel(data, dir / "fuzz.osim");
  std::vector<Pose> poses;
  model.BodyPoses(model.tree.DefaultValues(), &poses);
  (void)MissingGeometryWarnings(model);
}

// Tables of coordinates go through the shipped example model (read once).
void StorageInput(std::string_view data, Dir) {
  static const OsimModel model = ReadOsimModel(fs::path(CRASHREEL_SOURCE_DIR) / "assets" /
                                               "opensim" / "seated_upper_body.osim");
  const StorageTable table = ParseStorage(data, "fuzz.sto");
  (void)RunFromStorage(table, &model);
}

void VtpInput(std::string_view data, Dir) {
  const VtpData vtp = ParseVtp(data, "fuzz.vtp");
  (void)VtpGeometry(vtp, "fuzz.vtp", 1.0);
}

// LS-DYNA: the history read, then its Run (which checks times and rotations).
void NodoutInput(std::string_view data, Dir) {
  (void)LsDynaRun(ParseNodout(data, "nodout"), LsDynaUnits{}, "nodout");
}
void RbdoutInput(std::string_view data, Dir) {
  (void)LsDynaRun(ParseRbdout(data, "rbdout"), LsDynaUnits{}, "rbdout");
}
// A binout: every variable of the LSDA file read, then the file through the binout reader
// (nodout, rbdout) and its summary.
void BinoutInput(std::string_view data, Dir dir) {
  const LsdaFile f = LsdaFile::FromBytes(std::string(data), "binout");
  for (const auto& [d, vars] : f.directories())
    for (const auto& [name, v] : vars)
      if (v.type == LsdaType::kI1 || v.type == LsdaType::kU1)
        (void)f.Text(d, name);
      else
        (void)f.Numbers(d, name);
  const fs::path path = dir / "binout";
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(data.data(), data.size());
  (void)ReadBinoutContents(path);
  (void)LsDynaRun(ReadBinout(path), LsDynaUnits{}, "binout");
}

// A keyword deck: read, then every part's surface.
void KeywordDeckInput(std::string_view data, Dir) {
  const KeywordDeck deck = ParseKeywordDeck(data, "fuzz.k");
  for (const DeckPart& p : deck.parts) (void)PartMesh(deck, p.id, 0.001);
}

// One row per reader of untrusted text: name, seeds, the call. A new importer adds its row.
constexpr Target kTargets[] = {
    {"pose_csv", "assets/postures assets/runs/provisional/sled.csv tests/fuzz/seeds/pose_csv",
     [](std::string_view d, Dir) { (void)ParsePoseCsv(d, "fuzz.csv"); }},
    {"channels_csv", "tests/fuzz/seeds/channels_csv",
     [](std::string_view d, Dir) { (void)ParseChannelsCsv(d, "fuzz.csv"); }},
    {"padding_csv", "tests/fuzz/seeds/padding_csv",
     [](std::string_view d, Dir) { (void)ParsePaddingCsv(d, "fuzz.csv"); }},
    {"scene_yaml", "assets/scenes assets/runs/provisional/scene.yaml tests/fuzz/seeds/scene_yaml",
     [](std::string_view d, Dir dir) { (void)LoadScene(Input(d, dir)); }},
    {"occupant_yaml", "assets/occupants/50th-male/occupant.yaml tests/fuzz/seeds/occupant_yaml",
     [](std::string_view d, Dir dir) { (void)LoadOccupant(Input(d, dir)); }},
    {"camera_script", "assets/cameras tests/fuzz/seeds/camera_script",
     [](std::string_view d, Dir dir) { (void)LoadCameraScript(Input(d, dir), 0.0254); }},
    {"sim_config", "assets/runs tests/fuzz/seeds/sim_config",
     [](std::string_view d, Dir dir) { (void)ParseSimConfig(std::string(d), Input(d, dir)); }},
    {"dxf_scan", "tests/data/geometry tests/fuzz/seeds/dxf_scan",
     [](std::string_view d, Dir) { ScanDxf(d); }},
    {"iso_mme_channel", "tests/fuzz/seeds/iso_mme_channel",
     [](std::string_view d, Dir dir) { ReadIsoMmeChannel(d, dir); }},
    {"c3d", "tests/fuzz/seeds/c3d", [](std::string_view d, Dir) { (void)ParseC3d(d, "fuzz.c3d"); }},
    {"trc", "tests/fuzz/seeds/trc", [](std::string_view d, Dir) { (void)ParseTrc(d, "fuzz.trc"); }},
    {"csv_map", "assets/maps tests/fuzz/seeds/csv_map",
     [](std::string_view d, Dir) { ReadMap(d); }},
    {"mapped_csv", "tests/fuzz/seeds/mapped_csv assets/runs/provisional/sled.csv",
     [](std::string_view d, Dir) { ReadMapped(d); }},
    {"osim", "assets/opensim/seated_upper_body.osim tests/fuzz/seeds/osim", OsimModelInput},
    {"opensim_storage", "assets/opensim/forward_throw.mot tests/fuzz/seeds/opensim_storage",
     StorageInput},
    {"vtp", "assets/opensim/Geometry tests/fuzz/seeds/vtp", VtpInput},
    {"nodout", "tests/fuzz/seeds/nodout", NodoutInput},
    {"rbdout", "tests/fuzz/seeds/rbdout", RbdoutInput},
    {"binout", "tests/fuzz/seeds/binout", BinoutInput},
    {"keyword_deck", "tests/fuzz/seeds/keyword_deck", KeywordDeckInput},
};

void Link(const fs::path& target, const fs::path& link) {
  std::error_code ec;
  fs::remove(link, ec);
  fs::create_directory_symlink(target, link);
}

void Write(const fs::path& path, std::string_view text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

}  // namespace

std::span<const Target> Targets() { return kTargets; }

const Target* FindTarget(std::string_view name) {
  for (const Target& t : kTargets)
    if (t.name == name) return &t;
  return nullptr;
}

fs::path PrepareScratch(const fs::path& root) {
  const fs::path assets = fs::path(CRASHREEL_SOURCE_DIR) / "assets";
  const fs::path dir = root / "a" / "b";
  fs::create_directories(dir);
  // assets/scenes/*.yaml name ../postures, ../occupants, ../seats; the provisional run's scene
  // ../../occupants, ../../seats; the occupant YAML obj/ and dxf/.
  Link(assets / "postures", root / "a" / "postures");
  for (const fs::path& base : {root, root / "a"}) {
    Link(assets / "occupants", base / "occupants");
    Link(assets / "seats", base / "seats");
  }
  Link(assets / "occupants" / "50th-male" / "obj", dir / "obj");
  Link(assets / "occupants" / "50th-male" / "dxf", dir / "dxf");
  for (const char* name : {"poses.csv", "sled.csv"}) {
    std::error_code ec;
    fs::remove(dir / name, ec);
    fs::create_symlink(assets / "runs" / "provisional" / name, dir / name);
  }
  std::error_code ec;
  fs::remove(dir / "seated.csv", ec);
  fs::create_symlink(assets / "postures" / "seated.csv", dir / "seated.csv");
  Write(dir / "pulse.csv", "time_ms,decel_g\n0,0\n50,16\n100,0\n");
  Write(dir / "box.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  Write(dir / "occupant.yaml", "units: in\nsegments:\n  head: { geometry: box.obj }\n");
  return dir;
}

void RunOne(const Target& target, std::string_view data, const fs::path& dir) {
  try {
    target.read(data, dir);
  } catch (const Error&) {
    // Refused with a message: what bad input must get.
  }
}

}  // namespace crashreel::fuzz
