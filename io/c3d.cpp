#include "io/c3d.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include "io/output_file.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel {

namespace {

constexpr std::size_t kBlock = 512;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void Fail(const std::string& file, std::size_t offset, const std::string& message) {
  throw Error(file, 0, "byte " + std::to_string(offset) + ": " + message);
}

std::string Upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string TrimRight(std::string_view s) {
  std::size_t n = s.size();
  while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\0')) --n;
  std::size_t b = 0;
  while (b < n && s[b] == ' ') ++b;
  return std::string(s.substr(b, n - b));
}

std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

// ---- primitive decoding, per processor --------------------------------------------------------

std::uint16_t LoadLe16(const unsigned char* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint16_t LoadBe16(const unsigned char* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}
std::uint32_t LoadLe32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
std::uint32_t LoadBe32(const unsigned char* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | static_cast<std::uint32_t>(p[3]);
}

struct IntelCodec {
  static std::uint16_t U16(const unsigned char* p) { return LoadLe16(p); }
  static double F32(const unsigned char* p) { return std::bit_cast<float>(LoadLe32(p)); }
};
struct DecCodec {
  static std::uint16_t U16(const unsigned char* p) { return LoadLe16(p); }
  static double F32(const unsigned char* p) { return FromDecFloatBytes(LoadLe32(p)); }
};
struct MipsCodec {
  static std::uint16_t U16(const unsigned char* p) { return LoadBe16(p); }
  static double F32(const unsigned char* p) { return std::bit_cast<float>(LoadBe32(p)); }
};

std::int16_t AsSigned(std::uint16_t u) { return static_cast<std::int16_t>(u); }

// Bounds-checked access to the file for the header and the parameter section.
class Reader {
 public:
  Reader(std::string_view bytes, const std::string& file) : bytes_(bytes), file_(file) {}
  std::size_t size() const { return bytes_.size(); }
  const unsigned char* At(std::size_t at) const {
    return reinterpret_cast<const unsigned char*>(bytes_.data()) + at;
  }
  void set_processor(C3dProcessor p) { processor_ = p; }
  std::uint8_t U8(std::size_t at) const { return *At(at); }
  std::int8_t I8(std::size_t at) const { return static_cast<std::int8_t>(*At(at)); }
  std::uint16_t U16(std::size_t at) const {
    return processor_ == C3dProcessor::kMips ? LoadBe16(At(at)) : LoadLe16(At(at));
  }
  std::int16_t I16(std::size_t at) const { return AsSigned(U16(at)); }
  double F32(std::size_t at) const {
    switch (processor_) {
      case C3dProcessor::kDec:
        return DecCodec::F32(At(at));
      case C3dProcessor::kMips:
        return MipsCodec::F32(At(at));
      default:
        return IntelCodec::F32(At(at));
    }
  }
  std::string_view Text(std::size_t at, std::size_t n) const { return bytes_.substr(at, n); }
  const std::string& file() const { return file_; }

 private:
  std::string_view bytes_;
  const std::string& file_;
  C3dProcessor processor_ = C3dProcessor::kIntel;
};

// ---- the parameter section ---------------------------------------------------------------------

std::vector<C3dParameter> ParseParameters(const Reader& r, std::size_t begin, std::size_t end,
                                          std::vector<std::string>* group_names,
                                          std::vector<std::string>* warnings) {
  struct Pending {
    int group_id;
    C3dParameter parameter;
  };
  std::map<int, std::string> groups;
  std::vector<Pending> pending;
  std::size_t p = begin;
  while (p + 2 <= end) {
    const int length = r.I8(p);
    const int id = r.I8(p + 1);
    if (length == 0 || id == 0) break;  // the end of the records
    const std::size_t name_length = static_cast<std::size_t>(std::abs(length));
    const std::size_t offset_at = p + 2 + name_length;
    if (offset_at + 2 > end)
      Fail(r.file(), p,
           "parameter record runs past the end of the parameter section (byte " +
               std::to_string(end) + ")");
    const std::string name = Upper(r.Text(p + 2, name_length));
    const int next_offset = r.I16(offset_at);
    std::size_t q = offset_at + 2;
    auto description = [&](std::size_t at) {
      if (at >= end) return std::string();
      const std::size_t n = r.U8(at);
      return at + 1 + n <= end ? std::string(r.Text(at + 1, n)) : std::string();
    };
    if (id < 0) {
      if (groups.count(-id))
        warnings->push_back("group id " + std::to_string(-id) + " is defined twice (" +
                            groups[-id] + ", " + name + "); the first is kept");
      else
        groups[-id] = name;
    } else {
      C3dParameter param;
      param.name = name;
      param.locked = length < 0;
      param.offset = p;
      if (q + 2 > end)
        Fail(r.file(), q, "parameter " + name + " runs past the end of the parameter section");
      param.type = r.I8(q);
      if (param.type != -1 && param.type != 1 && param.type != 2 && param.type != 4)
        Fail(r.file(), q,
             "parameter " + name + " has data type " + std::to_string(param.type) +
                 " (expected -1 char, 1 byte, 2 integer or 4 float)");
      const std::size_t rank = r.U8(q + 1);
      if (rank > 7)
        Fail(r.file(), q + 1,
             "parameter " + name + " has " + std::to_string(rank) + " dimensions (at most 7)");
      q += 2;
      if (q + rank > end)
        Fail(r.file(), q, "parameter " + name + " runs past the end of the parameter section");
      std::uint64_t count = 1;
      for (std::size_t d = 0; d < rank; ++d) {
        param.dims.push_back(r.U8(q + d));
        count *= r.U8(q + d);  // at most 255^7: fits in 64 bits
      }
      q += rank;
      const std::size_t width = static_cast<std::size_t>(std::abs(param.type));
      if (count > (end - q) / width) {
        std::string shape;
        for (int d : param.dims) shape += (shape.empty() ? "" : "x") + std::to_string(d);
        Fail(r.file(), q,
             "parameter " + name + " holds " + (shape.empty() ? "1" : shape) + " values of " +
                 std::to_string(width) + " bytes, past the end of the parameter section (byte " +
                 std::to_string(end) + ")");
      }
      const std::size_t n = static_cast<std::size_t>(count);
      if (param.type == -1) {
        const std::size_t each = rank == 0 ? 1 : static_cast<std::size_t>(param.dims[0]);
        const std::size_t strings = rank == 0 ? 1 : (each == 0 ? n : n / each);
        if (each == 0) {
          std::uint64_t s = 1;
          for (std::size_t d = 1; d < rank; ++d) s *= static_cast<std::uint64_t>(param.dims[d]);
          if (s > 65535)
            Fail(r.file(), q - rank,
                 "parameter " + name + " declares " + std::to_string(s) + " empty strings");
          param.strings.assign(rank > 1 ? static_cast<std::size_t>(s) : 0, "");
        } else {
          for (std::size_t k = 0; k < strings; ++k)
            param.strings.push_back(TrimRight(r.Text(q + k * each, each)));
        }
      } else {
        param.numbers.reserve(n);
        for (std::size_t k = 0; k < n; ++k) {
          const std::size_t at = q + k * width;
          param.numbers.push_back(param.type == 1   ? static_cast<double>(r.U8(at))
                                  : param.type == 2 ? static_cast<double>(r.I16(at))
                                                    : r.F32(at));
        }
      }
      q += n * width;
      param.description = description(q);
      pending.push_back({id, std::move(param)});
    }
    if (next_offset == 0) break;  // the last record
    if (next_offset < 2)
      Fail(r.file(), offset_at,
           "record " + name + ": offset to the next record is " + std::to_string(next_offset) +
               " (it must point past itself)");
    const std::size_t next = offset_at + static_cast<std::size_t>(next_offset);
    if (next >= end) break;
    p = next;
  }
  for (const auto& [id, name] : groups) group_names->push_back(name);
  std::vector<C3dParameter> out;
  out.reserve(pending.size());
  for (Pending& e : pending) {
    const auto g = groups.find(e.group_id);
    if (g == groups.end()) {
      warnings->push_back("parameter " + e.parameter.name + " belongs to group id " +
                          std::to_string(e.group_id) + ", which is not defined; ignored");
      continue;
    }
    e.parameter.group = g->second;
    out.push_back(std::move(e.parameter));
  }
  return out;
}

std::string ParamName(const C3dParameter& p) { return p.group + ":" + p.name; }

// The first number of a parameter; nullopt when absent or empty.
std::optional<double> First(const C3dInfo& info, std::string_view group, std::string_view name) {
  const C3dParameter* p = info.Find(group, name);
  if (!p || p->numbers.empty()) return std::nullopt;
  return p->numbers[0];
}

// An int16 parameter read as unsigned (counts and block numbers go to 65535).
std::optional<std::uint32_t> Unsigned16(const C3dInfo& info, std::string_view group,
                                        std::string_view name) {
  const C3dParameter* p = info.Find(group, name);
  if (!p || p->numbers.empty()) return std::nullopt;
  const double v = p->numbers[0];
  if (p->type == 2) return static_cast<std::uint32_t>(static_cast<std::int64_t>(v) & 0xffff);
  if (!(v >= 0) || v > 65535) return std::nullopt;  // counts and blocks are 16-bit
  return static_cast<std::uint32_t>(v);
}

// A count written as a float, as an integer (negative and NaN: 0; huge: capped, so that the
// checks against the file's size refuse it).
std::uint64_t Count(double v) {
  if (!(v > 0)) return 0;
  return static_cast<std::uint64_t>(std::min(v, 1e15));
}

// NAME, NAME2, NAME3... concatenated (labels of more than 255 points and the like).
std::vector<std::string> Strings(const C3dInfo& info, std::string_view group,
                                 const std::string& name) {
  std::vector<std::string> out;
  for (int k = 1;; ++k) {
    const C3dParameter* p = info.Find(group, k == 1 ? name : name + std::to_string(k));
    if (!p) break;
    out.insert(out.end(), p->strings.begin(), p->strings.end());
  }
  return out;
}
std::vector<double> Numbers(const C3dInfo& info, std::string_view group, const std::string& name) {
  std::vector<double> out;
  for (int k = 1;; ++k) {
    const C3dParameter* p = info.Find(group, k == 1 ? name : name + std::to_string(k));
    if (!p) break;
    out.insert(out.end(), p->numbers.begin(), p->numbers.end());
  }
  return out;
}

// Unique names: missing ones numbered, repeated ones suffixed.
std::vector<std::string> Names(std::vector<std::string> labels, std::size_t count,
                               const char* prefix, const std::string& what,
                               std::vector<std::string>* warnings) {
  if (labels.size() < count && count > 0)
    warnings->push_back(what + ": " + std::to_string(labels.size()) + " labels for " +
                        std::to_string(count) + " " + prefix + "s; the others are numbered");
  labels.resize(count);
  std::map<std::string, int> seen;
  for (std::size_t k = 0; k < count; ++k) {
    if (labels[k].empty()) labels[k] = std::string(prefix) + std::to_string(k + 1);
    const int n = ++seen[labels[k]];
    if (n > 1) {
      warnings->push_back(what + ": label '" + labels[k] + "' repeats; named '" + labels[k] + "#" +
                          std::to_string(n) + "'");
      labels[k] += "#" + std::to_string(n);
    }
  }
  return labels;
}

// ---- the data section --------------------------------------------------------------------------

struct Layout {
  std::size_t points = 0, analog = 0, samples_per_frame = 0, frames = 0;
  std::size_t data_start = 0, frame_bytes = 0;
  bool floats = true;
  double metres = 0.001, scale = 1;
  bool analog_unsigned = false;
  std::vector<double> analog_offset, analog_factor;  // value_si = (raw - offset) * factor
};

template <typename Codec>
void DecodeData(std::string_view bytes, const Layout& l, bool read_analog,
                std::vector<PointTrack>* points, std::vector<Channel>* channels) {
  const auto* base = reinterpret_cast<const unsigned char*>(bytes.data()) + l.data_start;
  std::vector<Eigen::Vector3d*> out(l.points);
  for (std::size_t i = 0; i < l.points; ++i) out[i] = (*points)[i].positions.data();
  std::vector<double*> analog_out(read_analog ? l.analog : 0);
  for (std::size_t c = 0; c < analog_out.size(); ++c) analog_out[c] = (*channels)[c].values.data();
  const Eigen::Vector3d gap(kNaN, kNaN, kNaN);
  const double point_factor = l.floats ? l.metres : l.metres * l.scale;
  for (std::size_t f = 0; f < l.frames; ++f) {
    const unsigned char* p = base + f * l.frame_bytes;
    if (l.floats) {
      for (std::size_t i = 0; i < l.points; ++i, p += 16) {
        const double w = Codec::F32(p + 12);
        const Eigen::Vector3d v(Codec::F32(p), Codec::F32(p + 4), Codec::F32(p + 8));
        out[i][f] = (w >= 0 && v.allFinite()) ? Eigen::Vector3d(v * point_factor) : gap;
      }
    } else {
      for (std::size_t i = 0; i < l.points; ++i, p += 8) {
        const std::int16_t w = AsSigned(Codec::U16(p + 6));
        out[i][f] = w >= 0 ? Eigen::Vector3d(AsSigned(Codec::U16(p)) * point_factor,
                                             AsSigned(Codec::U16(p + 2)) * point_factor,
                                             AsSigned(Codec::U16(p + 4)) * point_factor)
                           : gap;
      }
    }
    if (analog_out.empty()) continue;
    for (std::size_t s = 0; s < l.samples_per_frame; ++s) {
      const std::size_t k = f * l.samples_per_frame + s;
      for (std::size_t c = 0; c < l.analog; ++c) {
        double raw;
        if (l.floats) {
          raw = Codec::F32(p);
          p += 4;
        } else {
          const std::uint16_t u = Codec::U16(p);
          raw = l.analog_unsigned ? static_cast<double>(u) : static_cast<double>(AsSigned(u));
          p += 2;
        }
        analog_out[c][k] = (raw - l.analog_offset[c]) * l.analog_factor[c];
      }
    }
  }
}

}  // namespace

std::string_view C3dProcessorName(C3dProcessor p) {
  switch (p) {
    case C3dProcessor::kIntel:
      return "Intel";
    case C3dProcessor::kDec:
      return "DEC";
    case C3dProcessor::kMips:
      return "MIPS";
  }
  return "?";
}

const C3dParameter* C3dInfo::Find(std::string_view group, std::string_view name) const {
  for (const C3dParameter& p : parameters)
    if (p.group == group && p.name == name) return &p;
  return nullptr;
}

double FromDecFloatBytes(std::uint32_t u) {
  // The file holds two little-endian 16-bit words, the first with the sign, the exponent
  // (excess 128) and the high fraction; the mantissa is 0.1fff... (hidden bit 1/2).
  const std::uint32_t bits = ((u & 0xffffu) << 16) | (u >> 16);
  const int exponent = static_cast<int>((bits >> 23) & 0xffu);
  const bool negative = (bits >> 31) != 0;
  if (exponent == 0) return negative ? kNaN : 0.0;  // zero, or the reserved operand
  // Dividing by 4 is taking 2 off the exponent while the result stays an IEEE normal.
  if (exponent > 2) return std::bit_cast<float>(bits - (2u << 23));
  const double m = static_cast<double>((bits & 0x7fffffu) | 0x800000u);
  const double v = std::ldexp(m, exponent - 152);  // m / 2^24 * 2^(e - 128)
  return negative ? -v : v;
}

std::optional<std::uint32_t> ToDecFloatBytes(double value) {
  if (!std::isfinite(value)) return std::nullopt;
  if (value == 0) return 0u;
  int e2 = 0;
  const double f = std::frexp(std::abs(value), &e2);  // f in [0.5, 1)
  auto m = static_cast<std::uint32_t>(std::llround(std::ldexp(f, 24)));
  if (m == (1u << 24)) {
    m = 1u << 23;
    ++e2;
  }
  const int exponent = e2 + 128;
  if (exponent > 255) return std::nullopt;
  if (exponent < 1) return 0u;
  const std::uint32_t bits = (value < 0 ? 0x80000000u : 0u) |
                             (static_cast<std::uint32_t>(exponent) << 23) | (m & 0x7fffffu);
  return (bits >> 16) | ((bits & 0xffffu) << 16);
}

C3dFile ParseC3d(std::string_view bytes, const std::string& file, const C3dOptions& options) {
  C3dFile result;
  C3dInfo& info = result.info;
  Run& run = result.run;
  run.source = file;
  run.title = std::filesystem::path(file).stem().string();
  std::vector<std::string>& warnings = run.warnings;
  Reader r(bytes, file);
  if (r.size() < kBlock)
    Fail(file, r.size(),
         "the file ends after " + std::to_string(r.size()) +
             " bytes, before the end of the 512-byte C3D header");
  if (r.U8(1) != 0x50) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02x", r.U8(1));
    Fail(file, 1, std::string("not a C3D file (byte 1 is ") + hex + ", a C3D header has 0x50)");
  }
  const std::size_t parameter_block = r.U8(0);
  if (parameter_block < 2)
    Fail(file, 0,
         "the parameter section is said to start at block " + std::to_string(parameter_block) +
             " (block 1 is the header)");
  const std::size_t section = (parameter_block - 1) * kBlock;
  if (section + 4 > r.size())
    Fail(file, 0,
         "the parameter section starts at block " + std::to_string(parameter_block) + " (byte " +
             std::to_string(section) + "), past the end of the file (" + std::to_string(r.size()) +
             " bytes)");
  const int processor = r.U8(section + 3);
  if (processor < 84 || processor > 86)
    Fail(file, section + 3,
         "unknown processor type " + std::to_string(processor) +
             " (expected 84 Intel, 85 DEC or 86 MIPS)");
  info.processor = static_cast<C3dProcessor>(processor);
  r.set_processor(info.processor);
  const std::size_t blocks = r.U8(section + 2);
  std::size_t section_end = blocks > 0 ? section + blocks * kBlock : r.size();
  if (section_end > r.size())
    Fail(file, section + 2,
         "the parameter section's " + std::to_string(blocks) + " blocks end at byte " +
             std::to_string(section_end) + ", past the end of the file (" +
             std::to_string(r.size()) + " bytes)");
  info.parameters = ParseParameters(r, section + 4, section_end, &info.groups, &warnings);

