#include "results/csv.hpp"

#include "core/math.hpp"

namespace smctune {

std::string CsvField(std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(s);
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  q += '"';
  return q;
}

void AppendCsvRecord(std::string* out, const std::vector<std::string>& fields) {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) *out += ',';
    *out += CsvField(fields[i]);
  }
  *out += '\n';
}

CsvReader::CsvReader(std::string text, std::string name)
    : text_(std::move(text)), name_(std::move(name)) {}

bool CsvReader::Next(std::vector<std::string>* fields) {
  const std::size_t n = text_.size();
  // Blank lines between records are skipped.
  while (pos_ < n && (text_[pos_] == '\n' || text_[pos_] == '\r')) {
    if (text_[pos_] == '\n') ++line_;
    ++pos_;
  }
  if (pos_ >= n) return false;
  record_line_ = line_;
  fields->assign(1, std::string());
  auto fail = [&](const std::string& what) -> void {
    throw InputError(name_ + " line " + std::to_string(line_) + ": " + what);
  };
  bool quoted = false, closed = false;  // in a quoted field; just after its closing quote
  bool at_start = true;                 // nothing read yet of the current field
  while (pos_ < n) {
    const char c = text_[pos_++];
    if (quoted) {
      if (c == '"') {
        if (pos_ < n && text_[pos_] == '"') {
          fields->back() += '"';
          ++pos_;
        } else {
          quoted = false;
          closed = true;
        }
      } else {
        if (c == '\n') ++line_;
        fields->back() += c;
      }
      continue;
    }
    if (c == ',') {
      fields->emplace_back();
      closed = false;
      at_start = true;
      continue;
    }
    if (c == '\n' || (c == '\r' && pos_ < n && text_[pos_] == '\n') || (c == '\r' && pos_ == n)) {
      if (c == '\r' && pos_ < n) ++pos_;
      ++line_;
      return true;
    }
    if (closed) fail("text after the closing quote of field " + std::to_string(fields->size()));
    if (c == '"') {
      if (!at_start) fail("a double quote inside unquoted field " + std::to_string(fields->size()));
      quoted = true;
      at_start = false;
      continue;
    }
    fields->back() += c;
    at_start = false;
  }
  if (quoted)
    throw InputError(name_ + " line " + std::to_string(record_line_) + ": field " +
                     std::to_string(fields->size()) + " opens a quote that never closes");
  return true;
}

}  // namespace smctune
