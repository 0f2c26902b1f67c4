#pragma once
// CSV per RFC 4180: the one writer and the one reader of every CSV file smctune writes
// (history.csv, samples.csv, front.csv, trajectory.csv) or reads back (compare, report).
//
// A field that holds a comma, a double quote, CR or LF is written in double quotes with its
// quotes doubled; every other field is written as it is. Records end with "\n". The reader
// takes what the writer writes (quoted fields may hold commas, doubled quotes and line
// breaks), CRLF or LF line ends, and skips blank lines; anything else (a quote inside an
// unquoted field, text after a closing quote, an unterminated quote) is an InputError naming
// the line.

#include <string>
#include <string_view>
#include <vector>

namespace smctune {

/// s as one CSV field (quoted only when it must be).
std::string CsvField(std::string_view s);
/// Appends fields as one record: each through CsvField, joined by commas, then "\n".
void AppendCsvRecord(std::string* out, const std::vector<std::string>& fields);

class CsvReader {
 public:
  /// Reads `text`; `name` (a file name) starts every error message.
  CsvReader(std::string text, std::string name);
  /// The next record into *fields; false at the end of the text. Throws InputError
  /// "<name> line N: ...".
  bool Next(std::vector<std::string>* fields);
  /// The line on which the last record read began (1-based).
  long line() const { return record_line_; }

 private:
  std::string text_, name_;
  std::size_t pos_ = 0;
  long line_ = 1, record_line_ = 0;
};

}  // namespace smctune