  // Points.
  Layout l;
  l.points = Unsigned16(info, "POINT", "USED").value_or(r.U16(2));
  const auto* scale_param = info.Find("POINT", "SCALE");
  info.point_scale = First(info, "POINT", "SCALE").value_or(r.F32(12));
  info.point_rate = First(info, "POINT", "RATE").value_or(r.F32(20));
  const auto* rate_param = info.Find("POINT", "RATE");
  l.floats = info.point_scale < 0;
  info.storage = l.floats ? C3dStorage::kFloat : C3dStorage::kInteger;
  l.scale = std::abs(info.point_scale);
  if (!l.floats && l.points > 0 && !(l.scale > 0 && std::isfinite(l.scale)))
    Fail(file, scale_param ? scale_param->offset : 12,
         "POINT:SCALE is " + Num(info.point_scale) + "; integer data needs a positive scale");
  const std::size_t word = l.floats ? 4 : 2;

  // Analog.
  l.analog = Unsigned16(info, "ANALOG", "USED").value_or(0);
  const auto* analog_rate_param = info.Find("ANALOG", "RATE");
  if (!info.Find("ANALOG", "USED")) {
    // No parameter: the header's total analog measurements per frame and samples per frame.
    const std::size_t per_frame = r.U16(18), total = r.U16(4);
    l.analog = per_frame > 0 ? total / per_frame : 0;
    l.samples_per_frame = per_frame;
  }
  if ((l.points > 0 || l.analog > 0) && !(info.point_rate > 0 && std::isfinite(info.point_rate)))
    Fail(file, rate_param ? rate_param->offset : 20,
         "POINT:RATE is " + Num(info.point_rate) + " Hz; a frame rate must be positive");
  if (l.analog > 0) {
    if (analog_rate_param && !analog_rate_param->numbers.empty()) {
      const double rate = analog_rate_param->numbers[0];
      const double ratio = rate / info.point_rate;
      const double spf = std::round(ratio);
      if (!(spf >= 1) || spf > 65535 || std::abs(ratio - spf) > 1e-6 * spf)
        Fail(file, analog_rate_param->offset,
             "ANALOG:RATE " + Num(rate) + " Hz is not a whole multiple of POINT:RATE " +
                 Num(info.point_rate) + " Hz");
      l.samples_per_frame = static_cast<std::size_t>(spf);
    } else if (l.samples_per_frame == 0) {
      l.samples_per_frame = std::max<std::size_t>(1, r.U16(18));
    }
  }
  if (l.analog == 0) l.samples_per_frame = 0;
  l.frame_bytes = l.points * 4 * word + l.analog * l.samples_per_frame * word;

