// CSV as pendular reads and writes it (RFC 4180 with '#' comments): quoting round-trips any text,
// line ends and a byte-order mark do not matter, malformed or non-UTF-8 text is refused with its
// line, long cells are cut in messages.
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pendular/errors.hpp"
#include "src/io/csv.hpp"

using namespace pendular;

namespace {

std::vector<std::vector<std::string>> read_all(const std::string& text, std::vector<int>* lines = nullptr) {
  std::istringstream in(text);
  io::CsvReader reader(in, "test");
  std::vector<std::vector<std::string>> records;
  while (const auto r = reader.next()) {
    records.push_back(r->fields);
    if (lines) lines->push_back(r->line);
  }
  return records;
}

std::string error_of(const std::string& text) {
  try {
    read_all(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// Names a user might give a series, each a trap for a naive reader or writer.
const std::vector<std::string> hostile = {
    "a,b", "say \"hi\"", "two\nlines", "lone\rcr",    " padded ", "#not-a-comment", "",
    "\"",  ",",          "µm ∅ 𝛿",     "tab\tinside", "'single'", "trailing,"};

}  // namespace

TEST(Csv, EveryTextRoundTripsThroughQuoting) {
  std::string text;
  for (const std::string& name : hostile) text += io::csv_line({name, "1.5", name}) + "\n";
  const auto back = read_all(text);
  ASSERT_EQ(back.size(), hostile.size());
  for (std::size_t i = 0; i < hostile.size(); ++i) {
    EXPECT_EQ(back[i], (std::vector<std::string>{hostile[i], "1.5", hostile[i]})) << "record " << i;
  }
  // a CR LF inside a quoted field is a line end, and reads back as LF
  EXPECT_EQ(read_all(io::csv_line({"cr\r\nlf"}) + "\n").front().front(), "cr\nlf");
}

TEST(Csv, PlainFieldsAreWrittenAsTheyAre) {
  EXPECT_EQ(io::csv_line({"series", "0.25", "stainless-steel-smooth", ""}), "series,0.25,stainless-steel-smooth,");
  EXPECT_EQ(io::csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(io::csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
}

TEST(Csv, LineEndsByteOrderMarkCommentsAndBlankLines) {
  std::vector<int> lines;
  const auto back =
      read_all("\xEF\xBB\xBFseries,e\r\n# a comment\r\n\r\n  \n s1 , 0.5 \r\n\"s,2\",0.25\r\nlast,", &lines);
  ASSERT_EQ(back.size(), 4u);
  EXPECT_EQ(back[0], (std::vector<std::string>{"series", "e"}));  // the mark is not part of the first name
  EXPECT_EQ(back[1], (std::vector<std::string>{"s1", "0.5"}));    // unquoted: spaces trimmed
  EXPECT_EQ(back[2], (std::vector<std::string>{"s,2", "0.25"}));
  EXPECT_EQ(back[3], (std::vector<std::string>{"last", ""}));  // a trailing comma: an empty last field
  EXPECT_EQ(lines, (std::vector<int>{1, 5, 6, 7}));
}

TEST(Csv, QuotedLineBreakKeepsTheRecordsStartLine) {
  std::vector<int> lines;
  const auto back = read_all("a,\"b\nc\"\nd,e\n", &lines);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0][1], "b\nc");
  EXPECT_EQ(lines, (std::vector<int>{1, 3}));
}

TEST(Csv, MalformedTextIsRefusedWithItsLine) {
  EXPECT_NE(error_of("a,b\n\"open,c\n").find("line 2: a quoted field is not closed"), std::string::npos);
  EXPECT_NE(error_of("a,b\nx\"y,c\n").find("line 2: a double quote inside the unquoted field"), std::string::npos);
  EXPECT_NE(error_of("a,b\n\"x\"y,c\n").find("line 2: text after a closing quote"), std::string::npos);
  const std::string latin1 = error_of("series,e\nM\xFCller,0.5\n");
  EXPECT_NE(latin1.find("test line 2: byte 2 (0xFC) is not UTF-8"), std::string::npos) << latin1;
  EXPECT_NE(error_of("a\n\xC0\xAF\n").find("line 2"), std::string::npos);          // overlong '/'
  EXPECT_NE(error_of("a\n\xED\xA0\x80\n").find("line 2"), std::string::npos);      // a surrogate
  EXPECT_NE(error_of("a\n\xF4\x90\x80\x80\n").find("line 2"), std::string::npos);  // above U+10FFFF
  EXPECT_EQ(error_of("a\n\xF0\x9D\x9B\xBF,\xE2\x88\x85\n"), "");                   // 4- and 3-byte characters
}

TEST(Csv, LongTextIsCutInMessages) {
  const std::string cell(10'000'000, 'x');
  const std::string shown = io::excerpt(cell);
  EXPECT_LT(shown.size(), 100u);
  EXPECT_NE(shown.find("10000000 bytes"), std::string::npos);
  EXPECT_EQ(io::excerpt("µµµµ", 3), "µ... (8 bytes in all)");  // cut at a character, not inside one
  EXPECT_LT(error_of("a\n" + cell + "\"\n").size(), 300u);
}
