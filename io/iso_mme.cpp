#include "io/iso_mme.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <unzip.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <system_error>
#include <thread>

#include "sim/kinematics/error.hpp"

namespace crashreel {
namespace {

namespace fs = std::filesystem;

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool IEquals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool IsNoValue(std::string_view v) { return IEquals(Trim(v), "NOVALUE"); }

// ------------------------------------------------------------------------------------------
// Where the files come from: a folder or a zip archive. Paths inside are relative, '/'-joined.

class TestFiles {
 public:
  virtual ~TestFiles() = default;
  /// Every file, relative to the archive or folder root.
  virtual const std::vector<std::string>& List() const = 0;
  virtual std::string Read(const std::string& relative) const = 0;
  /// Calls `use` with the file's bytes (a folder's files are mapped, not copied).
  virtual void WithBytes(const std::string& relative,
                         const std::function<void(std::string_view)>& use) const {
    const std::string bytes = Read(relative);
    use(bytes);
  }
  virtual std::string Label(const std::string& relative) const = 0;
};

class FolderFiles : public TestFiles {
 public:
  explicit FolderFiles(fs::path root) : root_(std::move(root)) {
    std::error_code ec;
    // The test folder and its subfolders one level down (Channel/, and the others the
    // standard has: Diagram/, Movie/ ... which are listed and ignored).
    for (const auto& e : fs::directory_iterator(root_, ec)) {
      const std::string name = e.path().filename().string();
      if (e.is_regular_file(ec)) {
        files_.push_back(name);
      } else if (e.is_directory(ec)) {
        for (const auto& f : fs::directory_iterator(e.path(), ec))
          if (f.is_regular_file(ec)) files_.push_back(name + "/" + f.path().filename().string());
      }
    }
    if (ec) throw Error(root_.string(), 0, "cannot list the test folder: " + ec.message());
    std::sort(files_.begin(), files_.end());
  }
  const std::vector<std::string>& List() const override { return files_; }
  std::string Read(const std::string& relative) const override {
    const fs::path p = root_ / relative;
    std::ifstream f(p, std::ios::binary);
    if (!f) throw Error(p.string(), 0, "cannot open");
    std::string data;
    f.seekg(0, std::ios::end);
    const auto size = f.tellg();
    if (size < 0) throw Error(p.string(), 0, "cannot read");
    data.resize(static_cast<std::size_t>(size));
    f.seekg(0);
    f.read(data.data(), size);
    if (!f) throw Error(p.string(), 0, "cannot read");
    return data;
  }
  void WithBytes(const std::string& relative,
                 const std::function<void(std::string_view)>& use) const override {
    const fs::path p = root_ / relative;
    const int fd = ::open(p.c_str(), O_RDONLY);
    if (fd < 0) throw Error(p.string(), 0, "cannot open");
    struct stat st;
    if (::fstat(fd, &st) != 0) {
      ::close(fd);
      throw Error(p.string(), 0, "cannot read");
    }
    const auto size = static_cast<std::size_t>(st.st_size);
    if (size == 0) {
      ::close(fd);
      use({});
      return;
    }
    void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    ::close(fd);
    if (map == MAP_FAILED) {
      use(Read(relative));  // not mappable (a pipe, a special file): read it
      return;
    }
    struct Unmap {
      void* p;
      std::size_t n;
      ~Unmap() { ::munmap(p, n); }
    } unmap{map, size};
    use(std::string_view(static_cast<const char*>(map), size));
  }
  std::string Label(const std::string& relative) const override {
    return (root_ / relative).string();
  }

 private:
  fs::path root_;
  std::vector<std::string> files_;
};

// A .zip through minizip. Entries larger than this are refused (a test of 100 channels of
// 100k samples is about 130 MB in all, one channel 1.3 MB).
constexpr std::uint64_t kMaxZipEntry = 1ull << 30;

class ZipFiles : public TestFiles {
 public:
  explicit ZipFiles(const fs::path& zip) : zip_(zip.string()) {
    file_ = unzOpen64(zip_.c_str());
    if (!file_) throw Error(zip_, 0, "not a readable zip archive");
    for (int r = unzGoToFirstFile(file_); r == UNZ_OK; r = unzGoToNextFile(file_)) {
      unz_file_info64 info;
      char name[1024];
      if (unzGetCurrentFileInfo64(file_, &info, name, sizeof name, nullptr, 0, nullptr, 0) !=
          UNZ_OK)
        Fail("a damaged entry in the central directory");
      std::string n = name;
      if (!n.empty() && n.back() != '/') files_.push_back(n);
    }
    std::sort(files_.begin(), files_.end());
  }
  ~ZipFiles() override { unzClose(file_); }
  ZipFiles(const ZipFiles&) = delete;
  ZipFiles& operator=(const ZipFiles&) = delete;
  const std::vector<std::string>& List() const override { return files_; }
  std::string Read(const std::string& relative) const override {
    if (unzLocateFile(file_, relative.c_str(), 1) != UNZ_OK) Fail("no entry " + relative);
    unz_file_info64 info;
    if (unzGetCurrentFileInfo64(file_, &info, nullptr, 0, nullptr, 0, nullptr, 0) != UNZ_OK)
      Fail(relative + ": damaged entry");
    if (info.uncompressed_size > kMaxZipEntry)
      Fail(relative + ": entry of " + std::to_string(info.uncompressed_size) +
           " bytes is larger than the 1 GiB crashreel reads");
    if (unzOpenCurrentFile(file_) != UNZ_OK) Fail(relative + ": cannot open the entry");
    std::string data(static_cast<std::size_t>(info.uncompressed_size), '\0');
    std::size_t done = 0;
    while (done < data.size()) {
      const unsigned chunk =
          static_cast<unsigned>(std::min<std::size_t>(data.size() - done, 1u << 24));
      const int n = unzReadCurrentFile(file_, data.data() + done, chunk);
      if (n <= 0) {
        unzCloseCurrentFile(file_);
        Fail(relative + ": truncated or damaged entry at byte " + std::to_string(done));
      }
      done += static_cast<std::size_t>(n);
    }
    char extra;
    const int tail = unzReadCurrentFile(file_, &extra, 1);
    const int crc = unzCloseCurrentFile(file_);
    if (tail != 0 || crc != UNZ_OK) Fail(relative + ": damaged entry (size or CRC does not match)");
    return data;
  }
  std::string Label(const std::string& relative) const override { return zip_ + ":" + relative; }

