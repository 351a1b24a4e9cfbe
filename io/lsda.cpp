#include "io/lsda.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <fstream>
#include <set>

#include "io/text.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel {
namespace {

constexpr int kCd = 2, kData = 3, kVariable = 4, kBeginTable = 5, kEndTable = 6, kTableOffset = 7;

// `path` resolved against `cwd`: absolute, no "." or "..", no trailing '/' (root "/").
std::string Resolve(const std::string& cwd, std::string_view path) {
  std::vector<std::string> parts;
  auto add = [&](std::string_view p) {
    for (std::string_view c : Split(p, '/')) {
      if (c.empty() || c == ".") continue;
      if (c == "..") {
        if (!parts.empty()) parts.pop_back();
      } else {
        parts.emplace_back(c);
      }
    }
  };
  if (path.empty() || path[0] != '/') add(cwd);
  add(path);
  std::string out;
  for (const std::string& p : parts) out += "/" + p;
  return out.empty() ? "/" : out;
}

bool ValidSize(unsigned s) { return s == 1 || s == 2 || s == 4 || s == 8; }

std::string Printable(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 40)) out += (c >= 32 && c < 127) ? c : '?';
  return out;
}

}  // namespace

std::size_t LsdaTypeSize(int type) {
  switch (type) {
    case 1:
    case 5:
      return 1;
    case 2:
    case 6:
      return 2;
    case 3:
    case 7:
    case 9:
      return 4;
    case 4:
    case 8:
    case 10:
      return 8;
    default:
      return 0;
  }
}

namespace {

// A read-only mapping of a whole file, unmapped with its last user.
struct Mapping {
  void* data = nullptr;
  std::size_t size = 0;
  ~Mapping() {
    if (data) ::munmap(data, size);
  }
};

}  // namespace

LsdaFile LsdaFile::Open(const std::filesystem::path& path) {
  // Mapped, not read into a string: a 100 MB binout's pages come from the page cache
  // (MAP_POPULATE) instead of being faulted in one by one into a fresh buffer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw Error(path.string(), 0, "cannot open: no such file or not readable");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw Error(path.string(), 0, "cannot open: not a regular file");
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size < 4096) {  // small files: read them (and an empty file cannot be mapped)
    ::close(fd);
    std::ifstream in(path, std::ios::binary);
    std::string bytes(size, '\0');
    if (!in.read(bytes.data(), static_cast<std::streamsize>(size)))
      throw Error(path.string(), 0, "cannot read the file");
    return FromBytes(std::move(bytes), path.string());
  }
  auto mapping = std::make_shared<Mapping>();
  mapping->data = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
  ::close(fd);
  if (mapping->data == MAP_FAILED) {
    mapping->data = nullptr;
    throw Error(path.string(), 0, "cannot read the file (mmap failed)");
  }
  mapping->size = size;
  const std::string_view view(static_cast<const char*>(mapping->data), size);
  return FromView(std::move(mapping), view, path.string());
}

LsdaFile LsdaFile::FromBytes(std::string bytes, const std::string& name) {
  auto owner = std::make_shared<const std::string>(std::move(bytes));
  const std::string_view view(*owner);
  return FromView(std::move(owner), view, name);
}

LsdaFile LsdaFile::FromView(std::shared_ptr<const void> owner, std::string_view b,
                            const std::string& name) {
  LsdaFile f;
  f.name_ = name;
  f.owner_ = std::move(owner);
  f.bytes_ = b;
  if (b.size() < 8)
    f.Fail(0, "too short for an LSDA header (" + std::to_string(b.size()) + " bytes; 8 expected)");
  const auto u = [&](std::size_t i) { return static_cast<unsigned char>(b[i]); };
  if (u(0) < 8 || u(0) > b.size())
    f.Fail(0, "header length " + std::to_string(u(0)) + " is not that of an LSDA file (8)");
  for (std::size_t i = 1; i <= 4; ++i)
    if (!ValidSize(u(i)))
      f.Fail(i, "field size " + std::to_string(u(i)) +
                    " in the header is not 1, 2, 4 or 8: not an LSDA (binout) file");
  if (u(5) > 1) f.Fail(5, "endianness flag " + std::to_string(u(5)) + " (0 big, 1 little)");
  if (u(6) != 0) f.Fail(6, "floating-point format " + std::to_string(u(6)) + " is not IEEE (0)");
  f.length_size_ = u(1);
  f.offset_size_ = u(2);
  f.command_size_ = u(3);
  f.type_size_ = u(4);
  f.little_ = u(5) == 1;
  f.ReadTables();
  return f;
}

