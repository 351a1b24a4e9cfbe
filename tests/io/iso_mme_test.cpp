// ISO-MME (ISO/TS 13499): codes, the writer and the reader round trip, explicit time, encodings,
// file-name case, zip containers, occupants, film-analysis points, and the bad-input table.
#include "io/iso_mme.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zip.h>

#include <cmath>
#include <fstream>
#include <functional>

#include "sim/kinematics/error.hpp"
#include "tests/io/iso_mme_fixture.hpp"
#include "tests/test_support.hpp"

namespace crashreel {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(IsoCode, DecodesTheParts) {
  const auto c = IsoCode::Parse("11head0000h3acxa");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->code, "11HEAD0000H3ACXA");
  EXPECT_EQ(c->test_object(), '1');
  EXPECT_EQ(c->position(), '1');
  EXPECT_EQ(c->main_location(), "HEAD");
  EXPECT_EQ(c->fine3(), "H3");
  EXPECT_EQ(c->dimension(), "AC");
  EXPECT_EQ(c->direction(), 'X');
  EXPECT_EQ(c->FilterCfc(), 1000);
  EXPECT_EQ(c->Meaning(),
            "vehicle 1, front left, head Hybrid III 50th male, acceleration x, CFC 1000");
  EXPECT_EQ(IsoCode::Parse("11SEBE0000B6FO0D")->Meaning(),
            "vehicle 1, front left, seat belt lap belt outboard, force, CFC 60");
  EXPECT_FALSE(IsoCode::Parse("11HEAD0000H3ACX"));                // 15 characters
  EXPECT_FALSE(IsoCode::Parse("11HEAD0000H3AC-A"));               // not a code character
  EXPECT_EQ(IsoCode::Parse("11HEAD0000H3ACXP")->FilterCfc(), 0);  // only anti-aliasing
  EXPECT_EQ(IsoCode::Parse("11HEAD0000H3ACXS")->FilterCfc(), -1);
  EXPECT_EQ(IsoCode::Parse("S0SLED000000ACXD")->Meaning(), "sled, sled, acceleration x, CFC 60");
}

TEST(IsoCode, CrashreelNamesBothWays) {
  // Each name crashreel gives, the code the writer makes for it, and back.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"head_ax", "11HEAD0000HAACX0"},
      {"head_ar", "11HEAD0000HAACR0"},
      {"chest_az", "11CHST0000HAACZ0"},
      {"pelvis_az", "11PELV0000HAACZ0"},
      {"thoracic_spine_ax", "11THSP0000HAACX0"},
      {"lumbar_fz", "11LUSP0000HAFOZ0"},
      {"lumbar_fx", "11LUSP0000HAFOX0"},
      {"lumbar_my", "11LUSP0000HAMOY0"},
      {"neck_upper_fz", "11NECKUP00HAFOZ0"},
      {"neck_lower_my", "11NECKLO00HAMOY0"},
      {"femur_left_fz", "11FEMRLE00HAFOZ0"},
      {"femur_right_fz", "11FEMRRI00HAFOZ0"},
      {"tibia_left_upper_mx", "11TIBILEUPHAMOX0"},
      {"torso_strap", "11SEBE0000B3FO00"},
      {"torso_strap_left", "11SEBELE00B3FO00"},
      {"lap_belt", "11SEBE0000B6FO00"},
      {"lap_belt_inboard", "11SEBE0000B5FO00"},
      {"seat_az", "11SEAT000000ACZ0"},
      {"sled_ax", "10SLED000000ACX0"},
      {"chest_deflection", "11CHST0000HADSX0"},
      {"head_avy", "11HEAD0000HAAVY0"}};
  for (const auto& [name, code] : cases) {
    EXPECT_EQ(IsoCodeOf(name, '1', '1', "HA", '0').value_or("none"), code) << name;
    EXPECT_EQ(CrashreelNameOf(*IsoCode::Parse(code)).value_or("none"), name) << code;
  }
  // Head CG written as fine location 1 "CG" (as some labs do) is still the head.
  EXPECT_EQ(CrashreelNameOf(*IsoCode::Parse("11HEADCG0000ACXP")).value_or(""), "head_ax");
  // No crashreel name: contact forces, and directions with a sign that is not SAE J211.
  EXPECT_FALSE(IsoCodeOf("seat_pan_pelvis_buttock_force", '1', '1', "HA", '0'));
  EXPECT_FALSE(IsoCodeOf("lumbar_compression", '1', '1', "HA", '0'));
  EXPECT_FALSE(CrashreelNameOf(*IsoCode::Parse("11HEAD0000H3AC1A")));
}

