#pragma once
/// @file
/// LSDA ("Livermore Software Data Archival"), the container of LS-DYNA's `binout`, read from
/// its documented layout, and a writer of it (for tests, fixtures and benchmarks).
///
/// Layout: an 8-byte header (byte 0 its length, 1 the size of record LENGTH fields, 2 of
/// OFFSET fields, 3 of COMMAND fields, 4 of TYPEID fields, 5 endianness: 1 little, 0 big,
/// 6 floating-point format: 0 IEEE, 7 unused), then records: LENGTH (of the whole record),
/// COMMAND, command data. Commands: 2 CD (a directory path, absolute or relative to the
/// current one, ".." allowed), 3 DATA (TYPEID, a one-byte name length, the name, the values),
/// 4 VARIABLE (a symbol table entry: name, TYPEID, OFFSET of its DATA record, LENGTH-sized
/// value count), 5 BEGINSYMBOLTABLE (its LENGTH spans the whole table), 6 ENDSYMBOLTABLE
/// (OFFSET of the next table, 0 for none), 7 SYMBOLTABLEOFFSET (the first record: OFFSET of
/// the first table). Types: 1 I1 (text), 2 I2, 3 I4, 4 I8, 5 U1, 6 U2, 7 U4, 8 U8, 9 R4,
/// 10 R8. The directory of variables comes from the symbol tables, followed from the first;
/// a later entry of the same variable replaces an earlier one. Values are read on demand from
/// their DATA records, whose type, name and size must agree with the table.
///
/// Errors are crashreel::Error "file: byte N: message" (N the offset of the record or field at
/// fault): a header too short or with sizes other than 1, 2, 4 or 8, a record running past
/// the end of the file (a truncated binout), a table chain that loops, an unknown type.

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace crashreel {

enum class LsdaType : std::uint8_t {
  kI1 = 1,
  kI2 = 2,
  kI4 = 3,
  kI8 = 4,
  kU1 = 5,
  kU2 = 6,
  kU4 = 7,
  kU8 = 8,
  kR4 = 9,
  kR8 = 10,
};
/// Bytes per value; 0 for an unknown type.
std::size_t LsdaTypeSize(int type);

struct LsdaVariable {
  LsdaType type = LsdaType::kI1;
  std::uint64_t count = 0;   ///< values
  std::uint64_t offset = 0;  ///< of its DATA record
};

/// One LSDA file, its bytes held in memory.
class LsdaFile {
 public:
  /// Reads the file and its symbol tables; throws crashreel::Error naming it.
  static LsdaFile Open(const std::filesystem::path& path);
  /// The same from bytes in memory; `name` names them in messages.
  static LsdaFile FromBytes(std::string bytes, const std::string& name);

  const std::string& name() const { return name_; }
  /// Bytes kept alive by `owner` (a file mapping, a string).
  static LsdaFile FromView(std::shared_ptr<const void> owner, std::string_view bytes,
                           const std::string& name);
  /// Directories ("/nodout/d000001") to their variables, by name.
  const std::map<std::string, std::map<std::string, LsdaVariable>>& directories() const {
    return dirs_;
  }
  const LsdaVariable* Find(const std::string& dir, const std::string& variable) const;
  /// The values of a numeric variable as doubles (integers converted), checked against their
  /// DATA record.
  std::vector<double> Numbers(const std::string& dir, const std::string& variable) const;
  std::vector<std::int64_t> Integers(const std::string& dir, const std::string& variable) const;
  /// A text (I1/U1) variable, as written (blanks kept).
  std::string Text(const std::string& dir, const std::string& variable) const;

 private:
  std::string_view Data(const std::string& dir, const std::string& variable,
                        const LsdaVariable& v) const;
  std::uint64_t Uint(std::size_t at, std::size_t size) const;
  [[noreturn]] void Fail(std::uint64_t at, const std::string& message) const;
  void ReadTables();

  std::string name_;
  std::shared_ptr<const void> owner_;  ///< keeps bytes_ alive (a string or a file mapping)
  std::string_view bytes_;
  std::size_t length_size_ = 8, offset_size_ = 8, command_size_ = 1, type_size_ = 1;
  bool little_ = true;
  std::map<std::string, std::map<std::string, LsdaVariable>> dirs_;
};

/// Writes an LSDA file: Cd() then Write*() per directory, Flush() to close a symbol table
/// (LS-DYNA writes one per output state), Bytes() for the whole file.
class LsdaWriter {
 public:
  struct Layout {
    int length_size = 8, offset_size = 8;
    bool little_endian = true;
  };
  LsdaWriter() : LsdaWriter(Layout{}) {}
  explicit LsdaWriter(Layout layout);
  void Cd(const std::string& path);  ///< absolute or relative (as written to the file)
  void WriteText(const std::string& name, const std::string& text);
  void WriteInts(const std::string& name, const std::vector<std::int64_t>& v,
                 LsdaType type = LsdaType::kI4);
  void WriteReals(const std::string& name, const std::vector<double>& v,
                  LsdaType type = LsdaType::kR4);
  /// Writes a symbol table of the variables written since the last one.
  void Flush();
  /// The file (flushing first).
  const std::string& Bytes();

 private:
  void Put(std::uint64_t v, int size);
  void Record(int command, const std::string& body);
  void Data(const std::string& name, LsdaType type, const std::string& payload,
            std::uint64_t count);
  std::string Encode(std::uint64_t v, int size) const;

  Layout layout_;
  std::string out_;
  std::string cwd_ = "/";
  std::size_t link_at_ = 0;  ///< where the offset of the next symbol table goes
  struct Entry {
    std::string dir, name;
    LsdaType type;
    std::uint64_t offset, count;
  };
  std::vector<Entry> pending_;
};

}  // namespace crashreel