void LsdaFile::Fail(std::uint64_t at, const std::string& message) const {
  throw Error(name_, 0, "byte " + std::to_string(at) + ": " + message);
}

std::uint64_t LsdaFile::Uint(std::size_t at, std::size_t size) const {
  const std::string_view b = bytes_;
  if (at > b.size() || size > b.size() - at)
    Fail(at, "truncated: a " + std::to_string(size) +
                 "-byte field runs past the end of the file (" + std::to_string(b.size()) +
                 " bytes)");
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < size; ++i) {
    const std::uint64_t byte = static_cast<unsigned char>(b[at + (little_ ? i : size - 1 - i)]);
    v |= byte << (8 * i);
  }
  return v;
}

void LsdaFile::ReadTables() {
  const std::size_t size = bytes_.size();
  const std::size_t head = static_cast<unsigned char>(bytes_[0]);
  const std::size_t lc = length_size_ + command_size_;
  const std::uint64_t first_command = Uint(head + length_size_, command_size_);
  if (first_command != kTableOffset)
    Fail(head, "the first record is command " + std::to_string(first_command) +
                   ", not the symbol table offset (7)");
  std::uint64_t table = Uint(head + lc, offset_size_);
  std::uint64_t link_at = head + lc;
  std::set<std::uint64_t> seen;
  while (table != 0) {
    if (!seen.insert(table).second)
      Fail(link_at, "the symbol tables loop back to byte " + std::to_string(table));
    if (table >= size)
      Fail(link_at, "truncated: the symbol table it points to (byte " + std::to_string(table) +
                        ") is past the end of the file (" + std::to_string(size) + " bytes)");
    const std::uint64_t length = Uint(table, length_size_);
    const std::uint64_t command = Uint(table + length_size_, command_size_);
    if (command != kBeginTable)
      Fail(table, "command " + std::to_string(command) + " where a symbol table begins (5)");
    if (length < lc || length > size - table)
      Fail(table, "truncated: the symbol table of " + std::to_string(length) +
                      " bytes runs past the end of the file (" + std::to_string(size) + " bytes)");
    const std::uint64_t end = table + length;
    std::uint64_t p = table + lc;
    std::string cwd = "/";
    bool ended = false;
    while (p < end) {
      const std::uint64_t n = Uint(p, length_size_);
      const std::uint64_t c = Uint(p + length_size_, command_size_);
      if (n < lc || n > end - p)
        Fail(p, "record length " + std::to_string(n) + " does not fit in its symbol table");
      const std::uint64_t body = p + lc;
      if (c == kCd) {
        cwd = Resolve(cwd, bytes_.substr(body, n - lc));
      } else if (c == kVariable) {
        const std::uint64_t fixed = lc + type_size_ + offset_size_ + length_size_;
        if (n <= fixed) Fail(p, "symbol table entry too short for a name");
        const std::uint64_t name_length = n - fixed;
        const std::string var(bytes_.substr(body, name_length));
        LsdaVariable v;
        const std::uint64_t type = Uint(body + name_length, type_size_);
        if (LsdaTypeSize(static_cast<int>(type)) == 0)
          Fail(body + name_length,
               "unknown type " + std::to_string(type) + " of " + cwd + "/" + Printable(var));
        v.type = static_cast<LsdaType>(type);
        v.offset = Uint(body + name_length + type_size_, offset_size_);
        v.count = Uint(body + name_length + type_size_ + offset_size_, length_size_);
        if (v.offset >= size)
          Fail(body + name_length + type_size_, "truncated: " + cwd + "/" + Printable(var) +
                                                    "'s data (byte " + std::to_string(v.offset) +
                                                    ") is past the end of the file (" +
                                                    std::to_string(size) + " bytes)");
        dirs_[cwd][var] = v;
      } else if (c == kEndTable) {
        link_at = body;
        table = Uint(body, offset_size_);
        ended = true;
        break;
      } else {
        Fail(p, "command " + std::to_string(c) + " inside a symbol table");
      }
      p += n;
    }
    if (!ended) Fail(table, "symbol table without its end record (6)");
  }
}

const LsdaVariable* LsdaFile::Find(const std::string& dir, const std::string& variable) const {
  const auto d = dirs_.find(dir);
  if (d == dirs_.end()) return nullptr;
  const auto v = d->second.find(variable);
  return v == d->second.end() ? nullptr : &v->second;
}

