#include "io/vtp.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>

#include "io/internal/polygon.hpp"
#include "io/internal/xml.hpp"
#include "io/text.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel {
namespace {

using tinyxml2::XMLElement;

std::string NumText(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// ---- base64 (RFC 4648) ---------------------------------------------------------------------
constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string Base64(std::string_view bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k)
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += n > 1 ? kAlphabet[(v >> 6) & 63] : '=';
    out += n > 2 ? kAlphabet[v & 63] : '=';
  }
  return out;
}

// Decodes each 4-character group on its own, so that blocks encoded apart (each padded) and
// blocks encoded together decode to the same bytes. Blanks are skipped.
std::string DecodeBase64(std::string_view text, const std::string& file, int line) {
  static const std::array<int, 256> table = [] {
    std::array<int, 256> t{};
    t.fill(-1);
    for (int i = 0; i < 64; ++i) t[static_cast<unsigned char>(kAlphabet[i])] = i;
    return t;
  }();
  std::string out;
  out.reserve(text.size() / 4 * 3);
  char group[4];
  int n = 0;
  for (const char c : text) {
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    if (c != '=' && table[static_cast<unsigned char>(c)] < 0)
      throw Error(file, line, std::string("binary data: '") + c + "' is not a base64 character");
    group[n++] = c;
    if (n < 4) continue;
    n = 0;
    if (group[0] == '=' || group[1] == '=' || (group[2] == '=' && group[3] != '='))
      throw Error(file, line, "binary data: misplaced '=' in base64");
    std::uint32_t v = 0;
    int pad = 0;
    for (const char g : group) {
      v <<= 6;
      if (g == '=')
        ++pad;
      else
        v |= static_cast<std::uint32_t>(table[static_cast<unsigned char>(g)]);
    }
    out += static_cast<char>((v >> 16) & 0xff);
    if (pad < 2) out += static_cast<char>((v >> 8) & 0xff);
    if (pad < 1) out += static_cast<char>(v & 0xff);
  }
  if (n != 0)
    throw Error(file, line,
                "binary data: truncated base64 (" + std::to_string(n) +
                    " characters left over; base64 comes in groups of 4)");
  return out;
}

// ---- numeric types ---------------------------------------------------------------------------
enum class Type {
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat32,
  kFloat64
};

std::optional<Type> TypeOf(std::string_view name) {
  static const std::map<std::string_view, Type> types = {
      {"Int8", Type::kInt8},       {"UInt8", Type::kUInt8},   {"Int16", Type::kInt16},
      {"UInt16", Type::kUInt16},   {"Int32", Type::kInt32},   {"UInt32", Type::kUInt32},
      {"Int64", Type::kInt64},     {"UInt64", Type::kUInt64}, {"Float32", Type::kFloat32},
      {"Float64", Type::kFloat64}, {"Char", Type::kInt8},     {"UChar", Type::kUInt8}};
  const auto it = types.find(name);
  if (it == types.end()) return std::nullopt;
  return it->second;
}

std::size_t SizeOf(Type t) {
  switch (t) {
    case Type::kInt8:
    case Type::kUInt8:
      return 1;
    case Type::kInt16:
    case Type::kUInt16:
      return 2;
    case Type::kInt32:
    case Type::kUInt32:
    case Type::kFloat32:
      return 4;
    default:
      return 8;
  }
}

template <typename T>
T Load(const char* p, bool swap) {
  std::array<char, sizeof(T)> b;
  std::memcpy(b.data(), p, sizeof(T));
  if (swap) std::reverse(b.begin(), b.end());
  T v;
  std::memcpy(&v, b.data(), sizeof(T));
  return v;
}

