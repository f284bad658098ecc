#include "mightysim/stats/data_reader.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>

#include "mightysim/stats/error.hpp"

namespace mightysim::stats {

namespace {

constexpr std::string_view kSeparators = ",;\t";

[[noreturn]] void fail(std::string_view source, std::size_t line, const std::string& message) {
  throw InputError(std::string(source) + ":" + std::to_string(line) + ": " + message);
}

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

// Shown in messages: printable ASCII as is, anything else escaped, and long tokens cut.
std::string quoted(std::string_view s) {
  std::string out = "'";
  std::size_t count = 0;
  for (unsigned char c : s) {
    if (++count > 40) {
      out += "...";
      break;
    }
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    }
  }
  return out + "'";
}

double parse_number(std::string_view token, std::string_view source, std::size_t line) {
  if (token.empty()) fail(source, line, "empty value");
  std::string_view digits = token;
  // from_chars takes no leading '+'; accept one (but not "+-1").
  if (digits.front() == '+') {
    digits.remove_prefix(1);
    if (digits.empty() || digits.front() == '-' || digits.front() == '+') {
      fail(source, line, "not a number: " + quoted(token));
    }
  }
  double value = 0.0;
  const char* begin = digits.data();
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) {
    fail(source, line, "number out of the range of a double: " + quoted(token));
  }
  if (ec != std::errc() || ptr != end) {
    fail(source, line, "not a number: " + quoted(token));
  }
  if (std::isnan(value)) fail(source, line, "NaN is not a valid value: " + quoted(token));
  if (std::isinf(value)) fail(source, line, "infinity is not a valid value: " + quoted(token));
  return value;
}

// Removes one pair of enclosing double quotes; quotes anywhere else are an error.
std::string_view unquote(std::string_view field, std::string_view source, std::size_t line) {
  field = trim(field);
  if (field.size() >= 2 && field.front() == '"' && field.back() == '"') {
    field = trim(field.substr(1, field.size() - 2));
  }
  if (field.find('"') != std::string_view::npos) {
    fail(source, line, "unsupported quoting in field " + quoted(field));
  }
  return field;
}

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> fields;
  if (sep == '\0') {
    fields.push_back(line);
    return fields;
  }
  std::size_t start = 0;
  while (true) {
    const auto pos = line.find(sep, start);
    if (pos == std::string_view::npos) {
      fields.push_back(line.substr(start));
      return fields;
    }
    fields.push_back(line.substr(start, pos - start));
    start = pos + 1;
  }
}

std::string separator_name(char c) {
  if (c == '\t') return "TAB";
  return std::string("'") + c + "'";
}

class Reader {
 public:
  Reader(std::string_view text, std::string_view source, const ReadOptions& options)
      : text_(text), source_(source), options_(options) {}

  std::vector<double> run() {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") text_.remove_prefix(3);  // UTF-8 BOM
    std::size_t pos = 0;
    while (pos < text_.size()) {
      auto end = text_.find('\n', pos);
      if (end == std::string_view::npos) end = text_.size();
      std::string_view raw = text_.substr(pos, end - pos);
      pos = end + 1;
      ++line_;
      if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
      if (raw.find('\r') != std::string_view::npos) {
        fail(source_, line_, "carriage return inside a line (only LF or CRLF line ends)");
      }
      if (raw.find('\0') != std::string_view::npos) fail(source_, line_, "NUL byte in the file");
      const std::string_view content = trim(raw);
      if (content.empty() || content.front() == '#') continue;
      if (options_.column) {
        csv_line(content);
      } else {
        plain_line(content);
      }
    }
    const std::size_t last_line = line_ == 0 ? 1 : line_;
    if (options_.column && !header_seen_) {
      fail(source_, last_line,
           "end of file without a CSV header (the file is empty or holds only comments)");
    }
    if (values_.empty()) {
      fail(source_, last_line,
           text_.empty() ? std::string("the file is empty; at least ") +
                               std::to_string(options_.min_values) + " values are needed"
                         : std::string("no values (only blank or comment lines)"));
    }
    if (values_.size() < options_.min_values) {
      fail(source_, last_line,
           "end of file after " + std::to_string(values_.size()) +
               (values_.size() == 1 ? " value" : " values") + "; at least " +
               std::to_string(options_.min_values) + " are needed");
    }
    return std::move(values_);
  }

