#pragma once
// The one text grammar of mightysim: trimming, splitting, and the number parsers and formatter
// that every config key, data file and results file goes through. The parsers throw InputError
// "KEY = 'TEXT': reason" (mightysim/core/error.hpp).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mightysim {

// `text` without leading and trailing blanks (space, tab, CR, LF).
std::string_view trim(std::string_view text);
// The fields of `text` between `separator`s (n separators give n + 1 fields, empty ones kept).
std::vector<std::string_view> split(std::string_view text, char separator);

// The one real-number grammar: blanks around it ignored, an optional leading '+' (not "+-1"),
// then a number written in full as std::from_chars reads it; nullopt for anything else, for an
// overflow and for inf or nan. parse_real, the results reader and the command line use it.
std::optional<double> to_real(std::string_view text);

// Value parsers; each names the key and the value on error. Leading and trailing blanks are
// ignored.
double parse_real(const std::string& key, const std::string& text);  // finite, from_chars
int parse_count(const std::string& key, const std::string& text);    // fits in int
std::uint64_t parse_u64(const std::string& key, const std::string& text);
bool parse_bool(const std::string& key, const std::string& text);  // true/false/1/0/yes/no/on/off
// Exactly `count` blank-separated reals.
std::vector<double> parse_reals(const std::string& key, const std::string& text, std::size_t count);

// A config range rule: throws InputError "KEY = VALUE: RULE" unless `ok` (the one message form
// of every config's validate()).
void require(bool ok, std::string_view key, double value, std::string_view rule);

// %.17g: the canonical text of a real; round-trips exactly.
std::string format_real(double value);

}  // namespace mightysim
