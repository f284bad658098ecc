#pragma once
#include <cstddef>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

// Reader of the statistics data files. Standard library only, so that it can be fuzzed on its
// own. Every rejection is an InputError whose message starts with "SOURCE:LINE: ".
//
// Plain format (default): one number per line; blank lines and lines whose first non-blank
// character is '#' are ignored; LF or CRLF line ends; an optional UTF-8 byte-order mark.
// A number is a decimal floating-point literal as std::from_chars reads it (optional sign,
// digits, optional fraction and exponent; no hex), surrounded by optional spaces or tabs.
// NaN, infinities and values out of the double range are rejected.
//
// CSV format (only with a column name): the first non-blank, non-comment line is a header;
// the separator is the one of ',' ';' or TAB that the header uses (a header with two kinds is
// rejected); every data row must have the header's number of fields and no other separator
// kind; fields may be enclosed in double quotes (no separators or quotes inside).
namespace mightysim::stats {

struct ReadOptions {
  std::optional<std::string> column;  // read this CSV column; none: plain format
  std::size_t min_values = 2;         // fewer values is an error
};

// Parses `text`; `source` names it in messages (usually the file name).
std::vector<double> parse_values(std::string_view text, std::string_view source,
                                 const ReadOptions& options = {});

std::vector<double> read_values(std::istream& in, std::string_view source,
                                const ReadOptions& options = {});

// Opens and reads a file (InputError if it cannot be opened).
std::vector<double> read_values_file(const std::string& path, const ReadOptions& options = {});

}  // namespace mightysim::stats