 private:
  [[noreturn]] void Fail(const std::string& message) const { throw Error(zip_, 0, message); }
  std::string zip_;
  unzFile file_ = nullptr;
  std::vector<std::string> files_;
};

std::string Dir(const std::string& relative) {
  const auto slash = relative.rfind('/');
  return slash == std::string::npos ? std::string() : relative.substr(0, slash + 1);
}
std::string Base(const std::string& relative) {
  const auto slash = relative.rfind('/');
  return slash == std::string::npos ? relative : relative.substr(slash + 1);
}
std::string Stem(const std::string& base) {
  const auto dot = base.rfind('.');
  return dot == std::string::npos ? base : base.substr(0, dot);
}
std::string Extension(const std::string& base) {
  const auto dot = base.rfind('.');
  return dot == std::string::npos ? std::string() : Lower(base.substr(dot + 1));
}

// ------------------------------------------------------------------------------------------
// Text: UTF-8 if valid, else ISO-8859-1 converted to UTF-8.

bool ValidUtf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    const std::size_t len = (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (len == 0 || c < 0xC2 || i + len > s.size()) return false;
    for (std::size_t k = 1; k < len; ++k)
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 2) return false;
    i += len;
  }
  return true;
}

std::string Latin1ToUtf8(std::string_view s) {
  std::string out;
  out.reserve(s.size() + s.size() / 8);
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x80) {
      out += ch;
    } else {
      out += static_cast<char>(0xC0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3F));
    }
  }
  return out;
}

std::string Decoded(std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  return ValidUtf8(text) ? std::string(text) : Latin1ToUtf8(text);
}

