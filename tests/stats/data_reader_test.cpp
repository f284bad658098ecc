#include "mightysim/stats/data_reader.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "mightysim/stats/error.hpp"

namespace mightysim::stats {
namespace {

std::vector<double> parse(std::string_view text, std::optional<std::string> column = {}) {
  ReadOptions o;
  o.column = std::move(column);
  return parse_values(text, "f.txt", o);
}

// The InputError message for `text`, or "" when it parses.
std::string error_of(std::string_view text, std::optional<std::string> column = {}) {
  try {
    parse(text, std::move(column));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DataReader, PlainFormat) {
  const std::vector<double> expected = {1.5, -2.0, 300.0, 0.25, 1e-3, 7.0};
  EXPECT_EQ(parse("1.5\n-2\n3e2\n.25\n+1e-3\n7."), expected);
  EXPECT_EQ(
      parse("# header comment\n1.5\n\n  -2  \n\t3e2\n   # indented comment\n.25\n+1e-3\n7.\n"),
      expected);
  EXPECT_EQ(parse("1.5\r\n-2\r\n3e2\r\n.25\r\n+1e-3\r\n7.\r\n"), expected);
  EXPECT_EQ(parse("\xEF\xBB\xBF"
                  "1\n2\n"),
            (std::vector<double>{1.0, 2.0}));
  // Digits beyond double precision are rounded, not rejected.
  EXPECT_EQ(parse("1000000000.00053431234\n1\n")[0], 1000000000.0005343);
}

TEST(DataReader, CsvWithColumn) {
  const std::string csv = "run,best,mean\n1,9671,8602.9\n2,9600.5,8500\n# comment\n\n3,9599,8400\n";
  EXPECT_EQ(parse(csv, "best"), (std::vector<double>{9671.0, 9600.5, 9599.0}));
  EXPECT_EQ(parse(csv, "mean"), (std::vector<double>{8602.9, 8500.0, 8400.0}));
  EXPECT_EQ(parse("a;b\r\n1;2\r\n3;4\r\n", "b"), (std::vector<double>{2.0, 4.0}));
  EXPECT_EQ(parse("a\tb\n1\t2\n3\t4\n", "a"), (std::vector<double>{1.0, 3.0}));
  EXPECT_EQ(parse("\"a\", \"b\"\n1, \"2\"\n3, 4\n", "b"), (std::vector<double>{2.0, 4.0}));
  EXPECT_EQ(parse("only\n1\n2\n", "only"), (std::vector<double>{1.0, 2.0}));
}

TEST(DataReader, ErrorsNameFileAndLine) {
  EXPECT_EQ(error_of(""), "f.txt:1: the file is empty; at least 2 values are needed");
  EXPECT_EQ(error_of("# nothing\n\n"), "f.txt:2: no values (only blank or comment lines)");
  EXPECT_EQ(error_of("1.5\n"), "f.txt:1: end of file after 1 value; at least 2 are needed");
  EXPECT_EQ(error_of("1\n2\nabc\n"), "f.txt:3: not a number: 'abc'");
  EXPECT_EQ(error_of("1\n\n1.2.3\n"), "f.txt:3: not a number: '1.2.3'");
  EXPECT_EQ(error_of("1\nnan\n"), "f.txt:2: NaN is not a valid value: 'nan'");
  EXPECT_EQ(error_of("1\n-inf\n"), "f.txt:2: infinity is not a valid value: '-inf'");
  EXPECT_EQ(error_of("1\nInfinity\n"), "f.txt:2: infinity is not a valid value: 'Infinity'");
  EXPECT_EQ(error_of("1\n1e999\n"), "f.txt:2: number out of the range of a double: '1e999'");
  EXPECT_EQ(error_of("1\n+-1\n"), "f.txt:2: not a number: '+-1'");
  EXPECT_EQ(error_of("1\n0x10\n"), "f.txt:2: not a number: '0x10'");
  EXPECT_EQ(error_of("1\n2 # note\n").rfind("f.txt:2: more than one field", 0), 0u);
  EXPECT_EQ(error_of("1,2\n3,4\n").rfind("f.txt:1: more than one field", 0), 0u);
  EXPECT_EQ(error_of("value\n1\n2\n"),
            "f.txt:1: not a number: 'value' (if this is a CSV header, pass --column NAME)");
  EXPECT_EQ(error_of("nan\n1\n2\n"), "f.txt:1: NaN is not a valid value: 'nan'");
  EXPECT_EQ(error_of("1\r2\n3\n"),
            "f.txt:1: carriage return inside a line (only LF or CRLF line ends)");
  EXPECT_EQ(error_of(std::string_view("1\n\0\n", 4)), "f.txt:2: NUL byte in the file");
  EXPECT_EQ(error_of("1\n\xff\n"), "f.txt:2: not a number: '\\xff'");
}

TEST(DataReader, CsvErrors) {
  EXPECT_EQ(error_of("a,b\n1,2\n3,4\n", "c"),
            "f.txt:1: no column 'c' in the CSV header (columns: a, b)");
  EXPECT_EQ(error_of("a,b\n1,2\n3;4\n", "a"),
            "f.txt:3: mixed separators: the header uses ',', this line has ';'");
  EXPECT_EQ(error_of("a,b;c\n1,2\n", "a"),
            "f.txt:1: mixed separators in the CSV header (',' and ';')");
  EXPECT_EQ(error_of("a,b\n1,2\n3\n", "a"), "f.txt:3: 1 fields, the header has 2");
  EXPECT_EQ(error_of("a,b\n1,2\n,4\n", "a"), "f.txt:3: empty value in column 'a'");
  EXPECT_EQ(error_of("a,b\n1,2\nx,4\n", "a"), "f.txt:3: not a number: 'x'");
  EXPECT_EQ(error_of("a,a\n1,2\n", "a"), "f.txt:1: column 'a' appears twice");
  EXPECT_EQ(error_of("", "a"),
            "f.txt:1: end of file without a CSV header (the file is empty or holds only "
            "comments)");
  EXPECT_EQ(error_of("a,b\n1,2\n", "a"),
            "f.txt:2: end of file after 1 value; at least 2 are needed");
  EXPECT_EQ(error_of("a,b\n\"1,2\n", "a").rfind("f.txt:2: unsupported quoting", 0), 0u);
}

TEST(DataReader, StreamAndFile) {
  std::istringstream in("1\n2\n3\n");
  EXPECT_EQ(read_values(in, "stream"), (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_THROW(read_values_file("/nonexistent/file.txt"), InputError);
  EXPECT_THROW(read_values_file("/tmp"), InputError);
}

TEST(DataReader, MinValuesIsConfigurable) {
  ReadOptions o;
  o.min_values = 1;
  EXPECT_EQ(parse_values("5\n", "f", o), (std::vector<double>{5.0}));
}

}  // namespace
}  // namespace mightysim::stats