// A written fixture: the folder and the run that was written.
struct Written {
  fs::path folder, mme;
  crashreel::Run run;
};

Written WriteFixture(const std::string& scratch, crashreel::Run run = test::SledTestRun()) {
  Written w;
  w.folder = test::ScratchDir(scratch) / "sled-test-1";
  w.run = run;
  IsoMmeHeader h;
  h.title = run.title;
  h.comments = {"fixture written by crashreel's tests"};
  w.mme = WriteIsoMme(run, w.folder, h);
  return w;
}

TEST(IsoMme, WriterThenReaderRoundTrip) {
  const Written w = WriteFixture("roundtrip");
  EXPECT_EQ(w.mme, w.folder / "sled_test_1.mme");
  EXPECT_TRUE(fs::exists(w.folder / "Channel" / "sled_test_1.chn"));
  EXPECT_TRUE(fs::exists(w.folder / "Channel" / "sled_test_1.008"));
  // The standard's header names, padded to column 28, CRLF.
  const std::string mme = test::Slurp(w.mme);
  EXPECT_THAT(mme, StartsWith("Data format edition number  :1.6\r\n"));
  EXPECT_THAT(mme, HasSubstr("Title                       :sled test 1\r\n"));
  const std::string ch = test::Slurp(w.folder / "Channel" / "sled_test_1.001");
  EXPECT_THAT(ch, HasSubstr("Reference channel           :implicit\r\n"));
  EXPECT_THAT(ch, HasSubstr("Sampling interval           :0.0001\r\n"));
  EXPECT_THAT(ch, HasSubstr("Unit                        :g\r\n"));

  for (const fs::path& input : {w.mme, w.folder}) {
    const crashreel::Run r = ReadIsoMme(input);
    EXPECT_EQ(r.title, "sled test 1");
    ASSERT_EQ(r.channels.size(), w.run.channels.size());
    const std::vector<std::string> names = {"head_ax",   "head_ay",   "head_az",     "chest_ax",
                                            "pelvis_az", "lumbar_fz", "torso_strap", "lap_belt"};
    for (std::size_t i = 0; i < names.size(); ++i) {
      const Channel& c = r.channels[i];
      const Channel& o = w.run.channels[i];
      EXPECT_EQ(c.name, names[i]);
      EXPECT_EQ(c.code, o.code);
      EXPECT_EQ(c.quantity, o.quantity);
      EXPECT_EQ(c.cfc, 0);
      EXPECT_EQ(c.description, o.description);
      EXPECT_THAT(c.source, HasSubstr("sled_test_1.00" + std::to_string(i + 1)));
      ASSERT_EQ(c.values.size(), o.values.size());
      for (std::size_t k = 0; k < c.values.size(); ++k) {
        EXPECT_NEAR(c.values[k], o.values[k], 1e-12 * (1 + std::abs(o.values[k])));
        EXPECT_NEAR(c.times()[k], o.times()[k], 1e-12);
      }
    }
    EXPECT_EQ(r.channels[0].unit_of_origin, "g");
    EXPECT_EQ(r.channels[5].unit_of_origin, "N");
    EXPECT_DOUBLE_EQ(r.channels[0].time->interval, 1e-4);
    // One time base for the channels sampled alike.
    EXPECT_EQ(r.channels[0].time, r.channels[7].time);
  }
}

TEST(IsoMme, ReadsTheTestStructure) {
  const Written w = WriteFixture("structure");
  const IsoMmeTest t = ReadIsoMmeTest(w.folder);
  EXPECT_EQ(t.name, "sled_test_1");
  EXPECT_EQ(t.Title(), "sled test 1");
  ASSERT_EQ(t.channels.size(), 8u);
  EXPECT_EQ(t.channels[6].number, 7);
  EXPECT_EQ(t.channels[6].code->code, "11SEBE0000B3FO00");
  EXPECT_EQ(t.channels[6].samples, 1001u);
  EXPECT_EQ(t.channels[6].time_text, "implicit");
  EXPECT_EQ(t.mme.Value("Comments").value_or(""), "fixture written by crashreel's tests");
  EXPECT_EQ(t.mme.Value("Date of the test"), std::nullopt);  // NOVALUE
  const auto occupants = Occupants(t);
  ASSERT_EQ(occupants.size(), 1u);
  EXPECT_EQ(occupants[0].Describe(),
            "object 1 seat 1 (FAA Hybrid II 50th male: HEAD, CHST, PELV, LUSP)");
}