double ValueAt(const char* p, Type t, bool swap) {
  switch (t) {
    case Type::kInt8:
      return Load<std::int8_t>(p, swap);
    case Type::kUInt8:
      return Load<std::uint8_t>(p, swap);
    case Type::kInt16:
      return Load<std::int16_t>(p, swap);
    case Type::kUInt16:
      return Load<std::uint16_t>(p, swap);
    case Type::kInt32:
      return Load<std::int32_t>(p, swap);
    case Type::kUInt32:
      return Load<std::uint32_t>(p, swap);
    case Type::kInt64:
      return static_cast<double>(Load<std::int64_t>(p, swap));
    case Type::kUInt64:
      return static_cast<double>(Load<std::uint64_t>(p, swap));
    case Type::kFloat32:
      return Load<float>(p, swap);
    case Type::kFloat64:
      return Load<double>(p, swap);
  }
  return 0;
}

template <typename T>
void Store(std::string* out, T v, bool swap) {
  std::array<char, sizeof(T)> b;
  std::memcpy(b.data(), &v, sizeof(T));
  if (swap) std::reverse(b.begin(), b.end());
  out->append(b.data(), b.size());
}

constexpr bool kHostBig = std::endian::native == std::endian::big;

// What the <VTKFile> says about binary blocks.
struct FileLayout {
  bool swap = false;  // file byte order differs from the host's
  bool uint64_header = false;
  bool zlib = false;
};

class Reader {
 public:
  Reader(std::string file, FileLayout layout, std::string appended, bool appended_base64)
      : file_(std::move(file)),
        layout_(layout),
        appended_(std::move(appended)),
        appended_base64_(appended_base64) {}

  // The array's values as doubles (every VTK numeric type fits where crashreel uses it).
  std::vector<double> Values(const XMLElement& a) const {
    const int line = a.GetLineNum();
    const char* type_name = a.Attribute("type");
    const auto type = TypeOf(type_name ? type_name : "");
    if (!type)
      throw Error(file_, line,
                  std::string("DataArray type '") + (type_name ? type_name : "") +
                      "' is not a VTK numeric type");
    const char* format_attr = a.Attribute("format");
    const std::string_view format = format_attr ? format_attr : "ascii";
    if (format == "ascii")
      return internal::ParseNumbers(internal::ElementText(a), file_, line, "DataArray");
    std::string bytes;
    if (format == "binary") {
      bytes = Block(DecodeBase64(internal::ElementText(a), file_, line), line);
    } else if (format == "appended") {
      const std::int64_t offset = a.Int64Attribute("offset", -1);
      if (offset < 0 || static_cast<std::size_t>(offset) > appended_.size())
        throw Error(file_, line,
                    "DataArray offset " + std::to_string(offset) + " is outside the " +
                        std::to_string(appended_.size()) + " bytes of <AppendedData>");
      std::string_view rest = std::string_view(appended_).substr(static_cast<std::size_t>(offset));
      bytes = appended_base64_ ? Block(DecodeBase64(rest, file_, line), line)
                               : Block(std::string(rest), line);
    } else {
      throw Error(file_, line,
                  "DataArray format '" + std::string(format) + "' (ascii, binary or appended)");
    }
    const std::size_t size = SizeOf(*type);
    if (bytes.size() % size != 0)
      throw Error(file_, line,
                  "binary data of " + std::to_string(bytes.size()) +
                      " bytes is not a whole number of " + type_name + " values");
    std::vector<double> values(bytes.size() / size);
    for (std::size_t i = 0; i < values.size(); ++i)
      values[i] = ValueAt(bytes.data() + i * size, *type, layout_.swap);
    return values;
  }

 private:
  std::uint64_t Header(std::string_view bytes, std::size_t index, int line) const {
    const std::size_t h = layout_.uint64_header ? 8 : 4;
    if (bytes.size() < (index + 1) * h)
      throw Error(
          file_, line,
          "binary data ends inside its header (" + std::to_string(bytes.size()) + " bytes)");
    const char* p = bytes.data() + index * h;
    return layout_.uint64_header ? Load<std::uint64_t>(p, layout_.swap)
                                 : Load<std::uint32_t>(p, layout_.swap);
  }