// Lines with their numbers; CR before LF dropped.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool Next(std::string_view* line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    std::string_view l = text_.substr(pos_, stop - pos_);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    pos_ = stop + 1;
    ++number_;
    *line = l;
    return true;
  }
  int number() const { return number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

std::optional<double> Number(std::string_view s) {
  s = Trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

// A header line "Name :value"; false for a line without ':'.
bool SplitHeader(std::string_view line, IsoHeader::Line* out) {
  const auto colon = line.find(':');
  if (colon == std::string_view::npos) return false;
  out->name = std::string(Trim(line.substr(0, colon)));
  out->value = std::string(Trim(line.substr(colon + 1)));
  return !out->name.empty();
}

// The .mme and .chn: every non-blank line is a header line.
IsoHeader ParseHeaderFile(const std::string& text, const std::string& file) {
  IsoHeader h;
  h.file = file;
  Lines lines(text);
  std::string_view l;
  while (lines.Next(&l)) {
    if (Trim(l).empty()) continue;
    IsoHeader::Line hl;
    if (!SplitHeader(l, &hl))
      throw Error(file, lines.number(),
                  "expected 'Name :value', got '" + std::string(Trim(l).substr(0, 60)) + "'");
    hl.line = lines.number();
    h.lines.push_back(std::move(hl));
  }
  return h;
}

double HeaderNumber(const IsoHeader& h, std::string_view name, bool required, double fallback) {
  const IsoHeader::Line* l = h.Find(name);
  if (!l) {
    if (required) throw Error(h.file, 0, "no '" + std::string(name) + "' line");
    return fallback;
  }
  if (IsNoValue(l->value) || l->value.empty()) {
    if (required)
      throw Error(h.file, l->line,
                  "'" + std::string(name) + "' is " + (l->value.empty() ? "empty" : "NOVALUE") +
                      "; a number is required");
    return fallback;
  }
  const auto v = Number(l->value);
  if (!v)
    throw Error(h.file, l->line, "'" + std::string(name) + "' is not a number: '" + l->value + "'");
  return *v;
}

// ISO-MME spellings of units (m/(s*s), N*m, um ...) are in the units table; a few typographic
// variants are mapped to them here.
std::optional<Unit> IsoUnit(std::string_view u) {
  if (auto p = ParseUnit(u)) return p;
  std::string s(u);
  auto replace = [&s](std::string_view from, std::string_view to) {
    for (auto pos = s.find(from); pos != std::string::npos; pos = s.find(from, pos + to.size()))
      s.replace(pos, from.size(), to);
  };
  replace("s\u00b2", "s^2");
  replace("s**2", "s^2");
  replace("\u00b5m", "um");
  replace("\u03bcm", "um");
  return ParseUnit(s);
}

// One channel file: header, then values (NOVALUE = NaN). `data_line` is the line of the first
// value.
struct ParsedChannel {
  IsoHeader header;
  std::vector<double> raw;  // as written
  std::vector<int> novalue_lines;
  int first_value_line = 0, last_line = 0;
};

ParsedChannel ParseChannelFile(std::string_view bytes, const std::string& file) {
  ParsedChannel p;
  p.header.file = file;
  // Only the header can hold non-ASCII text; the values are decoded as they are.
  std::size_t header_end = 0;
  {
    // Find where the values start: the first line without ':' that is not blank.
    std::size_t pos = 0;
    while (pos < bytes.size()) {
      const std::size_t end = bytes.find('\n', pos);
      const std::size_t stop = end == std::string::npos ? bytes.size() : end;
      const std::string_view l(bytes.data() + pos, stop - pos);
      if (!Trim(l).empty() && l.find(':') == std::string_view::npos) break;
      pos = stop + 1;
    }
    header_end = std::min(pos, bytes.size());
  }
  const std::string header_text = Decoded(std::string_view(bytes).substr(0, header_end));
  {
    Lines lines(header_text);
    std::string_view l;
    while (lines.Next(&l)) {
      if (Trim(l).empty()) continue;
      IsoHeader::Line hl;
      SplitHeader(l, &hl);
      if (hl.name.empty())
        throw Error(file, lines.number(), "a header line without a name before ':'");
      hl.line = lines.number();
      p.header.lines.push_back(std::move(hl));
    }
  }
  // The values, one a line: scanned in place (no line splitting), as they are most of the
  // bytes of a test. `line` is the line the scan is on.
  int line = 1 + static_cast<int>(std::count(
                     bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(header_end), '\n'));
  const char* c = bytes.data() + header_end;
  const char* const end = bytes.data() + bytes.size();
  p.raw.reserve((bytes.size() - header_end) / 13 + 1);
  auto blank = [](char ch) { return ch == ' ' || ch == '\t' || ch == '\r'; };
  while (c < end) {
    if (*c == '\n') {
      ++line;
      ++c;
      continue;
    }
    if (blank(*c)) {
      ++c;
      continue;
    }
    if (!p.first_value_line) p.first_value_line = line;
    p.last_line = line;
    double v = 0;
    const auto r = std::from_chars(*c == '+' ? c + 1 : c, end, v);
    if (r.ec == std::errc() && std::isfinite(v)) {
      const char* after = r.ptr;
      while (after < end && blank(*after)) ++after;
      if (after == end || *after == '\n') {
        p.raw.push_back(v);
        c = after;
        continue;
      }
    }
    // Not a plain number: NOVALUE, or an error about the whole line.
    const char* eol =
        static_cast<const char*>(std::memchr(c, '\n', static_cast<std::size_t>(end - c)));
    if (!eol) eol = end;
    const std::string_view t = Trim(std::string_view(c, static_cast<std::size_t>(eol - c)));
    c = eol;
    if (IsNoValue(t)) {
      p.raw.push_back(std::nan(""));
      p.novalue_lines.push_back(line);
    } else if (t.find(':') != std::string_view::npos) {
      throw Error(file, line,
                  "a header line among the values: '" + std::string(t.substr(0, 60)) + "'");
    } else {
      throw Error(file, line, "not a number: '" + std::string(t.substr(0, 40)) + "'");
    }
  }
  return p;
}

// Channel number of a .chn line name "Name of channel 012".
std::optional<int> ChannelNumber(std::string_view name) {
  constexpr std::string_view kPrefix = "name of channel";
  if (name.size() <= kPrefix.size() || !IEquals(name.substr(0, kPrefix.size()), kPrefix))
    return std::nullopt;
  const std::string_view digits = Trim(name.substr(kPrefix.size()));
  int n = 0;
  const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  if (r.ec != std::errc() || r.ptr != digits.data() + digits.size() || n <= 0) return std::nullopt;
  return n;
}

std::string Three(int n) {
  char b[16];
  std::snprintf(b, sizeof b, "%03d", n);
  return b;
}

struct Located {
  std::unique_ptr<TestFiles> files;
  std::string mme;  // relative path of the .mme
};

Located Locate(const fs::path& path) {
  std::error_code ec;
  Located l;
  if (fs::is_directory(path, ec)) {
    l.files = std::make_unique<FolderFiles>(path);
    std::vector<std::string> found;
    for (const std::string& f : l.files->List())
      if (f.find('/') == std::string::npos && Extension(f) == "mme") found.push_back(f);
    if (found.empty()) throw Error(path.string(), 0, "no .mme file in this folder");
    if (found.size() > 1) {
      std::string list;
      for (const auto& f : found) list += (list.empty() ? "" : ", ") + f;
      throw Error(path.string(), 0, "several .mme files (" + list + "); name one");
    }
    l.mme = found[0];
    return l;
  }
  if (!fs::exists(path, ec)) throw Error(path.string(), 0, "no such file or folder");
  const std::string ext = Extension(path.filename().string());
  if (ext == "mme") {
    fs::path parent = path.parent_path();
    if (parent.empty()) parent = ".";
    l.files = std::make_unique<FolderFiles>(parent);
    l.mme = path.filename().string();
    return l;
  }
  if (ext == "zip") {
    l.files = std::make_unique<ZipFiles>(path);
    // The shallowest .mme (archives hold the folder itself or its contents).
    for (const std::string& f : l.files->List())
      if (Extension(Base(f)) == "mme" &&
          (l.mme.empty() ||
           std::count(f.begin(), f.end(), '/') < std::count(l.mme.begin(), l.mme.end(), '/')))
        l.mme = f;
    if (l.mme.empty()) throw Error(path.string(), 0, "no .mme file in this archive");
    return l;
  }
  throw Error(path.string(), 0, "not an ISO-MME test (expected a .mme file, its folder or a .zip)");
}

}  // namespace

// ------------------------------------------------------------------------------------------

const IsoHeader::Line* IsoHeader::Find(std::string_view name) const {
  for (const Line& l : lines)
    if (IEquals(l.name, name)) return &l;
  return nullptr;
}

std::optional<std::string> IsoHeader::Value(std::string_view name) const {
  const Line* l = Find(name);
  if (!l || l->value.empty() || IsNoValue(l->value)) return std::nullopt;
  return l->value;
}

std::optional<std::string> IsoHeader::ValueOf(std::initializer_list<std::string_view> names) const {
  for (std::string_view n : names)
    if (auto v = Value(n)) return v;
  return std::nullopt;
}

std::string IsoMmeTest::Title() const {
  return mme.ValueOf({"Title", "Test number", "Laboratory test ref. number"}).value_or(name);
}

IsoMmeTest ReadIsoMmeTest(const fs::path& path) {
  Located where = Locate(path);
  const TestFiles& files = *where.files;
  IsoMmeTest test;
  test.source = path.string();
  test.name = Stem(Base(where.mme));
  const std::string root = Dir(where.mme);
  test.mme = ParseHeaderFile(Decoded(files.Read(where.mme)), files.Label(where.mme));

  // Channel/<stem>.chn, else the only .chn in Channel/.
  std::vector<std::string> channel_files;
  for (const std::string& f : files.List())
    if (f.size() > root.size() && f.compare(0, root.size(), root) == 0) {
      const std::string rest = f.substr(root.size());
      const auto slash = rest.find('/');
      if (slash != std::string::npos && IEquals(rest.substr(0, slash), "channel") &&
          rest.find('/', slash + 1) == std::string::npos)
        channel_files.push_back(f);
    }
  std::string chn;
  std::vector<std::string> chns;
  for (const std::string& f : channel_files)
    if (Extension(Base(f)) == "chn") {
      chns.push_back(f);
      if (IEquals(Stem(Base(f)), test.name)) chn = f;
    }
  if (chn.empty() && chns.size() == 1) chn = chns[0];
  if (chn.empty())
    throw Error(files.Label(where.mme), 0,
                chns.empty() ? "no Channel/" + test.name + ".chn beside it"
                             : "no Channel/" + test.name + ".chn, and several other .chn files");
  test.chn = ParseHeaderFile(Decoded(files.Read(chn)), files.Label(chn));
  const std::string chn_stem = Stem(Base(chn));

  // The listed channels.
  const IsoHeader::Line* count_line = test.chn.Find("Number of channels");
  if (!count_line) throw Error(test.chn.file, 0, "no 'Number of channels' line");
  const double count = HeaderNumber(test.chn, "Number of channels", true, 0);
  if (count < 0 || count != std::floor(count) || count > 100000)
    throw Error(test.chn.file, count_line->line, "'Number of channels' is not a count");
  for (const IsoHeader::Line& l : test.chn.lines) {
    const auto n = ChannelNumber(l.name);
    if (!n) continue;
    IsoChannelEntry e;
    e.number = *n;
    const auto slash = l.value.find('/');
    const std::string code_text(Trim(std::string_view(l.value).substr(0, slash)));
    e.listed_name = slash == std::string::npos
                        ? std::string()
                        : std::string(Trim(std::string_view(l.value).substr(slash + 1)));
    e.code = IsoCode::Parse(code_text);
    if (!e.code && !IsNoValue(code_text))
      throw Error(test.chn.file, l.line,
                  "'" + code_text + "' is not a 16-character ISO/TS 13499 channel code");
    for (const IsoChannelEntry& other : test.channels)
      if (other.number == e.number)
        throw Error(test.chn.file, l.line, "channel " + Three(e.number) + " is listed twice");
    test.channels.push_back(std::move(e));
  }
  if (static_cast<double>(test.channels.size()) != count)
    throw Error(test.chn.file, count_line->line,
                "'Number of channels' says " + count_line->value + " but " +
                    std::to_string(test.channels.size()) + " 'Name of channel' lines follow");

  // Channel files by number; every numbered file must be listed.
  std::map<int, std::string> by_number;
  for (const std::string& f : channel_files) {
    const std::string base = Base(f);
    const std::string ext = Extension(base);
    if (ext.empty() || !std::all_of(ext.begin(), ext.end(), [](char c) {
          return std::isdigit(static_cast<unsigned char>(c));
        }))
      continue;
    if (!IEquals(Stem(base), chn_stem)) continue;
    const int n = std::stoi(ext.substr(0, 9));
    const bool listed = std::any_of(test.channels.begin(), test.channels.end(),
                                    [n](const IsoChannelEntry& e) { return e.number == n; });
    if (!listed)
      throw Error(files.Label(f), 0,
                  "a channel file that " + Base(chn) + " does not list (it lists " +
                      std::to_string(test.channels.size()) + " channels)");
    by_number[n] = f;
  }

  // Read the files (in parallel: each file is independent).
  std::vector<ParsedChannel> parsed(test.channels.size());
  std::vector<std::string> errors(test.channels.size());
  {
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t i = next++; i < test.channels.size(); i = next++) {
        IsoChannelEntry& e = test.channels[i];
        const auto it = by_number.find(e.number);
        if (it == by_number.end()) continue;
        e.file = files.Label(it->second);
        try {
          files.WithBytes(it->second, [&](std::string_view bytes) {
            parsed[i] = ParseChannelFile(bytes, e.file);
          });
        } catch (const Error& err) {
          errors[i] = err.what();
        }
      }
    };
    // Zip reading shares one handle: one thread then.
    const bool zip = dynamic_cast<const ZipFiles*>(&files) != nullptr;
    const unsigned threads = zip ? 1u : std::clamp(std::thread::hardware_concurrency(), 1u, 8u);
    std::vector<std::thread> pool;
    for (unsigned k = 1; k < threads; ++k) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
  }
  for (const std::string& e : errors)
    if (!e.empty()) throw Error(e);

  // Headers, units, classes, sample counts.
  for (std::size_t i = 0; i < test.channels.size(); ++i) {
    IsoChannelEntry& e = test.channels[i];
    const bool is_time = e.code && e.code->dimension() == "TI";
    if (e.file.empty()) {
      if (!is_time)
        throw Error(test.chn.file, 0,
                    "channel " + Three(e.number) + " (" + (e.code ? e.code->code : "no code") +
                        ") has no file " + chn_stem + "." + Three(e.number) + " in Channel/");
      e.time_text = "no file";
      e.quantity = Quantity::kTime;
      test.warnings.push_back(test.chn.file + ": time channel " + Three(e.number) + " (" +
                              e.code->code + ") has no file");
      continue;
    }
    ParsedChannel& p = parsed[i];
    e.header = std::move(p.header);
    const IsoHeader& h = e.header;
    if (auto own = h.Value("Channel code")) {
      const auto c = IsoCode::Parse(*own);
      if (!e.code && c) e.code = c;
      if (c && e.code && c->code != e.code->code)
        test.warnings.push_back(e.file + ": 'Channel code' " + c->code + " differs from " +
                                e.code->code + " in " + Base(chn) + "; the .chn's is used");
    }
    e.description = h.Value("Name of the channel").value_or(e.listed_name);
    const IsoHeader::Line* unit = h.Find("Unit");
    if (!unit || IsNoValue(unit->value) || unit->value.empty())
      throw Error(e.file, unit ? unit->line : 0, "no unit ('Unit' line)");
    e.unit = unit->value;
    const auto u = IsoUnit(e.unit);
    if (!u && e.code && !e.code->DimensionQuantity() &&
        !IsoDimensionName(e.code->dimension()).empty()) {
      // A dimension crashreel holds no quantity for (voltage, temperature ...): listed, not read.
      e.samples = p.raw.size();
      e.time_text = "not read (" + std::string(IsoDimensionName(e.code->dimension())) + ")";
      test.warnings.push_back(e.file + ":" + std::to_string(unit->line) + ": " +
                              std::string(IsoDimensionName(e.code->dimension())) + " in '" +
                              e.unit + "' is not a quantity crashreel holds; channel left out");
      continue;
    }
    if (!u)
      throw Error(e.file, unit->line,
                  "unit '" + e.unit +
                      "' not understood (e.g. g, m/(s*s), N, kN, Nm, mm, m, deg, "
                      "rad, deg/s, m/s, s, ms)");
    e.quantity = u->quantity;
    if (e.code) {
      if (const auto q = e.code->DimensionQuantity(); q && *q != u->quantity)
        throw Error(e.file, unit->line,
                    "unit '" + e.unit + "' measures " + std::string(QuantityName(u->quantity)) +
                        ", but the code's dimension " + std::string(e.code->dimension()) + " is " +
                        std::string(QuantityName(*q)));
    }
    // Class: the header's when it names one, else the code's filter character.
    e.cfc = e.code ? e.code->FilterCfc() : 0;
    if (const IsoHeader::Line* c = h.Find("Channel frequency class");
        c && !IsNoValue(c->value) && !c->value.empty()) {
      const auto v = Number(c->value);
      if (!v || (*v != 60 && *v != 180 && *v != 600 && *v != 1000 && *v != 0))
        throw Error(e.file, c->line,
                    "'Channel frequency class' must be 60, 180, 600, 1000 or NOVALUE, got '" +
                        c->value + "'");
      const int header_cfc = static_cast<int>(*v);
      if (e.code && e.code->FilterCfc() > 0 && e.code->FilterCfc() != header_cfc)
        test.warnings.push_back(
            e.file + ":" + std::to_string(c->line) + ": 'Channel frequency class' " + c->value +
            " differs from the code's filter " + e.code->filter() + "; the header's class is used");
      e.cfc = header_cfc;
    }
    e.samples = p.raw.size();
    if (const IsoHeader::Line* n = h.Find("Number of samples");
        n && !IsNoValue(n->value) && !n->value.empty()) {
      const auto v = Number(n->value);
      if (!v || *v < 0 || *v != std::floor(*v))
        throw Error(e.file, n->line, "'Number of samples' is not a count: '" + n->value + "'");
      // Compared as doubles: a count beyond size_t (2E+40) must not be cast (UB).
      const double have = static_cast<double>(p.raw.size());
      if (*v != have)
        throw Error(e.file, p.raw.empty() ? n->line : p.last_line,
                    "'Number of samples' says " + n->value + " but the file has " +
                        std::to_string(p.raw.size()) + " values" +
                        (*v > have ? " (truncated?)" : ""));
    }
    if (p.raw.size() < 2)
      throw Error(
          e.file, p.last_line,
          "a channel needs at least two samples, the file has " + std::to_string(p.raw.size()));
    e.values = std::move(p.raw);
    for (double& v : e.values) v *= u->to_si;
  }

  // Time.
  std::map<std::tuple<double, double, std::size_t>, std::shared_ptr<const TimeBase>> uniform;
  std::map<int, std::shared_ptr<const TimeBase>> explicit_bases;
  for (std::size_t i = 0; i < test.channels.size(); ++i) {
    IsoChannelEntry& e = test.channels[i];
    if (e.file.empty() || e.values.empty()) continue;
    const IsoHeader& h = e.header;
    const IsoHeader::Line* ref = h.Find("Reference channel");
    const bool is_explicit = ref && IEquals(ref->value, "explicit");
    if (ref && !is_explicit && !IEquals(ref->value, "implicit") && !IsNoValue(ref->value))
      throw Error(e.file, ref->line,
                  "'Reference channel' must be implicit or explicit, got '" + ref->value + "'");
    if (!is_explicit) {
      const double dt = HeaderNumber(h, "Sampling interval", true, 0);
      const double t0 = HeaderNumber(h, "Time of first sample", true, 0);
      if (!(dt > 0))
        throw Error(e.file, h.Find("Sampling interval")->line,
                    "'Sampling interval' must be positive (seconds)");
      auto& base = uniform[{t0, dt, e.values.size()}];
      if (!base) base = TimeBase::Uniform(t0, dt, e.values.size());
      e.time = base;
      e.time_text = "implicit";
      continue;
    }
    const IsoHeader::Line* name = h.Find("Reference channel name");
    if (!name || IsNoValue(name->value) || name->value.empty())
      throw Error(e.file, name ? name->line : ref->line,
                  "explicit time needs a 'Reference channel name' (the time channel's code)");
    // By code, then by number, then by listed name.
    const IsoChannelEntry* t = nullptr;
    const auto as_code = IsoCode::Parse(name->value);
    for (const IsoChannelEntry& o : test.channels)
      if (&o != &e && as_code && o.code && o.code->code == as_code->code) t = t ? t : &o;
    if (!t)
      if (const auto n = Number(name->value))
        for (const IsoChannelEntry& o : test.channels)
          if (&o != &e && o.number == static_cast<int>(*n)) t = &o;
    if (!t)
      for (const IsoChannelEntry& o : test.channels)
        if (&o != &e && !o.listed_name.empty() && IEquals(o.listed_name, name->value)) t = &o;
    if (!t)
      throw Error(e.file, name->line,
                  "reference channel '" + name->value + "' is not a channel of " + Base(chn));
    if (t->file.empty()) {
      e.time_text = "explicit: " + Three(t->number) + " (no file)";
      test.warnings.push_back(e.file + ":" + std::to_string(name->line) + ": its time channel " +
                              Three(t->number) + " (" + name->value +
                              ") has no file: the channel cannot be placed in time and is "
                              "left out");
      continue;
    }
    if (t->quantity != Quantity::kTime)
      throw Error(e.file, name->line,
                  "reference channel " + Three(t->number) + " (" + name->value +
                      ") is not a time channel (its unit is '" + t->unit + "')");
    if (t->values.size() != e.values.size())
      throw Error(e.file, name->line,
                  "reference channel " + Three(t->number) + " has " +
                      std::to_string(t->values.size()) + " samples, this channel " +
                      std::to_string(e.values.size()));
    auto& base = explicit_bases[t->number];
    if (!base) {
      const std::size_t index = static_cast<std::size_t>(t - test.channels.data());
      const ParsedChannel& tp = parsed[index];
      for (std::size_t k = 0; k < t->values.size(); ++k) {
        const int line = tp.first_value_line + static_cast<int>(k);  // values are one a line
        if (std::isnan(t->values[k]))
          throw Error(t->file, line, "NOVALUE in a time channel (a time is required)");
        if (k > 0 && !(t->values[k] > t->values[k - 1]))
          throw Error(t->file, line,
                      "time does not increase (sample " + std::to_string(k + 1) + ")");
      }
      base = TimeBase::Of(t->values);
    }
    e.time = base;
    e.time_text = "explicit: " + Three(t->number);
  }
  return test;
}