std::string Read(const fs::path& p) { return test::Slurp(p); }
void Write(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary);
  f << s;
}
void Replace(const fs::path& p, const std::string& from, const std::string& to) {
  std::string s = Read(p);
  const auto at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from << " in " << p;
  s.replace(at, from.size(), to);
  Write(p, s);
}
std::string Header(const std::string& name, const std::string& value) {
  std::string n = name;
  n.resize(28, ' ');
  return n + ":" + value + "\r\n";
}

// Adds channel 009, a time channel in ms, and makes channel 001 take its time from it.
void AddExplicitTime(const Written& w, const std::function<double(int)>& time_ms) {
  const fs::path ch = w.folder / "Channel";
  Replace(ch / "sled_test_1.chn", Header("Number of channels", "8"),
          Header("Number of channels", "9"));
  std::string chn = Read(ch / "sled_test_1.chn");
  chn += Header("Name of channel 009", "11TIRS000000TI0P / time");
  Write(ch / "sled_test_1.chn", chn);
  std::string t = Header("Channel code", "11TIRS000000TI0P") + Header("Unit", "ms") +
                  Header("Reference channel", "implicit") + Header("Time of first sample", "0") +
                  Header("Sampling interval", "1") + Header("Number of samples", "1001");
  for (int k = 0; k < 1001; ++k) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g\r\n", time_ms(k));
    t += b;
  }
  Write(ch / "sled_test_1.009", t);
  Replace(ch / "sled_test_1.001", Header("Reference channel", "implicit"),
          Header("Reference channel", "explicit"));
  Replace(ch / "sled_test_1.001", Header("Reference channel name", "NOVALUE"),
          Header("Reference channel name", "11TIRS000000TI0P"));
}

TEST(IsoMme, ExplicitTimeFromAnotherChannel) {
  const Written w = WriteFixture("explicit");
  // Non-uniform times: 0, 0.1, 0.3, 0.6 ... ms (the channel's own implicit lines are ignored).
  AddExplicitTime(w, [](int k) { return 0.05 * k * (k + 1); });
  const IsoMmeTest t = ReadIsoMmeTest(w.folder);
  EXPECT_EQ(t.channels[0].time_text, "explicit: 009");
  const crashreel::Run r = ToRun(t);
  ASSERT_EQ(r.channels.size(), 8u);  // the time channel is a time base only
  const Channel* head = r.FindChannel("head_ax");
  ASSERT_TRUE(head);
  EXPECT_DOUBLE_EQ(head->times()[3], 0.6e-3);
  EXPECT_EQ(head->time->interval, 0);
  EXPECT_DOUBLE_EQ(r.FindChannel("head_ay")->time->interval, 1e-4);
}

TEST(IsoMme, UpperCaseNamesLfAndLatin1) {
  const Written w = WriteFixture("case");
  const fs::path ch = w.folder / "Channel";
  // ISO-8859-1 "µ" (0xB5) in a description, LF only, upper-case names.
  Replace(ch / "sled_test_1.001", "Head X acceleration", "Head X acceleration \xB5");
  for (const auto& e : fs::directory_iterator(ch)) {
    std::string s = Read(e.path());
    std::string lf;
    for (char c : s)
      if (c != '\r') lf += c;
    Write(e.path(), lf);
    std::string upper = e.path().filename().string();
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    fs::rename(e.path(), ch / upper);
  }
  fs::rename(ch, w.folder / "CHANNEL");
  fs::rename(w.mme, w.folder / "SLED_TEST_1.MME");
  const crashreel::Run r = ReadIsoMme(w.folder / "SLED_TEST_1.MME");
  ASSERT_EQ(r.channels.size(), 8u);
  EXPECT_EQ(r.channels[0].description, "Head X acceleration \xC2\xB5");  // UTF-8 now
  EXPECT_EQ(r.channels[0].name, "head_ax");
}