  // One block as the header describes it: the raw bytes, or the zlib blocks inflated.
  std::string Block(std::string_view bytes, int line) const {
    constexpr std::uint64_t kLimit = 1ull << 30;  // 1 GiB of data in one array is not a mesh
    const std::size_t h = layout_.uint64_header ? 8 : 4;
    if (!layout_.zlib) {
      const std::uint64_t n = Header(bytes, 0, line);
      if (n > bytes.size() - h)
        throw Error(file_, line,
                    "binary data is shorter than its header says (" +
                        std::to_string(bytes.size() - h) + " bytes, header says " +
                        std::to_string(n) + "): truncated");
      return std::string(bytes.substr(h, n));
    }
    const std::uint64_t blocks = Header(bytes, 0, line);
    if (blocks > bytes.size())
      throw Error(file_, line,
                  "compressed data header says " + std::to_string(blocks) +
                      " blocks, more than the data could hold: corrupt");
    const std::uint64_t block_size = Header(bytes, 1, line);
    const std::uint64_t last = Header(bytes, 2, line);
    std::vector<std::uint64_t> compressed(blocks);
    std::uint64_t total_compressed = 0;
    for (std::uint64_t i = 0; i < blocks; ++i) {
      compressed[i] = Header(bytes, 3 + i, line);
      total_compressed += compressed[i];
    }
    const std::size_t start = (3 + blocks) * h;
    if (total_compressed > bytes.size() - start)
      throw Error(file_, line,
                  "compressed data is shorter than its header says (" +
                      std::to_string(bytes.size() - start) + " bytes, header says " +
                      std::to_string(total_compressed) + "): truncated");
    if (last > block_size || block_size > kLimit || (blocks > 0 && block_size * blocks > kLimit))
      throw Error(file_, line, "compressed data header has impossible block sizes: corrupt");
    std::string out;
    std::size_t at = start;
    for (std::uint64_t i = 0; i < blocks; ++i) {
      const std::uint64_t expected = (i + 1 == blocks && last != 0) ? last : block_size;
      // zlib cannot expand more than about 1032:1; a header claiming more is corrupt.
      if (expected > 1100 * compressed[i] + 1024)
        throw Error(
            file_, line,
            "compressed block " + std::to_string(i + 1) + " claims an impossible size: corrupt");
      std::string block(expected, '\0');
      uLongf length = static_cast<uLongf>(expected);
      const int rc = uncompress(reinterpret_cast<Bytef*>(block.data()), &length,
                                reinterpret_cast<const Bytef*>(bytes.data() + at),
                                static_cast<uLong>(compressed[i]));
      if (rc != Z_OK || length != expected)
        throw Error(file_, line,
                    "zlib block " + std::to_string(i + 1) + " of " + std::to_string(blocks) + ": " +
                        (rc == Z_OK ? "inflates to " + std::to_string(length) +
                                          " bytes, header says " + std::to_string(expected)
                                    : std::string(zError(rc))));
      out += block;
      at += static_cast<std::size_t>(compressed[i]);
    }
    return out;
  }

  std::string file_;
  FileLayout layout_;
  std::string appended_;
  bool appended_base64_ = false;
};

const XMLElement* ArrayNamed(const XMLElement& parent, std::string_view name) {
  for (const XMLElement* a = parent.FirstChildElement("DataArray"); a;
       a = a->NextSiblingElement("DataArray"))
    if (const char* n = a->Attribute("Name"); n && name == n) return a;
  return nullptr;
}