// ------------------------------------------------------------------------------------------

std::string IsoOccupant::Describe() const {
  std::string s = "object " + std::string(1, object) + " seat " + std::string(1, position);
  const std::string_view type = IsoFineLocationName(dummy);
  s += " (" + (type.empty() ? (dummy.empty() ? std::string("dummy") : dummy) : std::string(type)) +
       ":";
  for (std::size_t i = 0; i < locations.size(); ++i) s += (i ? ", " : " ") + locations[i];
  return s + ")";
}

std::vector<IsoOccupant> Occupants(const IsoMmeTest& test) {
  std::vector<IsoOccupant> out;
  for (const IsoChannelEntry& e : test.channels) {
    if (!e.code || e.code->position() == '0' || !IsDummyLocation(e.code->main_location())) continue;
    auto it = std::find_if(out.begin(), out.end(), [&](const IsoOccupant& o) {
      return o.object == e.code->test_object() && o.position == e.code->position();
    });
    if (it == out.end()) {
      out.push_back({e.code->test_object(), e.code->position(), "", {}});
      it = out.end() - 1;
    }
    if (it->dummy.empty() && e.code->fine3() != "00") it->dummy = e.code->fine3();
    const std::string loc(e.code->main_location());
    if (std::find(it->locations.begin(), it->locations.end(), loc) == it->locations.end())
      it->locations.push_back(loc);
  }
  return out;
}

