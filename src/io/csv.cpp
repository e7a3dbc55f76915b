#include "src/io/csv.hpp"

#include <fmt/format.h>

#include "pendular/errors.hpp"

namespace pendular::io {
namespace {

constexpr std::string_view byte_order_mark = "\xEF\xBB\xBF";

bool is_blank(char c) { return c == ' ' || c == '\t'; }

bool needs_quotes(std::string_view text) {
  if (text.empty()) return false;
  if (is_blank(text.front()) || is_blank(text.back()) || text.front() == '#') return true;
  return text.find_first_of(",\"\r\n") != std::string_view::npos;
}

std::string trimmed(std::string_view text) {
  std::size_t a = 0, b = text.size();
  while (a < b && is_blank(text[a])) ++a;
  while (b > a && is_blank(text[b - 1])) --b;
  return std::string(text.substr(a, b - a));
}

}  // namespace

std::string csv_field(std::string_view text) {
  if (!needs_quotes(text)) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

std::string csv_line(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) line += ',';
    line += csv_field(fields[i]);
  }
  return line;
}

std::string one_line(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '\n')
      out += "\\n";
    else if (c == '\r')
      out += "\\r";
    else
      out += c;
  }
  return out;
}

std::string excerpt(std::string_view text, std::size_t limit) {
  if (text.size() <= limit) return std::string(text);
  std::size_t cut = limit;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // not inside a character
  return fmt::format("{}... ({} bytes in all)", text.substr(0, cut), text.size());
}

/// UTF-8 as RFC 3629 has it: no overlong forms, no surrogates, nothing above U+10FFFF.
std::optional<std::size_t> invalid_utf8_at(std::string_view text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = s[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t length = 0;
    unsigned char low = 0x80, high = 0xBF;  // the allowed range of the second byte
    if (c >= 0xC2 && c <= 0xDF) {
      length = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      length = 3;
      if (c == 0xE0) low = 0xA0;
      if (c == 0xED) high = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      length = 4;
      if (c == 0xF0) low = 0x90;
      if (c == 0xF4) high = 0x8F;
    } else {
      return i;
    }
    if (i + length > n || s[i + 1] < low || s[i + 1] > high) return i;
    for (std::size_t k = 2; k < length; ++k) {
      if ((s[i + k] & 0xC0) != 0x80) return i;
    }
    i += length;
  }
  return std::nullopt;
}

CsvReader::CsvReader(std::istream& in, std::string source, std::function<void(const std::string&, int)> on_comment)
    : in_(in), source_(std::move(source)), on_comment_(std::move(on_comment)) {}

void CsvReader::fail(int line, const std::string& why) const {
  throw InputError(fmt::format("{} line {}: {}", source_, line, why));
}

bool CsvReader::read_line(std::string& line) {
  if (!std::getline(in_, line)) return false;
  ++line_;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line_ == 1 && line.compare(0, byte_order_mark.size(), byte_order_mark) == 0) {
    line.erase(0, byte_order_mark.size());
  }
  if (const auto at = invalid_utf8_at(line)) {
    fail(line_, fmt::format("byte {} (0x{:02X}) is not UTF-8 text; save the file as UTF-8", *at + 1,
                            static_cast<unsigned char>(line[*at])));
  }
  return true;
}

std::optional<CsvRecord> CsvReader::next() {
  std::string line;
  for (;;) {
    if (!read_line(line)) return std::nullopt;
    std::size_t first = 0;
    while (first < line.size() && is_blank(line[first])) ++first;
    if (first == line.size()) continue;
    if (line[first] == '#') {
      if (on_comment_) on_comment_(line, line_);
      continue;
    }
    break;
  }
  CsvRecord record;
  record.line = line_;
  std::size_t i = 0;
  for (;;) {  // one field per pass
    while (i < line.size() && is_blank(line[i])) ++i;
    std::string field;
    if (i < line.size() && line[i] == '"') {
      ++i;
      for (;;) {
        if (i == line.size()) {  // the quoted field goes on to the next line
          if (!read_line(line)) fail(record.line, "a quoted field is not closed before the end of the file");
          field += '\n';
          i = 0;
          continue;
        }
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        field += line[i++];
      }
      while (i < line.size() && is_blank(line[i])) ++i;
      if (i < line.size() && line[i] != ',') {
        fail(line_, fmt::format("text after a closing quote (column {}); a field is either quoted whole or not at all",
                                i + 1));
      }
    } else {
      const std::size_t end = std::min(line.find(',', i), line.size());
      const std::string_view raw(line.data() + i, end - i);
      if (raw.find('"') != std::string_view::npos) {
        fail(line_,
             fmt::format("a double quote inside the unquoted field \"{}\"; quote the field and double its quotes",
                         excerpt(raw)));
      }
      field = trimmed(raw);
      i = end;
    }
    record.fields.push_back(std::move(field));
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return record;
}

}  // namespace pendular::io