std::string_view LsdaFile::Data(const std::string& dir, const std::string& variable,
                                const LsdaVariable& v) const {
  const std::size_t size = bytes_.size();
  const std::uint64_t at = v.offset;
  const std::uint64_t n = Uint(at, length_size_);
  const std::uint64_t c = Uint(at + length_size_, command_size_);
  const std::string where = dir + "/" + variable;
  if (c != kData)
    Fail(at, where + ": command " + std::to_string(c) + " where its data belongs (3)");
  if (n > size - at)
    Fail(at, "truncated: " + where + "'s data record of " + std::to_string(n) +
                 " bytes runs past the end of the file (" + std::to_string(size) + " bytes)");
  const std::uint64_t body = at + length_size_ + command_size_;
  const std::uint64_t type = Uint(body, type_size_);
  if (type != static_cast<std::uint64_t>(v.type))
    Fail(body, where + ": type " + std::to_string(type) + " in its data, " +
                   std::to_string(static_cast<int>(v.type)) + " in the symbol table");
  const std::uint64_t name_length = Uint(body + type_size_, 1);
  const std::uint64_t values = body + type_size_ + 1 + name_length;
  if (values > at + n) Fail(at, where + ": data record shorter than its name");
  const std::string_view name = bytes_.substr(body + type_size_ + 1, name_length);
  if (name != variable)
    Fail(body + type_size_ + 1,
         "data record of '" + Printable(name) + "' where the symbol table puts " + where);
  const std::uint64_t bytes = at + n - values;
  const std::size_t width = LsdaTypeSize(static_cast<int>(v.type));
  if (v.count > bytes / width || bytes != v.count * width)
    Fail(values, where + ": " + std::to_string(bytes) + " bytes of data for " +
                     std::to_string(v.count) + " values of " + std::to_string(width) + " bytes");
  return bytes_.substr(values, bytes);
}

namespace {

// The i-th value of `width` bytes at `p` as an unsigned integer (the bounds are checked by
// the caller, once for the whole array).
inline std::uint64_t Raw(const char* p, std::size_t width, bool swap) {
  switch (width) {
    case 1:
      return static_cast<unsigned char>(*p);
    case 2: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return swap ? __builtin_bswap16(v) : v;
    }
    case 4: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return swap ? __builtin_bswap32(v) : v;
    }
    default: {
      std::uint64_t v;
      std::memcpy(&v, p, 8);
      return swap ? __builtin_bswap64(v) : v;
    }
  }
}

constexpr bool kHostLittle = std::endian::native == std::endian::little;

}  // namespace

std::vector<double> LsdaFile::Numbers(const std::string& dir, const std::string& variable) const {
  const LsdaVariable* v = Find(dir, variable);
  if (!v) throw Error(name_, 0, "no variable " + dir + "/" + variable);
  const std::string_view d = Data(dir, variable, *v);
  const std::size_t width = LsdaTypeSize(static_cast<int>(v->type));
  const bool swap = little_ != kHostLittle;
  std::vector<double> out(v->count);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::uint64_t raw = Raw(d.data() + i * width, width, swap);
    switch (v->type) {
      case LsdaType::kR4: {
        const auto bits = static_cast<std::uint32_t>(raw);
        float f;
        std::memcpy(&f, &bits, 4);
        out[i] = f;
        break;
      }
      case LsdaType::kR8: {
        double x;
        std::memcpy(&x, &raw, 8);
        out[i] = x;
        break;
      }
      case LsdaType::kI1:
      case LsdaType::kI2:
      case LsdaType::kI4:
      case LsdaType::kI8: {
        const int shift = 64 - static_cast<int>(8 * width);
        out[i] = static_cast<double>(static_cast<std::int64_t>(raw << shift) >> shift);
        break;
      }
      default:
        out[i] = static_cast<double>(raw);
    }
  }
  return out;
}

std::vector<std::int64_t> LsdaFile::Integers(const std::string& dir,
                                             const std::string& variable) const {
  const LsdaVariable* v = Find(dir, variable);
  if (!v) throw Error(name_, 0, "no variable " + dir + "/" + variable);
  if (v->type == LsdaType::kR4 || v->type == LsdaType::kR8)
    Fail(v->offset, dir + "/" + variable + " holds reals where whole numbers belong");
  const std::string_view d = Data(dir, variable, *v);
  const std::size_t width = LsdaTypeSize(static_cast<int>(v->type));
  const bool swap = little_ != kHostLittle;
  std::vector<std::int64_t> out(v->count);
  const bool is_signed = static_cast<int>(v->type) <= 4;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::uint64_t raw = Raw(d.data() + i * width, width, swap);
    const int shift = 64 - static_cast<int>(8 * width);
    out[i] = is_signed ? static_cast<std::int64_t>(raw << shift) >> shift
                       : static_cast<std::int64_t>(raw);
  }
  return out;
}

