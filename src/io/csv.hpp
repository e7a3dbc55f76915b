#pragma once
/// The one place pendular reads and writes CSV text: RFC 4180 fields (a field holding a comma, a
/// double quote, a line break, a leading or trailing space or a leading '#' is written in double
/// quotes with its quotes doubled), LF or CRLF line ends, an optional UTF-8 byte-order mark at the
/// start, and pendular's own addition: a line whose first character outside quotes is '#' is a
/// comment. Text must be UTF-8; anything else is refused with its line. A CR LF inside a quoted
/// field is a line end like any other and reads back as LF.
#include <functional>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pendular::io {

/// `text` as one CSV field: as it is where that reads back unchanged, else quoted.
[[nodiscard]] std::string csv_field(std::string_view text);

/// The fields as one CSV line (no line end).
[[nodiscard]] std::string csv_line(const std::vector<std::string>& fields);

/// `text` with its line breaks written as \n and \r: for a comment line, which a break would end.
[[nodiscard]] std::string one_line(std::string_view text);

/// At most `limit` characters of `text` for an error message (longer text ends in "...", cut at a
/// character boundary): a 10 MB cell is not echoed whole.
[[nodiscard]] std::string excerpt(std::string_view text, std::size_t limit = 60);

/// Where `text` stops being UTF-8: the byte offset of the first invalid sequence, or nothing.
[[nodiscard]] std::optional<std::size_t> invalid_utf8_at(std::string_view text);

/// One record: its fields (unquoted fields trimmed of spaces and tabs, quoted ones verbatim) and
/// the line it starts on (1-based).
struct CsvRecord {
  std::vector<std::string> fields;
  int line = 0;
};

/// Reads records one by one. Blank lines are skipped; comment lines go to `on_comment` (without
/// the line end), if given. Malformed text (an unterminated quote, a quote inside an unquoted
/// field, text after a closing quote, bytes that are not UTF-8) throws InputError naming
/// `source`, the line and the reason.
class CsvReader {
 public:
  CsvReader(std::istream& in, std::string source, std::function<void(const std::string&, int)> on_comment = {});

  /// The next record, or nothing at the end of the text.
  std::optional<CsvRecord> next();

 private:
  bool read_line(std::string& line);
  [[noreturn]] void fail(int line, const std::string& why) const;

  std::istream& in_;
  std::string source_;
  std::function<void(const std::string&, int)> on_comment_;
  int line_ = 0;
};

}  // namespace pendular::io