// Cells (polys, strips, lines) of a piece: connectivity split at offsets.
void ReadCells(const XMLElement* cells, const Reader& reader, const std::string& file,
               std::size_t first_point, std::size_t points, std::int64_t count,
               std::vector<std::vector<std::uint32_t>>* out) {
  if (!cells) {
    if (count > 0)
      throw Error(file, 0, "the piece says it has cells but has no element holding them");
    return;
  }
  const XMLElement* conn = ArrayNamed(*cells, "connectivity");
  const XMLElement* offs = ArrayNamed(*cells, "offsets");
  if (!conn || !offs) {
    if (count == 0) return;
    throw Error(
        file, cells->GetLineNum(),
        std::string("<") + cells->Name() + "> needs DataArrays named connectivity and offsets");
  }
  const std::vector<double> c = reader.Values(*conn);
  const std::vector<double> o = reader.Values(*offs);
  if (count >= 0 && o.size() != static_cast<std::size_t>(count))
    throw Error(file, offs->GetLineNum(),
                "offsets has " + std::to_string(o.size()) + " entries; the piece says " +
                    std::to_string(count) + " cells");
  std::size_t begin = 0;
  for (std::size_t k = 0; k < o.size(); ++k) {
    const double end_d = o[k];
    if (!(end_d >= static_cast<double>(begin)) || end_d > static_cast<double>(c.size()) ||
        end_d != std::floor(end_d))
      throw Error(file, offs->GetLineNum(),
                  "offsets entry " + std::to_string(k + 1) + " (" + NumText(end_d) +
                      ") is out of order or past the " + std::to_string(c.size()) +
                      " connectivity entries");
    const auto end = static_cast<std::size_t>(end_d);
    std::vector<std::uint32_t> cell;
    cell.reserve(end - begin);
    for (std::size_t i = begin; i < end; ++i) {
      const double v = c[i];
      if (!(v >= 0) || v >= static_cast<double>(points) || v != std::floor(v))
        throw Error(file, conn->GetLineNum(),
                    "connectivity entry " + std::to_string(i + 1) + " (" + NumText(v) +
                        ") indexes past the " + std::to_string(points) + " points");
      cell.push_back(static_cast<std::uint32_t>(first_point + static_cast<std::size_t>(v)));
    }
    out->push_back(std::move(cell));
    begin = end;
  }
}

}  // namespace