Run ToRun(IsoMmeTest test, const IsoMmeOptions& options) {
  Run run;
  run.title = test.Title();
  run.source = test.source;
  run.warnings = test.warnings;
  // The occupant.
  const std::vector<IsoOccupant> all = Occupants(test);
  std::vector<IsoOccupant> chosen;
  for (const IsoOccupant& o : all)
    if ((!options.object || *options.object == o.object) &&
        (!options.position || *options.position == o.position))
      chosen.push_back(o);
  std::string list;
  for (const IsoOccupant& o : all) list += "\n  " + o.Describe();
  if ((options.object || options.position) && chosen.empty())
    throw Error(test.source, 0,
                "no occupant at" +
                    (options.object ? " object " + std::string(1, *options.object) : "") +
                    (options.position ? " seat " + std::string(1, *options.position) : "") +
                    (all.empty() ? std::string("; the test has no dummy channels")
                                 : "; the test has:" + list));
  if (chosen.size() > 1)
    throw Error(
        test.source, 0,
        std::to_string(chosen.size()) + " occupants; choose one with --object N --seat P:" + list);
  const IsoOccupant* occupant = chosen.empty() ? nullptr : &chosen[0];

  std::set<std::string> names;
  std::map<std::string, std::vector<const IsoChannelEntry*>> film;  // by 12-char prefix
  for (IsoChannelEntry& e : test.channels) {
    if (!e.time) continue;
    if (e.quantity == Quantity::kTime) continue;  // a time channel is a time base only
    if (e.code && e.code->filter() == 'V' && e.code->dimension() == "DS" &&
        std::string_view("XYZ").find(e.code->direction()) != std::string_view::npos) {
      film[e.code->code.substr(0, 12)].push_back(&e);
      continue;
    }
    Channel c;
    c.code = e.code ? e.code->code : std::string();
    c.name = !c.code.empty() ? c.code : "channel_" + Three(e.number);
    if (e.code) {
      const bool sled = e.code->main_location() == "SLED";
      const bool mine = occupant && e.code->test_object() == occupant->object &&
                        e.code->position() == occupant->position;
      if (sled || mine)
        if (auto name = CrashreelNameOf(*e.code)) {
          if (names.insert(*name).second)
            c.name = *name;
          else
            run.warnings.push_back(e.file + ": a second channel for " + *name + " (" + c.code +
                                   "): kept under its code");
        }
    }
    c.description = e.description;
    c.quantity = e.quantity;
    c.unit_of_origin = e.unit;
    c.cfc = e.cfc;
    c.source = e.file;
    c.time = e.time;
    c.values = std::move(e.values);  // the test is ours: no copy
    run.channels.push_back(std::move(c));
  }
  for (const auto& [prefix, parts] : film) {
    const IsoChannelEntry* axes[3] = {nullptr, nullptr, nullptr};
    for (const IsoChannelEntry* p : parts)
      axes[std::string_view("XYZ").find(p->code->direction())] = p;
    if (!axes[0] || !axes[1] || !axes[2] || axes[0]->time != axes[1]->time ||
        axes[0]->time != axes[2]->time) {
      run.warnings.push_back(test.source + ": film-analysis displacement " + prefix +
                             " needs x, y and z on one time base; left out");
      continue;
    }
    PointTrack p;
    p.name = prefix;
    p.source = axes[0]->file;
    p.time = axes[0]->time;
    p.positions.resize(axes[0]->values.size());
    for (std::size_t k = 0; k < p.positions.size(); ++k)
      p.positions[k] = {axes[0]->values[k], axes[1]->values[k], axes[2]->values[k]};
    run.points.push_back(std::move(p));
  }
  return run;
}