 private:
  void plain_line(std::string_view content) {
    const auto sep = content.find_first_of(kSeparators);
    const auto space = content.find(' ');
    if (sep != std::string_view::npos || space != std::string_view::npos) {
      fail(source_, line_,
           "more than one field in " + quoted(content) +
               "; a plain data file holds one number per line (for a CSV with a header, "
               "use --column NAME)");
    }
    try {
      values_.push_back(parse_number(content, source_, line_));
    } catch (const InputError& e) {
      // A word on the first line is most likely a CSV header: say how to read one.
      if (values_.empty() && first_content_line_ &&
          std::string_view(e.what()).find(": not a number: ") != std::string_view::npos) {
        throw InputError(std::string(e.what()) + " (if this is a CSV header, pass --column NAME)");
      }
      throw;
    }
    first_content_line_ = false;
  }

  void csv_line(std::string_view content) {
    if (!header_seen_) {
      header(content);
      return;
    }
    for (char c : kSeparators) {
      if (c != sep_ && content.find(c) != std::string_view::npos) {
        fail(source_, line_,
             "mixed separators: the header uses " +
                 (sep_ == '\0' ? std::string("no separator") : separator_name(sep_)) +
                 ", this line has " + separator_name(c));
      }
    }
    const auto fields = split(content, sep_);
    if (fields.size() != field_count_) {
      fail(source_, line_,
           std::to_string(fields.size()) + " fields, the header has " +
               std::to_string(field_count_));
    }
    const std::string_view field = unquote(fields[column_index_], source_, line_);
    if (field.empty()) fail(source_, line_, "empty value in column '" + *options_.column + "'");
    values_.push_back(parse_number(field, source_, line_));
  }

  void header(std::string_view content) {
    header_seen_ = true;
    for (char c : kSeparators) {
      if (content.find(c) == std::string_view::npos) continue;
      if (sep_ != '\0') {
        fail(source_, line_,
             "mixed separators in the CSV header (" + separator_name(sep_) + " and " +
                 separator_name(c) + ")");
      }
      sep_ = c;
    }
    const auto fields = split(content, sep_);
    field_count_ = fields.size();
    bool found = false;
    std::string names;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string_view name = unquote(fields[i], source_, line_);
      names += (i ? ", " : "") + std::string(name);
      if (name == *options_.column) {
        if (found) fail(source_, line_, "column '" + *options_.column + "' appears twice");
        found = true;
        column_index_ = i;
      }
    }
    if (!found) {
      fail(source_, line_,
           "no column '" + *options_.column + "' in the CSV header (columns: " + names + ")");
    }
  }

  std::string_view text_;
  std::string_view source_;
  const ReadOptions& options_;
  std::size_t line_ = 0;
  std::vector<double> values_;
  bool first_content_line_ = true;
  bool header_seen_ = false;
  char sep_ = '\0';
  std::size_t field_count_ = 0;
  std::size_t column_index_ = 0;
};

}  // namespace

std::vector<double> parse_values(std::string_view text, std::string_view source,
                                 const ReadOptions& options) {
  return Reader(text, source, options).run();
}

std::vector<double> read_values(std::istream& in, std::string_view source,
                                const ReadOptions& options) {
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(std::string(source) + ": read error");
  return parse_values(text, source, options);
}

std::vector<double> read_values_file(const std::string& path, const ReadOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  return read_values(in, path, options);
}

}  // namespace mightysim::stats