VtpData ParseVtp(std::string_view text, const std::string& file) {
  // Raw appended data is bytes, not XML: cut it out before parsing and keep it aside.
  std::string xml(text);
  std::string appended;
  bool appended_base64 = false;
  if (const auto tag = xml.find("<AppendedData"); tag != std::string::npos) {
    const auto close = xml.find('>', tag);
    const auto underscore = close == std::string::npos ? close : xml.find('_', close);
    const auto end = xml.rfind("</AppendedData>");
    if (close == std::string::npos || underscore == std::string::npos || end == std::string::npos ||
        end < underscore) {
      const int line = static_cast<int>(std::count(xml.begin(), xml.begin() + tag, '\n')) + 1;
      throw Error(file, line, "<AppendedData> without '_' and </AppendedData>: truncated");
    }
    const std::string_view head(xml.data() + tag, close - tag);
    appended_base64 = head.find("base64") != std::string_view::npos;
    appended = xml.substr(underscore + 1, end - underscore - 1);
    if (!appended_base64) {
      // Raw blocks run to the closing tag; the line break VTK writes before it is not data,
      // and reading past a block's header-given length never happens, so it may stay.
    }
    xml.erase(close + 1, end - close - 1);
  }
  tinyxml2::XMLDocument doc;
  internal::ParseXml(xml, file, &doc);
  const XMLElement* root = doc.RootElement();
  if (!root || std::string_view(root->Name()) != "VTKFile")
    throw Error(file, root ? root->GetLineNum() : 1, "not a VTK XML file (no <VTKFile>)");
  if (const char* type = root->Attribute("type"); !type || std::string_view(type) != "PolyData")
    throw Error(file, root->GetLineNum(),
                std::string("VTK file of type '") + (type ? type : "") +
                    "': crashreel reads PolyData (.vtp)");
  FileLayout layout;
  const char* order = root->Attribute("byte_order");
  layout.swap = (order && std::string_view(order) == "BigEndian") != kHostBig;
  if (const char* h = root->Attribute("header_type")) {
    if (std::string_view(h) == "UInt64")
      layout.uint64_header = true;
    else if (std::string_view(h) != "UInt32")
      throw Error(file, root->GetLineNum(),
                  std::string("header_type '") + h + "' (UInt32 or UInt64)");
  }
  if (const char* c = root->Attribute("compressor"); c && *c) {
    if (std::string_view(c) != "vtkZLibDataCompressor")
      throw Error(file, root->GetLineNum(),
                  std::string("compressor '") + c + "' is not supported (vtkZLibDataCompressor)");
    layout.zlib = true;
  }
  const Reader reader(file, layout, std::move(appended), appended_base64);
  const XMLElement* poly = root->FirstChildElement("PolyData");
  if (!poly) throw Error(file, root->GetLineNum(), "<VTKFile> holds no <PolyData>");
  VtpData out;
  bool any_piece = false;
  for (const XMLElement* piece = poly->FirstChildElement("Piece"); piece;
       piece = piece->NextSiblingElement("Piece")) {
    any_piece = true;
    const int line = piece->GetLineNum();
    const std::int64_t n_points = piece->Int64Attribute("NumberOfPoints", -1);
    if (n_points < 0) throw Error(file, line, "<Piece> without NumberOfPoints");
    const XMLElement* points = piece->FirstChildElement("Points");
    const XMLElement* array = points ? points->FirstChildElement("DataArray") : nullptr;
    const std::size_t first = out.points.size();
    if (n_points > 0) {
      if (!array) throw Error(file, line, "<Piece> has points but no <Points><DataArray>");
      if (array->IntAttribute("NumberOfComponents", 1) != 3)
        throw Error(file, array->GetLineNum(),
                    "the Points DataArray needs NumberOfComponents=\"3\"");
      const std::vector<double> v = reader.Values(*array);
      // Compared by division: NumberOfPoints may be any int64, three times it need not be one.
      if (v.size() % 3 != 0 || v.size() / 3 != static_cast<std::uint64_t>(n_points))
        throw Error(file, array->GetLineNum(),
                    "Points holds " + std::to_string(v.size()) +
                        " numbers; NumberOfPoints=" + std::to_string(n_points) + " needs " +
                        (n_points <= std::numeric_limits<std::int64_t>::max() / 3
                             ? std::to_string(n_points * 3)
                             : "three times as many"));
      for (std::size_t i = 0; i < v.size(); i += 3) {
        if (!std::isfinite(v[i]) || !std::isfinite(v[i + 1]) || !std::isfinite(v[i + 2]))
          throw Error(file, array->GetLineNum(),
                      "point " + std::to_string(i / 3 + 1) + " is not finite");
        out.points.emplace_back(v[i], v[i + 1], v[i + 2]);
      }
    }
    const auto n = static_cast<std::size_t>(n_points);
    ReadCells(piece->FirstChildElement("Polys"), reader, file, first, n,
              piece->Int64Attribute("NumberOfPolys", 0), &out.polys);
    ReadCells(piece->FirstChildElement("Strips"), reader, file, first, n,
              piece->Int64Attribute("NumberOfStrips", 0), &out.strips);
    ReadCells(piece->FirstChildElement("Lines"), reader, file, first, n,
              piece->Int64Attribute("NumberOfLines", 0), &out.lines);
  }
  if (!any_piece) throw Error(file, poly->GetLineNum(), "<PolyData> holds no <Piece>");
  return out;
}