void ZipFolder(const fs::path& folder, const fs::path& zip_path) {
  zipFile z = zipOpen64(zip_path.string().c_str(), 0);
  ASSERT_TRUE(z);
  for (const auto& e : fs::recursive_directory_iterator(folder)) {
    if (!e.is_regular_file()) continue;
    const std::string name =
        folder.filename().string() + "/" + fs::relative(e.path(), folder).generic_string();
    const std::string data = Read(e.path());
    zip_fileinfo info{};
    ASSERT_EQ(zipOpenNewFileInZip64(z, name.c_str(), &info, nullptr, 0, nullptr, 0, nullptr,
                                    Z_DEFLATED, Z_DEFAULT_COMPRESSION, 1),
              ZIP_OK);
    ASSERT_EQ(zipWriteInFileInZip(z, data.data(), static_cast<unsigned>(data.size())), ZIP_OK);
    zipCloseFileInZip(z);
  }
  zipClose(z, nullptr);
}

TEST(IsoMme, ReadsAZipOfTheFolder) {
  const Written w = WriteFixture("zip");
  const fs::path zip = w.folder.parent_path() / "sled-test-1.zip";
  ZipFolder(w.folder, zip);
  const crashreel::Run from_zip = ReadIsoMme(zip);
  const crashreel::Run from_folder = ReadIsoMme(w.folder);
  ASSERT_EQ(from_zip.channels.size(), from_folder.channels.size());
  for (std::size_t i = 0; i < from_zip.channels.size(); ++i) {
    EXPECT_EQ(from_zip.channels[i].name, from_folder.channels[i].name);
    EXPECT_EQ(from_zip.channels[i].values, from_folder.channels[i].values);
  }
  EXPECT_THAT(from_zip.channels[0].source, HasSubstr("sled-test-1.zip:sled-test-1/Channel/"));
  // A damaged archive: cut in half.
  std::string bytes = Read(zip);
  Write(zip, bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(ReadIsoMme(zip), Error);
}

TEST(IsoMme, OccupantsAreChosenOrListed) {
  crashreel::Run run = test::SledTestRun();
  // A second occupant at seat 3 (front right).
  Channel other = run.channels[0];
  other.code = other.name = "13HEAD0000HAACX0";
  for (double& v : other.values) v *= 2;
  run.channels.push_back(other);
  const Written w = WriteFixture("occupants", run);
  try {
    ReadIsoMme(w.folder);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("2 occupants; choose one with --object N --seat P"));
    EXPECT_THAT(e.what(), HasSubstr("object 1 seat 1 (FAA Hybrid II 50th male: HEAD, CHST"));
    EXPECT_THAT(e.what(), HasSubstr("object 1 seat 3 (FAA Hybrid II 50th male: HEAD)"));
  }
  IsoMmeOptions o;
  o.position = '3';
  const crashreel::Run r = ReadIsoMme(w.folder, o);
  const Channel* head = r.FindChannel("head_ax");
  ASSERT_TRUE(head);
  EXPECT_EQ(head->code, "13HEAD0000HAACX0");
  // Seat 1's channels keep their codes as names, and belts go with their seat.
  EXPECT_TRUE(r.FindChannel("11HEAD0000HAACX0"));
  EXPECT_FALSE(r.FindChannel("lap_belt"));
  o.position = '5';
  EXPECT_THROW(ReadIsoMme(w.folder, o), Error);
}

TEST(IsoMme, FilmAnalysisDisplacementsArePoints) {
  crashreel::Run run = test::SledTestRun();
  const auto time = run.channels[0].time;
  for (const char* axis : {"X", "Y", "Z"}) {
    const std::string code = std::string("11HEAD0000HADS") + axis + "V";
    run.channels.push_back(test::CodedChannel(
        code, Quantity::kLength, time, [axis](double t) { return (axis[0] - 'X' + 1) * 0.1 * t; }));
  }
  const Written w = WriteFixture("film", run);
  const crashreel::Run r = ReadIsoMme(w.folder);
  EXPECT_EQ(r.channels.size(), 8u);
  ASSERT_EQ(r.points.size(), 1u);
  EXPECT_EQ(r.points[0].name, "11HEAD0000HA");
  EXPECT_NEAR(r.points[0].positions[1000].x(), 0.1 * 0.09, 1e-12);
  EXPECT_NEAR(r.points[0].positions[1000].z(), 0.3 * 0.09, 1e-12);
}