std::string LsdaFile::Text(const std::string& dir, const std::string& variable) const {
  const LsdaVariable* v = Find(dir, variable);
  if (!v) return "";
  if (v->type != LsdaType::kI1 && v->type != LsdaType::kU1)
    Fail(v->offset, dir + "/" + variable + " is not text");
  return std::string(Data(dir, variable, *v));
}

// ---- writer -----------------------------------------------------------------------------

LsdaWriter::LsdaWriter(Layout layout) : layout_(layout) {
  out_ = std::string{static_cast<char>(8),
                     static_cast<char>(layout.length_size),
                     static_cast<char>(layout.offset_size),
                     1,
                     1,
                     static_cast<char>(layout.little_endian ? 1 : 0),
                     0,
                     0};
  Put(static_cast<std::uint64_t>(layout.length_size + 1 + layout.offset_size), layout.length_size);
  out_ += static_cast<char>(kTableOffset);
  link_at_ = out_.size();
  Put(0, layout.offset_size);
}

std::string LsdaWriter::Encode(std::uint64_t v, int size) const {
  std::string s(static_cast<std::size_t>(size), '\0');
  for (int i = 0; i < size; ++i) {
    const auto byte = static_cast<char>((v >> (8 * i)) & 0xff);
    s[static_cast<std::size_t>(layout_.little_endian ? i : size - 1 - i)] = byte;
  }
  return s;
}

void LsdaWriter::Put(std::uint64_t v, int size) { out_ += Encode(v, size); }

void LsdaWriter::Record(int command, const std::string& body) {
  Put(static_cast<std::uint64_t>(layout_.length_size) + 1 + body.size(), layout_.length_size);
  out_ += static_cast<char>(command);
  out_ += body;
}

void LsdaWriter::Cd(const std::string& path) {
  Record(kCd, path);
  cwd_ = Resolve(cwd_, path);
}

void LsdaWriter::Data(const std::string& name, LsdaType type, const std::string& payload,
                      std::uint64_t count) {
  CRASHREEL_ASSERT(name.size() < 256);
  pending_.push_back({cwd_, name, type, out_.size(), count});
  std::string body;
  body += static_cast<char>(type);
  body += static_cast<char>(name.size());
  body += name;
  body += payload;
  Record(kData, body);
}

void LsdaWriter::WriteText(const std::string& name, const std::string& text) {
  Data(name, LsdaType::kI1, text, text.size());
}

void LsdaWriter::WriteInts(const std::string& name, const std::vector<std::int64_t>& v,
                           LsdaType type) {
  const int width = static_cast<int>(LsdaTypeSize(static_cast<int>(type)));
  CRASHREEL_ASSERT(width > 0 && type != LsdaType::kR4 && type != LsdaType::kR8);
  std::string payload;
  for (std::int64_t x : v) payload += Encode(static_cast<std::uint64_t>(x), width);
  Data(name, type, payload, v.size());
}

void LsdaWriter::WriteReals(const std::string& name, const std::vector<double>& v, LsdaType type) {
  CRASHREEL_ASSERT(type == LsdaType::kR4 || type == LsdaType::kR8);
  std::string payload;
  for (double x : v) {
    if (type == LsdaType::kR4) {
      const auto f = static_cast<float>(x);
      std::uint32_t bits;
      std::memcpy(&bits, &f, 4);
      payload += Encode(bits, 4);
    } else {
      std::uint64_t bits;
      std::memcpy(&bits, &x, 8);
      payload += Encode(bits, 8);
    }
  }
  Data(name, type, payload, v.size());
}

void LsdaWriter::Flush() {
  if (pending_.empty()) return;
  const std::size_t table = out_.size();
  out_.replace(link_at_, static_cast<std::size_t>(layout_.offset_size),
               Encode(table, layout_.offset_size));
  Put(0, layout_.length_size);  // patched below
  out_ += static_cast<char>(kBeginTable);
  std::string dir;
  for (const Entry& e : pending_) {
    if (e.dir != dir) {
      Record(kCd, e.dir);
      dir = e.dir;
    }
    std::string body = e.name;
    body += static_cast<char>(e.type);
    body += Encode(e.offset, layout_.offset_size);
    body += Encode(e.count, layout_.length_size);
    Record(kVariable, body);
  }
  Put(static_cast<std::uint64_t>(layout_.length_size + 1 + layout_.offset_size),
      layout_.length_size);
  out_ += static_cast<char>(kEndTable);
  link_at_ = out_.size();
  Put(0, layout_.offset_size);
  out_.replace(table, static_cast<std::size_t>(layout_.length_size),
               Encode(out_.size() - table, layout_.length_size));
  pending_.clear();
}

const std::string& LsdaWriter::Bytes() {
  Flush();
  return out_;
}

}  // namespace crashreel