  // Frames.
  std::uint64_t frames = 0;
  info.first_frame = r.U16(6);
  const C3dParameter* start = info.Find("TRIAL", "ACTUAL_START_FIELD");
  const C3dParameter* stop = info.Find("TRIAL", "ACTUAL_END_FIELD");
  auto field = [](const C3dParameter* p) {
    auto w = [&](std::size_t k) {
      return static_cast<std::uint64_t>(static_cast<std::int64_t>(p->numbers[k]) & 0xffff);
    };
    // Low word first. (The guide's formula multiplies by 65535; a 16-bit word carries 65536.)
    return p->type == 2 ? w(0) + (w(1) << 16) : Count(p->numbers[0]);
  };
  if (start && stop && start->numbers.size() >= 2 && stop->numbers.size() >= 2) {
    const std::uint64_t first = field(start), last = field(stop);
    if (last < first)
      Fail(file, stop->offset,
           "TRIAL:ACTUAL_END_FIELD " + std::to_string(last) + " is before ACTUAL_START_FIELD " +
               std::to_string(first));
    frames = last - first + 1;
    info.first_frame = static_cast<std::int64_t>(first);
  } else if (const C3dParameter* p = info.Find("POINT", "FRAMES"); p && !p->numbers.empty()) {
    frames = p->type == 4 ? Count(p->numbers[0]) : *Unsigned16(info, "POINT", "FRAMES");
    if (frames == 65535)
      if (const auto long_frames = First(info, "POINT", "LONG_FRAMES"); long_frames)
        frames = Count(*long_frames);
  } else {
    const std::uint32_t last = r.U16(8);
    frames = last >= info.first_frame ? last - static_cast<std::uint32_t>(info.first_frame) + 1 : 0;
  }
  if (info.first_frame < 1) info.first_frame = 1;  // some writers put 0: frames count from 1