std::string FormatVtp(const VtpData& data, const VtpWriteOptions& o) {
  const bool swap = o.big_endian != kHostBig;
  const bool zlib = o.encoding == VtpEncoding::kCompressed;
  const bool appended =
      o.encoding == VtpEncoding::kAppendedRaw || o.encoding == VtpEncoding::kAppendedBase64;
  const auto header_value = [&](std::string* out, std::uint64_t v) {
    if (o.uint64_header)
      Store<std::uint64_t>(out, v, swap);
    else
      Store<std::uint32_t>(out, static_cast<std::uint32_t>(v), swap);
  };
  std::string appended_data;
  // The bytes of one array: its header (the byte count, or the compressed block layout) and
  // its data (raw, or the zlib blocks one after the other).
  struct Block {
    std::string header, body;
  };
  const auto block = [&](const std::string& raw) {
    Block out;
    if (!zlib) {
      header_value(&out.header, raw.size());
      out.body = raw;
      return out;
    }
    const std::size_t bs = std::max<std::size_t>(1, o.block_size);
    const std::size_t blocks = raw.empty() ? 0 : (raw.size() + bs - 1) / bs;
    std::vector<std::size_t> sizes;
    for (std::size_t i = 0; i < blocks; ++i) {
      const std::string_view in = std::string_view(raw).substr(i * bs, bs);
      uLongf length = compressBound(static_cast<uLong>(in.size()));
      std::string z(length, '\0');
      compress2(reinterpret_cast<Bytef*>(z.data()), &length,
                reinterpret_cast<const Bytef*>(in.data()), static_cast<uLong>(in.size()), 6);
      z.resize(length);
      sizes.push_back(z.size());
      out.body += z;
    }
    header_value(&out.header, blocks);
    header_value(&out.header, bs);
    header_value(&out.header, blocks && raw.size() % bs ? raw.size() % bs : 0);
    for (const std::size_t n : sizes) header_value(&out.header, n);
    return out;
  };
  const auto array = [&](const char* type, const char* name, int components,
                         const std::vector<double>& values, bool integer, int size) {
    std::string head = std::string("        <DataArray type=\"") + type + "\" Name=\"" + name +
                       "\" NumberOfComponents=\"" + std::to_string(components) + "\" format=\"";
    if (o.encoding == VtpEncoding::kAscii) {
      std::string body;
      for (std::size_t i = 0; i < values.size(); ++i)
        body += (i % 6 == 0 ? "\n          " : " ") + NumText(values[i]);
      return head + "ascii\">" + body + "\n        </DataArray>\n";
    }
    std::string raw;
    for (const double v : values) {
      if (!integer && size == 4)
        Store<float>(&raw, static_cast<float>(v), swap);
      else if (!integer)
        Store<double>(&raw, v, swap);
      else if (size == 4)
        Store<std::int32_t>(&raw, static_cast<std::int32_t>(v), swap);
      else
        Store<std::int64_t>(&raw, static_cast<std::int64_t>(v), swap);
    }
    const Block b = block(raw);
    // VTK encodes the header and the data apart, each padded; the reader must cope.
    const std::string encoded = Base64(b.header) + Base64(b.body);
    const std::string bytes = b.header + b.body;
    if (appended) {
      const std::size_t offset = appended_data.size();
      appended_data += o.encoding == VtpEncoding::kAppendedBase64 ? encoded : bytes;
      return head + "appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
    }
    return head + "binary\">\n          " + encoded + "\n        </DataArray>\n";
  };
  const auto cells = [&](const char* tag, const std::vector<std::vector<std::uint32_t>>& list) {
    std::vector<double> conn, offs;
    for (const auto& cell : list) {
      for (const std::uint32_t i : cell) conn.push_back(i);
      offs.push_back(static_cast<double>(conn.size()));
    }
    const char* itype = o.int64_indices ? "Int64" : "Int32";
    const int isize = o.int64_indices ? 8 : 4;
    return std::string("      <") + tag + ">\n" +
           array(itype, "connectivity", 1, conn, true, isize) +
           array(itype, "offsets", 1, offs, true, isize) + "      </" + tag + ">\n";
  };
  std::vector<double> coords;
  for (const auto& p : data.points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"";
  out += o.big_endian ? "BigEndian" : "LittleEndian";
  out += std::string("\" header_type=\"") + (o.uint64_header ? "UInt64" : "UInt32") + "\"";
  if (zlib) out += " compressor=\"vtkZLibDataCompressor\"";
  out += ">\n  <PolyData>\n    <Piece NumberOfPoints=\"" + std::to_string(data.points.size()) +
         "\" NumberOfVerts=\"0\" NumberOfLines=\"" + std::to_string(data.lines.size()) +
         "\" NumberOfStrips=\"" + std::to_string(data.strips.size()) + "\" NumberOfPolys=\"" +
         std::to_string(data.polys.size()) + "\">\n      <Points>\n";
  out += array(o.float64_points ? "Float64" : "Float32", "Points", 3, coords, false,
               o.float64_points ? 8 : 4);
  out += "      </Points>\n";
  out += cells("Polys", data.polys);
  if (!data.strips.empty()) out += cells("Strips", data.strips);
  if (!data.lines.empty()) out += cells("Lines", data.lines);
  out += "    </Piece>\n  </PolyData>\n";
  if (appended)
    out += std::string("  <AppendedData encoding=\"") +
           (o.encoding == VtpEncoding::kAppendedBase64 ? "base64" : "raw") + "\">\n   _" +
           appended_data + "\n  </AppendedData>\n";
  out += "</VTKFile>\n";
  return out;
}

LoadedGeometry VtpGeometry(const VtpData& data, const std::string& file, double metres_per_unit) {
  LoadedGeometry out;
  out.format = "VTP";
  Mesh& mesh = out.mesh;
  // Weld exactly equal positions (as the assimp loader does): VTK files repeat corners per face
  // for their normals.
  struct Key {
    float x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint32_t a, b, c;
      std::memcpy(&a, &k.x, 4);
      std::memcpy(&b, &k.y, 4);
      std::memcpy(&c, &k.z, 4);
      return (static_cast<std::size_t>(a) * 73856093u) ^ (static_cast<std::size_t>(b) * 19349663u) ^
             (static_cast<std::size_t>(c) * 83492791u);
    }
  };
  std::unordered_map<Key, std::uint32_t, Hash> welded;
  std::vector<std::uint32_t> index(data.points.size());
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    const Eigen::Vector3f p = (data.points[i] * metres_per_unit).cast<float>();
    const Key k{p.x() + 0.0f, p.y() + 0.0f, p.z() + 0.0f};  // + 0.0f: -0 and 0 weld
    const auto [it, added] =
        welded.try_emplace(k, static_cast<std::uint32_t>(mesh.positions.size()));
    if (added) mesh.positions.push_back(p);
    index[i] = it->second;
  }
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  const auto edge = [&](std::uint32_t a, std::uint32_t b) {
    if (a != b) edges.insert({std::min(a, b), std::max(a, b)});
  };
  std::vector<Eigen::Vector3d> corners;
  for (const auto& poly : data.polys) {
    if (poly.size() < 3) continue;
    ++out.polygons;
    for (std::size_t k = 0; k < poly.size(); ++k)
      edge(index[poly[k]], index[poly[(k + 1) % poly.size()]]);
    if (poly.size() == 3) {
      mesh.triangles.push_back({index[poly[0]], index[poly[1]], index[poly[2]]});
      continue;
    }
    corners.clear();
    for (const std::uint32_t i : poly) corners.push_back(data.points[i]);
    for (const auto& t : internal::TriangulatePolygon(corners))
      mesh.triangles.push_back({index[poly[t[0]]], index[poly[t[1]]], index[poly[t[2]]]});
  }
  for (const auto& strip : data.strips) {
    for (std::size_t k = 2; k < strip.size(); ++k) {
      // Every other triangle of a strip is wound the other way round.
      std::array<std::uint32_t, 3> t = {index[strip[k - 2]], index[strip[k - 1]], index[strip[k]]};
      if (k % 2 == 1) std::swap(t[0], t[1]);
      mesh.triangles.push_back(t);
      ++out.polygons;
      edge(t[0], t[1]);
      edge(t[1], t[2]);
      edge(t[2], t[0]);
    }
  }
  for (const auto& line : data.lines)
    for (std::size_t k = 1; k < line.size(); ++k) {
      edge(index[line[k - 1]], index[line[k]]);
      ++out.lines;
    }
  for (const auto& [a, b] : edges) mesh.edges.push_back({a, b});
  (void)file;
  return out;
}

}  // namespace crashreel