Run ReadIsoMme(const fs::path& path, const IsoMmeOptions& options) {
  return ToRun(ReadIsoMmeTest(path), options);  // moved: the values are not copied
}

bool LooksLikeIsoMme(const fs::path& path) {
  const std::string ext = Extension(path.filename().string());
  if (ext == "mme" || ext == "zip") return true;
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return false;
  for (const auto& e : fs::directory_iterator(path, ec))
    if (Extension(e.path().filename().string()) == "mme") return true;
  return false;
}

// ------------------------------------------------------------------------------------------
// Writer.

std::string IsoMmeStem(std::string_view title) {
  std::string s;
  for (char c : title)
    s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  if (s.empty()) s = "test";
  return s;
}

namespace {

// The unit crashreel writes a dimension in, and its factor from SI.
struct WriteUnit {
  std::string name;
  double from_si;
};

WriteUnit UnitFor(Quantity q) {
  switch (q) {
    case Quantity::kAcceleration:
      return {"g", 1 / kStandardGravity};
    case Quantity::kForce:
      return {"N", 1};
    case Quantity::kMoment:
      return {"Nm", 1};
    case Quantity::kLength:
      return {"mm", 1e3};
    case Quantity::kAngle:
      return {"deg", kRadToDeg};
    case Quantity::kVelocity:
      return {"m/s", 1};
    case Quantity::kAngularVelocity:
      return {"deg/s", kRadToDeg};
    case Quantity::kAngularAcceleration:
      return {"deg/s^2", kRadToDeg};
    case Quantity::kTime:
      return {"s", 1};
    case Quantity::kMass:
      return {"kg", 1};
    case Quantity::kPressure:
      return {"Pa", 1};
    case Quantity::kEnergy:
      return {"J", 1};
    case Quantity::kDimensionless:
      return {"1", 1};
  }
  return {"1", 1};
}

std::string Pad(std::string_view name) {
  std::string s(name);
  if (s.size() < 28) s.resize(28, ' ');
  return s;
}

void Append(std::string* out, std::string_view name, std::string_view value) {
  *out += Pad(name);
  *out += ':';
  *out += value.empty() ? std::string_view("NOVALUE") : value;
  *out += "\r\n";
}

// The shortest text that reads back as the same double ("0.0001", "-12.5", "1e-05"); -0 as 0.
std::string Shortest(double v) {
  char b[40];
  const auto r = std::to_chars(b, b + sizeof b, v == 0 ? 0.0 : v, std::chars_format::general);
  return std::string(b, r.ptr);
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.flush();
  if (!f) throw Error(path.string(), 0, "cannot write");
}

}  // namespace