  // Data start.
  const auto* data_start_param = info.Find("POINT", "DATA_START");
  const std::size_t data_block =
      Unsigned16(info, "POINT", "DATA_START").value_or(static_cast<std::uint32_t>(r.U16(16)));
  if (data_block < 2)
    Fail(file, data_start_param ? data_start_param->offset : 16,
         "the data section is said to start at block " + std::to_string(data_block));
  l.data_start = (data_block - 1) * kBlock;
  info.data_start = l.data_start;
  if (l.frame_bytes > 0 && frames > 0) {
    if (l.data_start > r.size())
      Fail(file, data_start_param ? data_start_param->offset : 16,
           "the data section starts at block " + std::to_string(data_block) + " (byte " +
               std::to_string(l.data_start) + "), past the end of the file (" +
               std::to_string(r.size()) + " bytes)");
    const std::size_t available = r.size() - l.data_start;
    const std::size_t whole = available / l.frame_bytes;
    if (frames > whole) {
      const std::size_t end_of_whole = l.data_start + whole * l.frame_bytes;
      const std::string declared = "of the " + std::to_string(frames) + " frames declared (" +
                                   std::to_string(l.frame_bytes) + " bytes each from byte " +
                                   std::to_string(l.data_start) + ")";
      if (available % l.frame_bytes != 0 || whole == 0)
        Fail(file, end_of_whole,
             "the file ends inside frame " + std::to_string(whole + 1) + " " + declared +
                 ": truncated");
      if (!options.allow_fewer_frames)
        Fail(file, end_of_whole,
             "the data section holds " + std::to_string(whole) + " whole frames " + declared);
      warnings.push_back("the data section holds " + std::to_string(whole) + " whole frames " +
                         declared + "; read " + std::to_string(whole));
      frames = whole;
    }
  } else if (l.frame_bytes == 0) {
    frames = 0;
  }
  l.frames = static_cast<std::size_t>(frames);
  info.frames = l.frames;
  info.point_count = l.points;
  info.analog_count = l.analog;
  info.analog_samples_per_frame = static_cast<int>(l.samples_per_frame);
  info.analog_rate = info.point_rate * static_cast<double>(l.samples_per_frame);