TEST(IsoMme, NovalueSamplesAreGaps) {
  const Written w = WriteFixture("novalue");
  const fs::path f = w.folder / "Channel" / "sled_test_1.002";
  std::string s = Read(f);
  const auto at = s.rfind("\r\n0\r\n");
  ASSERT_NE(at, std::string::npos);
  s.replace(at, 5, "\r\nNOVALUE\r\n");
  Write(f, s);
  const crashreel::Run r = ReadIsoMme(w.folder);
  EXPECT_TRUE(std::isnan(r.FindChannel("head_ay")->values.back()));
}

TEST(IsoMme, DimensionsCrashreelDoesNotHoldAreListedNotRead) {
  crashreel::Run run = test::SledTestRun();
  run.channels.push_back(test::CodedChannel("11AIRB000000VO00", Quantity::kDimensionless,
                                            run.channels[0].time, [](double) { return 1.0; }));
  const Written w = WriteFixture("voltage", run);
  Replace(w.folder / "Channel/sled_test_1.009", Header("Unit", "1"), Header("Unit", "V"));
  const IsoMmeTest t = ReadIsoMmeTest(w.folder);
  ASSERT_EQ(t.channels.size(), 9u);
  EXPECT_EQ(t.channels[8].time_text, "not read (voltage)");
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_THAT(t.warnings[0], HasSubstr("sled_test_1.009:16: voltage in 'V' is not a quantity"));
  EXPECT_EQ(ToRun(t).channels.size(), 8u);
}

TEST(IsoMme, WriterRefusesWhatItCannotWrite) {
  crashreel::Run run = test::SledTestRun();
  run.channels[1].time = TimeBase::Of({0, 1e-4, 3e-4});
  run.channels[1].values = {0, 0, 0};
  const fs::path dir = test::ScratchDir("writer_refuses") / "out";
  EXPECT_THROW(WriteIsoMme(run, dir, {}), Error);
  EXPECT_FALSE(fs::exists(dir));  // nothing half-written
  for (const auto& e : fs::directory_iterator(dir.parent_path()))
    ADD_FAILURE() << "left behind: " << e.path();
}

// The bad-input table: a change to a written fixture -> the message (with file and line).
struct BadInput {
  const char* name;
  std::function<void(const Written&)> mutate;
  const char* file;  // expected in the message: file name and ":line" if known
  const char* message;
};

std::string Ch(int n) { return "Channel/sled_test_1.00" + std::to_string(n); }

void DropLastLines(const fs::path& p, int n) {
  std::string s = Read(p);
  for (int k = 0; k <= n; ++k) s.erase(s.rfind("\r\n"));
  Write(p, s + "\r\n");
}