fs::path WriteIsoMme(const Run& run, const fs::path& folder, const IsoMmeHeader& header) {
  std::vector<const Channel*> written;
  for (const Channel& c : run.channels) {
    if (c.code.empty()) continue;
    if (!IsoCode::Parse(c.code))
      throw Error(c.source, 0,
                  "channel " + c.name + ": '" + c.code + "' is not a 16-character code");
    if (!(c.time->interval > 0))
      throw Error(
          c.source, 0,
          "channel " + c.name + " is not uniformly sampled; ISO-MME implicit time needs it");
    written.push_back(&c);
  }
  if (written.empty()) throw Error(folder.string(), 0, "no channel has an ISO/TS 13499 code");
  const std::string stem = IsoMmeStem(header.title.empty() ? run.title : header.title);
  std::error_code ec;
  const fs::path parent = folder.parent_path().empty() ? fs::path(".") : folder.parent_path();
  if (!fs::is_directory(parent, ec))
    throw Error(folder.string(), 0, "output folder '" + parent.string() + "' does not exist");
  static std::atomic<int> counter{0};
  const fs::path temp = parent / ("." + folder.filename().string() + ".partial-" +
                                  std::to_string(::getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(temp, ec);
  struct Cleanup {
    fs::path p;
    bool keep = false;
    ~Cleanup() {
      std::error_code e;
      if (!keep) fs::remove_all(p, e);
    }
  } cleanup{temp};
  fs::create_directories(temp / "Channel", ec);
  if (ec) throw Error(folder.string(), 0, "cannot create: " + ec.message());

  std::string mme;
  Append(&mme, "Data format edition number", "1.6");
  Append(&mme, "Laboratory name", header.laboratory);
  Append(&mme, "Laboratory test ref. number", stem);
  Append(&mme, "Title", header.title.empty() ? run.title : header.title);
  Append(&mme, "Medium No./number of media", "1/1");
  Append(&mme, "Type of the test", header.test_type);
  Append(&mme, "Date of the test", header.date);
  Append(&mme, "Number of test objects", "1");
  Append(&mme, "Name of test object 1", "sled");
  for (const std::string& c : header.comments) Append(&mme, "Comments", c);
  WriteFile(temp / (stem + ".mme"), mme);

  std::string chn;
  Append(&chn, "Instrumentation standard", "SAE J211");
  Append(&chn, "Number of channels", std::to_string(written.size()));
  for (std::size_t i = 0; i < written.size(); ++i) {
    const Channel& c = *written[i];
    const std::string n = Three(static_cast<int>(i + 1));
    Append(&chn, "Name of channel " + n,
           c.code + " / " + (c.description.empty() ? c.name : c.description));
    const IsoCode code = *IsoCode::Parse(c.code);
    const WriteUnit u = UnitFor(c.quantity);
    std::string f;
    f.reserve(c.values.size() * 14 + 1200);
    Append(&f, "Data format edition number", "1.6");
    Append(&f, "Laboratory channel code", c.code);
    Append(&f, "Customer channel code", "NOVALUE");
    Append(&f, "Channel code", c.code);
    Append(&f, "Name of the channel", c.description.empty() ? c.name : c.description);
    Append(&f, "Laboratory name", header.laboratory);
    Append(&f, "Test object number", std::string(1, code.test_object()));
    Append(&f, "Name of test object", "sled");
    Append(&f, "Location", std::string(code.main_location()));
    Append(&f, "Direction", std::string(1, code.direction()));
    Append(&f, "Dimension", std::string(code.dimension()));
    Append(&f, "Reference system", "SAE J211");
    Append(&f, "Transducer type", "NOVALUE");
    Append(&f, "Pre-filter type", "NOVALUE");
    Append(&f, "Channel frequency class", c.cfc > 0 ? std::to_string(c.cfc) : "NOVALUE");
    Append(&f, "Unit", u.name);
    Append(&f, "Reference channel", "implicit");
    Append(&f, "Reference channel name", "NOVALUE");
    Append(&f, "Time of first sample", Shortest(c.time->times.front()));
    Append(&f, "Sampling interval", Shortest(c.time->interval));
    Append(&f, "Number of samples", std::to_string(c.values.size()));
    Append(&f, "Data source", "calculation");
    Append(&f, "Data status", "ok");
    for (double v : c.values) {
      if (std::isnan(v)) {
        f += "NOVALUE";
      } else if (header.digits > 0) {
        char b[48];
        std::snprintf(b, sizeof b, "%.*E", header.digits - 1, v * u.from_si);
        f += b;
      } else {
        f += Shortest(v * u.from_si);
      }
      f += "\r\n";
    }
    WriteFile(temp / "Channel" / (stem + "." + n), f);
  }
  WriteFile(temp / "Channel" / (stem + ".chn"), chn);

  fs::remove_all(folder, ec);
  fs::rename(temp, folder, ec);
  if (ec) throw Error(folder.string(), 0, "cannot write: " + ec.message());
  cleanup.keep = true;
  return folder / (stem + ".mme");
}

}  // namespace crashreel