  // Units and names.
  const auto units = Strings(info, "POINT", "UNITS");
  for (const std::string& u : units)
    if (!u.empty()) {
      if (info.point_units.empty())
        info.point_units = u;
      else if (u != info.point_units) {
        warnings.push_back("POINT:UNITS lists '" + info.point_units + "' and '" + u +
                           "'; all points are read in " + info.point_units);
        break;
      }
    }
  if (info.point_units.empty()) {
    info.point_units = "mm";
    if (l.points > 0) warnings.push_back("no POINT:UNITS; points read as mm");
  }
  if (const auto m = LengthToMetres(info.point_units))
    l.metres = *m;
  else
    Fail(file, info.Find("POINT", "UNITS")->offset,
         "POINT:UNITS '" + info.point_units + "' is not a length unit (" +
             std::string(LengthUnitNames()) + ")");
  const auto labels =
      Names(Strings(info, "POINT", "LABELS"), l.points, "POINT", "POINT:LABELS", &warnings);

  const double period = 1.0 / info.point_rate;
  const double t0 = static_cast<double>(info.first_frame - 1) * period;
  const auto time =
      l.frames > 0 ? TimeBase::Uniform(t0, period, l.frames) : std::make_shared<const TimeBase>();
  run.points.resize(l.points);
  // All the positions in one mapping (see sim/kinematics/bulk_memory.hpp: page faults, not
  // decoding, were most of the time of a long file).
  const auto arena = std::make_shared<BulkArena>(
      l.points * (l.frames * sizeof(Eigen::Vector3d) + alignof(Eigen::Vector3d)));
  for (std::size_t i = 0; i < l.points; ++i) {
    run.points[i].positions = PointPositions(BulkAllocator<Eigen::Vector3d>(arena));
    run.points[i].name = labels[i];
    run.points[i].source = file + " point " + std::to_string(i + 1);
    run.points[i].time = time;
    run.points[i].positions.resize(l.frames);
  }

  const bool read_analog = options.analog && l.analog > 0;
  if (read_analog) {
    const auto analog_labels =
        Names(Strings(info, "ANALOG", "LABELS"), l.analog, "ANALOG", "ANALOG:LABELS", &warnings);
    const auto descriptions = Strings(info, "ANALOG", "DESCRIPTIONS");
    const auto analog_units = Strings(info, "ANALOG", "UNITS");
    auto scales = Numbers(info, "ANALOG", "SCALE");
    auto offsets = Numbers(info, "ANALOG", "OFFSET");
    if (scales.size() < l.analog)
      warnings.push_back("ANALOG:SCALE has " + std::to_string(scales.size()) + " values for " +
                         std::to_string(l.analog) + " channels; the others use 1");
    if (offsets.size() < l.analog)
      warnings.push_back("ANALOG:OFFSET has " + std::to_string(offsets.size()) + " values for " +
                         std::to_string(l.analog) + " channels; the others use 0");
    scales.resize(l.analog, 1.0);
    offsets.resize(l.analog, 0.0);
    const double gen_scale = First(info, "ANALOG", "GEN_SCALE").value_or(1.0);
    if (const C3dParameter* f = info.Find("ANALOG", "FORMAT"); f && !f->strings.empty())
      l.analog_unsigned = Upper(f->strings[0]) == "UNSIGNED";
    const auto analog_time =
        l.frames > 0 ? TimeBase::Uniform(t0, period / static_cast<double>(l.samples_per_frame),
                                         l.frames * l.samples_per_frame)
                     : std::make_shared<const TimeBase>();
    run.channels.resize(l.analog);
    l.analog_offset.resize(l.analog);
    l.analog_factor.resize(l.analog);
    for (std::size_t c = 0; c < l.analog; ++c) {
      Channel& ch = run.channels[c];
      ch.name = analog_labels[c];
      if (c < descriptions.size()) ch.description = descriptions[c];
      ch.unit_of_origin = c < analog_units.size() ? analog_units[c] : "";
      double to_si = 1;
      if (const auto unit = ParseUnit(ch.unit_of_origin)) {
        ch.quantity = unit->quantity;
        to_si = unit->to_si;
      }
      ch.source = file + " analog channel " + std::to_string(c + 1);
      ch.time = analog_time;
      ch.values.resize(l.frames * l.samples_per_frame);
      // Integer offsets of unsigned data are unsigned words too.
      l.analog_offset[c] = l.analog_unsigned && offsets[c] < 0 ? offsets[c] + 65536 : offsets[c];
      l.analog_factor[c] = scales[c] * gen_scale * to_si;
    }
  }
  if (l.frames > 0) {
    switch (info.processor) {
      case C3dProcessor::kIntel:
        DecodeData<IntelCodec>(bytes, l, read_analog, &run.points, &run.channels);
        break;
      case C3dProcessor::kDec:
        DecodeData<DecCodec>(bytes, l, read_analog, &run.points, &run.channels);
        break;
      case C3dProcessor::kMips:
        DecodeData<MipsCodec>(bytes, l, read_analog, &run.points, &run.channels);
        break;
    }
  }
  return result;
}