const std::vector<BadInput>& BadInputs() {
  static const std::vector<BadInput> rows = {
      {"truncated_channel", [](const Written& w) { DropLastLines(w.folder / Ch(2), 5); },
       "sled_test_1.002:1019:",
       "'Number of samples' says 1001 but the file has 996 values (truncated?)"},
      // Found by the iso_mme_channel fuzzer: a count beyond size_t was cast to it (UB).
      {"sample_count_beyond_any_size",
       [](const Written& w) {
         Replace(w.folder / Ch(2), Header("Number of samples", "1001"),
                 Header("Number of samples", "2E+40"));
       },
       "sled_test_1.002:1024:",
       "'Number of samples' says 2E+40 but the file has 1001 values (truncated?)"},
      {"count_disagrees_with_names",
       [](const Written& w) {
         Replace(w.folder / "Channel/sled_test_1.chn", Header("Number of channels", "8"),
                 Header("Number of channels", "9"));
       },
       "sled_test_1.chn:2:", "'Number of channels' says 9 but 8 'Name of channel' lines follow"},
      {"file_not_listed",
       [](const Written& w) {
         fs::copy_file(w.folder / Ch(1), w.folder / "Channel/sled_test_1.009");
       },
       "sled_test_1.009:",
       "a channel file that sled_test_1.chn does not list (it lists 8 channels)"},
      {"listed_channel_without_file", [](const Written& w) { fs::remove(w.folder / Ch(4)); },
       "sled_test_1.chn:", "channel 004 (11CHST0000HAACX0) has no file sled_test_1.004"},
      {"non_monotonic_explicit_time",
       [](const Written& w) { AddExplicitTime(w, [](int k) { return k == 500 ? 0.0 : 0.1 * k; }); },
       "sled_test_1.009:507:", "time does not increase (sample 501)"},
      {"novalue_in_time_channel",
       [](const Written& w) {
         AddExplicitTime(w, [](int k) { return k == 3 ? std::nan("") : 0.1 * k; });
         Replace(w.folder / "Channel/sled_test_1.009", "nan\r\n", "NOVALUE\r\n");
       },
       "sled_test_1.009:10:", "NOVALUE in a time channel (a time is required)"},
      {"unknown_unit",
       [](const Written& w) {
         Replace(w.folder / Ch(6), Header("Unit", "N"), Header("Unit", "furlong"));
       },
       "sled_test_1.006:16:", "unit 'furlong' not understood"},
      {"unit_against_dimension",
       [](const Written& w) {
         Replace(w.folder / Ch(1), Header("Unit", "g"), Header("Unit", "N"));
       },
       "sled_test_1.001:16:",
       "unit 'N' measures force, but the code's dimension AC is acceleration"},
      {"novalue_sampling_interval",
       [](const Written& w) {
         Replace(w.folder / Ch(3), Header("Sampling interval", "0.0001"),
                 Header("Sampling interval", "NOVALUE"));
       },
       "sled_test_1.003:20:", "'Sampling interval' is NOVALUE; a number is required"},
      {"missing_time_of_first_sample",
       [](const Written& w) {
         Replace(w.folder / Ch(3), Header("Time of first sample", "-0.01"), "");
       },
       "sled_test_1.003:", "no 'Time of first sample' line"},
      {"not_a_number",
       [](const Written& w) {
         std::string s = Read(w.folder / Ch(5));
         s.replace(s.rfind("\r\n0\r\n"), 5, "\r\n0,5\r\n");
         Write(w.folder / Ch(5), s);
       },
       "sled_test_1.005:", "not a number: '0,5'"},
      {"bad_code",
       [](const Written& w) {
         Replace(w.folder / "Channel/sled_test_1.chn", "11PELV0000HAACZ0 /", "11PELV0000HAAC /");
       },
       "sled_test_1.chn:7:", "'11PELV0000HAAC' is not a 16-character ISO/TS 13499 channel code"},
      {"mme_line_without_colon",
       [](const Written& w) {
         std::string s = Read(w.mme);
         Write(w.mme, s + "just some words\r\n");
       },
       "sled_test_1.mme:11:", "expected 'Name :value', got 'just some words'"},
      {"bad_frequency_class",
       [](const Written& w) {
         Replace(w.folder / Ch(2), Header("Channel frequency class", "NOVALUE"),
                 Header("Channel frequency class", "123"));
       },
       "sled_test_1.002:15:", "'Channel frequency class' must be 60, 180, 600, 1000 or NOVALUE"},
      {"reference_channel_unknown",
       [](const Written& w) {
         Replace(w.folder / Ch(1), Header("Reference channel", "implicit"),
                 Header("Reference channel", "explicit"));
       },
       "sled_test_1.001:18:", "explicit time needs a 'Reference channel name'"},
      {"no_chn", [](const Written& w) { fs::remove(w.folder / "Channel/sled_test_1.chn"); },
       "sled_test_1.mme:", "no Channel/sled_test_1.chn beside it"},
  };
  return rows;
}

class IsoMmeBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(IsoMmeBadInput, NamesFileLineAndProblem) {
  const BadInput& row = GetParam();
  const Written w = WriteFixture(std::string("bad_") + row.name);
  row.mutate(w);
  try {
    ReadIsoMme(w.folder);
    FAIL() << "no error for " << row.name;
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(row.file)) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(row.message)) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Table, IsoMmeBadInput, ::testing::ValuesIn(BadInputs()),
                         [](const auto& row) { return std::string(row.param.name); });

TEST(IsoMme, NotATest) {
  const fs::path dir = test::ScratchDir("not_a_test");
  EXPECT_THAT([&] { ReadIsoMme(dir); }, ::testing::ThrowsMessage<Error>(HasSubstr("no .mme file")));
  EXPECT_THROW(ReadIsoMme(dir / "absent.mme"), Error);
  EXPECT_FALSE(LooksLikeIsoMme(dir));
  EXPECT_TRUE(LooksLikeIsoMme("x.MME"));
  EXPECT_FALSE(LooksLikeIsoMme("channels.csv"));
}

}  // namespace
}  // namespace crashreel
