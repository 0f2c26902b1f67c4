#pragma once
// Internal to the study store (tuner/study_store*.cpp): the checked SQLite statement, the row
// checksums and the checks shared by opening the store (study_store.cpp) and by reading and
// writing its rows (study_store_rows.cpp). Declares no SQLite type beyond its handles.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>

struct sqlite3;
struct sqlite3_stmt;

namespace smctune {

// One prepared statement, finalized on scope exit; every call checked, an error thrown as
// InputError("<context>: <SQLite's message>").
class StudyStatement {
 public:
  StudyStatement(sqlite3* db, const char* sql, std::string context);
  ~StudyStatement();
  StudyStatement(const StudyStatement&) = delete;
  StudyStatement& operator=(const StudyStatement&) = delete;
  void Text(int i, const std::string& s);
  void Blob(int i, const std::string& s);
  void Int(int i, std::int64_t v);
  void Real(int i, double v);
  /// True for a row, false when done; throws on anything else (busy, corrupt, full, ...).
  bool Step();
  void Reset();
  std::string Bytes(int col) const;
  std::int64_t Int(int col) const;
  double Real(int col) const;
  [[noreturn]] void Fail() const;

 private:
  void Check(int rc) const;
  sqlite3* db_;
  sqlite3_stmt* st_ = nullptr;
  std::string context_;
};

namespace study_store_detail {

// ---- row checksums: FNV-1a/64 over a row's fields, each length-prefixed ---------------------

class Fnv {
 public:
  Fnv& Bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ b[i]) * 1099511628211ull;
    return *this;
  }
  Fnv& Field(const std::string& s) {
    Int(static_cast<std::int64_t>(s.size()));
    return Bytes(s.data(), s.size());
  }
  Fnv& Int(std::int64_t v) { return Bytes(&v, sizeof v); }
  Fnv& Real(double v) { return Bytes(&v, sizeof v); }
  std::int64_t value() const { return static_cast<std::int64_t>(h_); }

 private:
  std::uint64_t h_ = 14695981039346656037ull;
};

/// A row count kept in meta (absent: 0). Throws InputError(damaged + ...) if it is no count.
long CountOf(const std::optional<std::string>& text, const std::string& damaged);

/// Reads every evaluation row of db into cache[kind] (kind 0 or 1), checking each row's kind
/// and checksum; returns the rows read. Throws InputError naming a damaged row.
long LoadEvaluations(sqlite3* db, const std::string& path, const std::string& damaged,
                     std::unordered_map<std::string, std::string>* cache);

}  // namespace study_store_detail
}  // namespace smctune