C3dFile ReadC3dFile(const std::filesystem::path& path, const C3dOptions& options) {
  // The file is mapped, not copied: the reader touches each byte once, from the page cache.
  const std::string name = path.string();
  const int fd = ::open(name.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw Error(name, 0, std::string("cannot open: ") + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    throw Error(name, 0, std::string("cannot read: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw Error(name, 0, "not a regular file");
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size == 0) return ParseC3d({}, name, options);
  void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  if (map == MAP_FAILED) throw Error(name, 0, std::string("cannot read: ") + std::strerror(errno));
  struct Unmapper {
    void* at;
    std::size_t size;
    ~Unmapper() { ::munmap(at, size); }
  } unmapper{map, size};
  return ParseC3d(std::string_view(static_cast<const char*>(map), size), name, options);
}

Run ReadC3d(const std::filesystem::path& path, const C3dOptions& options) {
  return std::move(ReadC3dFile(path, options).run);
}

// ---- writing -----------------------------------------------------------------------------------

namespace {

class Encoder {
 public:
  explicit Encoder(C3dProcessor p) : processor_(p) {}
  void U8(std::string* out, int v) const { out->push_back(static_cast<char>(v & 0xff)); }
  void I16(std::string* out, long v) const {
    const auto u = static_cast<std::uint16_t>(v & 0xffff);
    if (processor_ == C3dProcessor::kMips) {
      out->push_back(static_cast<char>(u >> 8));
      out->push_back(static_cast<char>(u & 0xff));
    } else {
      out->push_back(static_cast<char>(u & 0xff));
      out->push_back(static_cast<char>(u >> 8));
    }
  }
  void F32(std::string* out, double v) const {
    std::uint32_t bits;
    if (processor_ == C3dProcessor::kDec) {
      const auto dec = ToDecFloatBytes(v);
      if (!dec) throw Error("value " + Num(v) + " cannot be written as a DEC (VAX) float");
      bits = *dec;  // already in file byte order, little-endian
    } else {
      bits = std::bit_cast<std::uint32_t>(static_cast<float>(v));
    }
    if (processor_ == C3dProcessor::kMips) {
      for (int s = 24; s >= 0; s -= 8) out->push_back(static_cast<char>((bits >> s) & 0xff));
    } else {
      for (int s = 0; s <= 24; s += 8) out->push_back(static_cast<char>((bits >> s) & 0xff));
    }
  }

 private:
  C3dProcessor processor_;
};

C3dParameter Numeric(std::string group, std::string name, int type, std::vector<double> values,
                     bool scalar = false) {
  C3dParameter p;
  p.group = std::move(group);
  p.name = std::move(name);
  p.type = type;
  if (!scalar) p.dims = {static_cast<int>(values.size())};
  p.numbers = std::move(values);
  return p;
}

C3dParameter Text(std::string group, std::string name, std::vector<std::string> strings) {
  C3dParameter p;
  p.group = std::move(group);
  p.name = std::move(name);
  p.type = -1;
  std::size_t width = 1;
  for (const auto& s : strings) width = std::max(width, s.size());
  p.dims = {static_cast<int>(width), static_cast<int>(strings.size())};
  p.strings = std::move(strings);
  return p;
}

// Splits a list parameter into NAME, NAME2, ... of at most 255 entries each.
void AddChunked(std::vector<C3dParameter>* out, const C3dParameter& whole) {
  const std::size_t n = whole.type == -1 ? whole.strings.size() : whole.numbers.size();
  for (std::size_t begin = 0, k = 1; begin < n || (n == 0 && k == 1); begin += 255, ++k) {
    const std::size_t end = std::min(n, begin + 255);
    C3dParameter p = whole;
    if (k > 1) p.name += std::to_string(k);
    if (whole.type == -1) {
      p.strings.assign(whole.strings.begin() + static_cast<std::ptrdiff_t>(begin),
                       whole.strings.begin() + static_cast<std::ptrdiff_t>(end));
      p.dims.back() = static_cast<int>(end - begin);
    } else {
      p.numbers.assign(whole.numbers.begin() + static_cast<std::ptrdiff_t>(begin),
                       whole.numbers.begin() + static_cast<std::ptrdiff_t>(end));
      p.dims = {static_cast<int>(end - begin)};
    }
    out->push_back(std::move(p));
    if (n == 0) break;
  }
}

void EncodeRecord(const Encoder& e, int id, const C3dParameter& p, std::string* out) {
  if (p.name.empty() || p.name.size() > 127)
    throw Error("C3D parameter name '" + p.name + "' must have 1 to 127 characters");
  const auto name_length = static_cast<int>(p.name.size());
  e.U8(out, p.locked ? -name_length : name_length);
  e.U8(out, id);
  out->append(p.name);
  std::string body;
  e.U8(&body, p.type);
  e.U8(&body, static_cast<int>(p.dims.size()));
  std::size_t count = 1;
  for (int d : p.dims) {
    if (d < 0 || d > 255)
      throw Error("C3D parameter " + ParamName(p) + ": dimension " + std::to_string(d) +
                  " is outside 0..255");
    e.U8(&body, d);
    count *= static_cast<std::size_t>(d);
  }
  if (p.type == -1) {
    const std::size_t each = p.dims.empty() ? 1 : static_cast<std::size_t>(p.dims[0]);
    const std::size_t strings = each == 0 ? 0 : count / each;
    for (std::size_t k = 0; k < strings; ++k) {
      std::string s = k < p.strings.size() ? p.strings[k] : "";
      s.resize(each, ' ');
      body += s;
    }
  } else {
    if (p.numbers.size() != count)
      throw Error("C3D parameter " + ParamName(p) + ": " + std::to_string(p.numbers.size()) +
                  " values for dimensions of " + std::to_string(count));
    for (double v : p.numbers) {
      if (p.type == 1)
        e.U8(&body, static_cast<int>(v));
      else if (p.type == 2)
        e.I16(&body, static_cast<long>(std::llround(v)));
      else
        e.F32(&body, v);
    }
  }
  const std::string description = p.description.substr(0, 255);
  e.U8(&body, static_cast<int>(description.size()));
  body += description;
  if (body.size() + 2 > 32767)
    throw Error("C3D parameter " + ParamName(p) + " is too large for one record");
  e.I16(out, static_cast<long>(body.size() + 2));
  *out += body;
}

std::string EncodeParameters(const Encoder& e, const std::vector<C3dParameter>& params) {
  std::vector<std::string> groups;
  for (const auto& p : params)
    if (std::find(groups.begin(), groups.end(), p.group) == groups.end()) groups.push_back(p.group);
  std::string out;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const int id = static_cast<int>(g + 1);
    const auto& name = groups[g];
    e.U8(&out, static_cast<int>(name.size()));
    e.U8(&out, -id);
    out += name;
    e.I16(&out, 3);
    e.U8(&out, 0);
    for (const auto& p : params)
      if (p.group == name) EncodeRecord(e, id, p, &out);
  }
  return out;
}

bool SameTimes(const TimeBase& a, const TimeBase& b) {
  if (&a == &b) return true;
  return a.times == b.times;
}

}  // namespace

std::string FormatC3d(const std::vector<PointTrack>& points, const std::vector<Channel>& analog,
                      const C3dWriteOptions& options) {
  if (points.empty() && analog.empty()) throw Error("a C3D file needs points or analog channels");
  const TimeBase* frame_time = points.empty() ? analog[0].time.get() : points[0].time.get();
  if (!frame_time || frame_time->times.empty())
    throw Error("C3D: the points have no samples to write");
  for (const PointTrack& p : points)
    if (!p.time || !SameTimes(*p.time, *frame_time) ||
        p.positions.size() != frame_time->times.size())
      throw Error("C3D: point " + p.name + " does not share the first point's time base");
  const std::size_t frames = frame_time->times.size();
  double period = frame_time->interval;
  if (frames == 1 && !analog.empty() && points.empty()) period = analog[0].time->interval;
  if (!(period > 0))
    throw Error("C3D: the samples must be uniform (a C3D file has one frame rate)");
  const double rate = 1.0 / period;
  const double t0 = frame_time->times.front();
  const double first_exact = t0 * rate + 1;
  const std::int64_t first_frame = std::llround(first_exact);
  if (first_frame < 1 || std::abs(first_exact - static_cast<double>(first_frame)) > 1e-6)
    throw Error("C3D: the first sample at t = " + Num(t0) +
                " s is not a frame time (f - 1) / rate with f >= 1");
  std::size_t spf = 0;
  if (!analog.empty()) {
    const TimeBase& at = *analog[0].time;
    for (const Channel& c : analog)
      if (!c.time || !SameTimes(*c.time, at) || c.values.size() != at.times.size())
        throw Error("C3D: analog channel " + c.name + " does not share the first channel's time");
    if (!(at.interval > 0)) throw Error("C3D: the analog samples must be uniform");
    const double ratio = period / at.interval;
    spf = static_cast<std::size_t>(std::llround(ratio));
    if (spf < 1 || std::abs(ratio - static_cast<double>(spf)) > 1e-6 * static_cast<double>(spf))
      throw Error("C3D: the analog rate " + Num(1 / at.interval) +
                  " Hz is not a whole multiple of the point rate " + Num(rate) + " Hz");
    if (at.times.size() != frames * spf || std::abs(at.times.front() - t0) > 1e-9)
      throw Error("C3D: the analog channels must cover the point frames, " + std::to_string(spf) +
                  " samples per frame from t = " + Num(t0) + " s");
  }
  const auto metres = LengthToMetres(options.point_units);
  if (!metres)
    throw Error("C3D: point units '" + options.point_units + "' are not one of " +
                std::string(LengthUnitNames()));
  const bool floats = options.storage == C3dStorage::kFloat;
  double scale = options.point_scale;
  if (!(scale > 0)) {
    double largest = 0;
    for (const PointTrack& p : points)
      for (const Eigen::Vector3d& v : p.positions)
        if (v.allFinite()) largest = std::max(largest, v.cwiseAbs().maxCoeff() / *metres);
    scale = largest > 0 ? largest / 32000 : 1;
  }
  if (points.size() > 65535 || analog.size() > 65535)
    throw Error("C3D: at most 65535 points and 65535 analog channels");

  // Analog scaling and units.
  std::vector<C3dAnalogScaling> scaling = options.analog_scaling;
  if (!scaling.empty() && scaling.size() != analog.size())
    throw Error("C3D: " + std::to_string(scaling.size()) + " analog scalings for " +
                std::to_string(analog.size()) + " channels");
  std::vector<std::string> units(analog.size());
  std::vector<double> unit_factor(analog.size(), 1.0);
  for (std::size_t c = 0; c < analog.size(); ++c) {
    const auto u = ParseUnit(analog[c].unit_of_origin);
    if (analog[c].quantity == Quantity::kDimensionless) {
      units[c] = analog[c].unit_of_origin;
    } else if (u && u->quantity == analog[c].quantity) {
      units[c] = analog[c].unit_of_origin;
      unit_factor[c] = u->to_si;
    } else {
      units[c] = std::string(SiUnit(analog[c].quantity));
    }
  }
  const double gen = options.analog_gen_scale;
  if (!(gen != 0) || !std::isfinite(gen)) throw Error("C3D: ANALOG:GEN_SCALE must be nonzero");
  if (scaling.empty()) {
    scaling.resize(analog.size());
    if (!floats)
      for (std::size_t c = 0; c < analog.size(); ++c) {
        double largest = 0;
        for (double v : analog[c].values)
          if (std::isfinite(v)) largest = std::max(largest, std::abs(v / unit_factor[c]));
        scaling[c].scale = largest > 0 ? largest / 32000 / gen : 1;
      }
  }
  for (const auto& s : scaling)
    if (s.offset != std::round(s.offset) || std::abs(s.offset) > 32767 || !(s.scale != 0))
      throw Error("C3D: an analog offset must be an integer within +-32767 and a scale nonzero");

  // Parameters.
  std::vector<C3dParameter> params;
  params.push_back(Numeric("POINT", "USED", 2, {static_cast<double>(points.size())}, true));
  params.push_back(Numeric("POINT", "SCALE", 4, {floats ? -scale : scale}, true));
  params.push_back(Numeric("POINT", "RATE", 4, {rate}, true));
  const std::size_t data_start_index = params.size();
  params.push_back(Numeric("POINT", "DATA_START", 2, {0}, true));
  params.push_back(Numeric(
      "POINT", "FRAMES", 2,
      {static_cast<double>(static_cast<std::int16_t>(std::min<std::size_t>(frames, 65535)))},
      true));
  std::vector<std::string> labels;
  for (const PointTrack& p : points) labels.push_back(p.name);
  AddChunked(&params, Text("POINT", "LABELS", labels));
  params.push_back(Text("POINT", "UNITS", {options.point_units}));
  params.back().dims.pop_back();  // one string
  params.push_back(Numeric("ANALOG", "USED", 2, {static_cast<double>(analog.size())}, true));
  if (!analog.empty()) {
    params.push_back(Numeric("ANALOG", "RATE", 4, {rate * static_cast<double>(spf)}, true));
    params.push_back(Numeric("ANALOG", "GEN_SCALE", 4, {gen}, true));
    std::vector<double> scales, offsets;
    std::vector<std::string> names, descriptions;
    for (std::size_t c = 0; c < analog.size(); ++c) {
      scales.push_back(scaling[c].scale);
      offsets.push_back(scaling[c].offset);
      names.push_back(analog[c].name);
      descriptions.push_back(analog[c].description);
    }
    AddChunked(&params, Numeric("ANALOG", "SCALE", 4, scales));
    AddChunked(&params, Numeric("ANALOG", "OFFSET", 2, offsets));
    AddChunked(&params, Text("ANALOG", "LABELS", names));
    AddChunked(&params, Text("ANALOG", "DESCRIPTIONS", descriptions));
    AddChunked(&params, Text("ANALOG", "UNITS", units));
  }
  const std::int64_t last_frame = first_frame + static_cast<std::int64_t>(frames) - 1;
  if (last_frame > 65535) {
    auto words = [](std::int64_t v) {
      return std::vector<double>{
          static_cast<double>(static_cast<std::int16_t>(static_cast<std::uint16_t>(v & 0xffff))),
          static_cast<double>(
              static_cast<std::int16_t>(static_cast<std::uint16_t>((v >> 16) & 0xffff)))};
    };
    params.push_back(Numeric("TRIAL", "ACTUAL_START_FIELD", 2, words(first_frame)));
    params.push_back(Numeric("TRIAL", "ACTUAL_END_FIELD", 2, words(last_frame)));
  }
  for (const C3dParameter& extra : options.extra_parameters) {
    auto same = std::find_if(params.begin(), params.end(), [&](const C3dParameter& p) {
      return p.group == extra.group && p.name == extra.name;
    });
    if (same == params.begin() + static_cast<std::ptrdiff_t>(data_start_index))
      throw Error("C3D: POINT:DATA_START is the writer's to set");
    if (same != params.end())
      *same = extra;
    else
      params.push_back(extra);
  }

  const Encoder e(options.processor);
  // Encode once to learn the section's size, then again with POINT:DATA_START filled in.
  std::string records = EncodeParameters(e, params);
  const std::size_t blocks = (4 + records.size() + kBlock - 1) / kBlock;
  if (blocks > 255) throw Error("C3D: the parameters need more than 255 blocks");
  const std::size_t data_block = 2 + blocks;
  params[data_start_index].numbers = {static_cast<double>(data_block)};
  records = EncodeParameters(e, params);

  std::string out;
  const std::size_t frame_words = points.size() * 4 + analog.size() * spf;
  out.reserve(kBlock * data_block + frames * frame_words * (floats ? 4 : 2) + kBlock);
  // Header block.
  e.U8(&out, 2);
  e.U8(&out, 0x50);
  e.I16(&out, static_cast<long>(points.size()));
  e.I16(&out, static_cast<long>(analog.size() * spf));
  e.I16(&out, static_cast<long>(std::min<std::int64_t>(first_frame, 65535)));
  e.I16(&out, static_cast<long>(std::min<std::int64_t>(last_frame, 65535)));
  e.I16(&out, 0);  // maximum interpolation gap
  e.F32(&out, floats ? -scale : scale);
  e.I16(&out, static_cast<long>(data_block));
  e.I16(&out, static_cast<long>(spf));
  e.F32(&out, rate);
  out.resize(kBlock, '\0');
  // Parameter section.
  e.U8(&out, 1);
  e.U8(&out, 0x50);
  e.U8(&out, static_cast<int>(blocks));
  e.U8(&out, static_cast<int>(options.processor));
  out += records;
  out.resize(kBlock * (data_block - 1), '\0');
  // Data.
  std::vector<double> analog_factor(analog.size());
  for (std::size_t c = 0; c < analog.size(); ++c)
    analog_factor[c] = 1.0 / (unit_factor[c] * scaling[c].scale * gen);
  for (std::size_t f = 0; f < frames; ++f) {
    for (const PointTrack& p : points) {
      const Eigen::Vector3d& v = p.positions[f];
      const bool valid = v.allFinite();
      if (floats) {
        for (int a = 0; a < 3; ++a) e.F32(&out, valid ? v[a] / *metres : 0.0);
        e.F32(&out, valid ? 0.0 : -1.0);
      } else {
        for (int a = 0; a < 3; ++a) {
          const double counts = valid ? std::round(v[a] / *metres / scale) : 0;
          if (std::abs(counts) > 32767)
            throw Error("C3D: point " + p.name + " at t = " + Num(frame_time->times[f]) +
                        " s is beyond 32767 counts of POINT:SCALE " + Num(scale));
          e.I16(&out, static_cast<long>(counts));
        }
        e.I16(&out, valid ? 0 : -1);
      }
    }
    for (std::size_t s = 0; s < spf; ++s)
      for (std::size_t c = 0; c < analog.size(); ++c) {
        const double v = analog[c].values[f * spf + s];
        const double raw =
            std::isfinite(v) ? v * analog_factor[c] + scaling[c].offset : scaling[c].offset;
        if (floats) {
          e.F32(&out, raw);
        } else {
          const double counts = std::round(raw);
          if (std::abs(counts) > 32767)
            throw Error("C3D: analog channel " + analog[c].name + " at sample " +
                        std::to_string(f * spf + s) + " is beyond 32767 counts");
          e.I16(&out, static_cast<long>(counts));
        }
      }
  }
  out.resize((out.size() + kBlock - 1) / kBlock * kBlock, '\0');
  return out;
}

void WriteC3d(const std::vector<PointTrack>& points, const std::vector<Channel>& analog,
              const std::filesystem::path& path, const C3dWriteOptions& options) {
  const std::string bytes = FormatC3d(points, analog, options);
  OutputFile output(path);
  {
    std::ofstream out(output.temp_path(), std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw Error(path.string(), 0, "cannot write");
  }
  output.Commit();
}

void WriteC3d(const Run& run, const std::filesystem::path& path, const C3dWriteOptions& options) {
  WriteC3d(run.points, run.channels, path, options);
}

}  // namespace crashreel
