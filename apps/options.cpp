#include "options.hpp"

#include <fmt/core.h>

#include <cctype>
#include <sstream>
#include <string_view>

#include "mightysim/core/error.hpp"
#include "mightysim/core/io.hpp"
#include "mightysim/experiment/study.hpp"

namespace mightysim {

void add_parameter_options(po::options_description& description,
                           const std::vector<Parameter>& table) {
  for (const auto& p : table)
    description.add_options()(p.key.c_str(), po::value<std::vector<std::string>>(), p.help.c_str());
}

po::parsed_options parse_arguments(const std::vector<std::string>& args,
                                   const po::options_description& description,
                                   const po::positional_options_description* positional) {
  namespace style = po::command_line_style;
  // Without a positional description Boost keeps the arguments that are not options, with an
  // empty key, and store() drops them silently; they are named here instead.
  po::parsed_options parsed = po::command_line_parser(args)
                                  .options(description)
                                  .style(style::unix_style & ~style::allow_guessing)
                                  .run();
  for (auto& option : parsed.options) {
    if (!option.string_key.empty()) continue;
    const auto index = static_cast<unsigned>(option.position_key);
    if (!positional || index >= positional->max_total_count())
      throw InputError(fmt::format("unexpected argument '{}'", option.original_tokens.empty()
                                                                   ? std::string()
                                                                   : option.original_tokens[0]));
    option.string_key = positional->name_for_position(index);
  }
  return parsed;
}

void parse_command_line(const std::vector<std::string>& args,
                        const po::options_description& description, po::variables_map& vm,
                        OptionSources& sources) {
  const po::parsed_options parsed = parse_arguments(args, description);
  for (const auto& option : parsed.options) sources.from_command_line.insert(option.string_key);
  po::store(parsed, vm);
}

void parse_config_file(const std::string& path, const po::options_description& file_options,
                       po::variables_map& vm, OptionSources& sources) {
  sources.config_path = path;
  const std::string text = read_file(path);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError(fmt::format("{}: the config file is empty", path));
  if (text.find('\0') != std::string::npos)
    throw InputError(fmt::format("{}: not a text file (contains NUL bytes)", path));
  // Boost.Program_options builds its messages by replacing %NAME% placeholders until none is
  // left: a placeholder in the text it quotes (a section, a key, a bad line) makes what() loop
  // forever (Boost 1.74). Refuse one before Boost sees it; comments (after '#') never reach it.
  for (std::size_t start = 0, line = 1; start < text.size(); ++line) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string_view content = std::string_view(text).substr(start, end - start);
    const std::string_view code = content.substr(0, content.find('#'));
    for (std::size_t p = code.find('%'); p != std::string_view::npos; p = code.find('%', p + 1)) {
      std::size_t q = p + 1;
      while (q < code.size() &&
             (std::islower(static_cast<unsigned char>(code[q])) || code[q] == '_'))
        ++q;
      if (q > p + 1 && q < code.size() && code[q] == '%')
        throw InputError(fmt::format("{}:{}: '{}' is not allowed outside comments", path, line,
                                     code.substr(p, q - p + 1)));
    }
    start = end + 1;
  }
  // Other control bytes would reach the terminal through Boost's "invalid line" message.
  for (std::size_t i = 0, line = 1; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') ++line;
    if ((c < 0x20 && c != '\n' && c != '\r' && c != '\t') || c == 0x7f)
      throw InputError(fmt::format("{}:{}: not a text file (control byte 0x{:02x})", path, line,
                                   static_cast<unsigned>(c)));
  }
  std::istringstream in(text);
  try {
    po::store(po::parse_config_file(in, file_options, false), vm);
  } catch (const po::error& e) {
    // Boost names the option but not the line; find the line ourselves where we can.
    std::string message = e.what();
    if (const auto* unknown = dynamic_cast<const po::unknown_option*>(&e)) {
      const std::string key = unknown->get_option_name();
      const int line = find_key_line(path, key);
      throw InputError(fmt::format("{}{}: unknown key '{}'", path,
                                   line > 0 ? fmt::format(":{}", line) : "", key));
    }
    throw InputError(fmt::format("{}: {}", path, message));
  }
}

void add_study_options(po::options_description& description) {
  for (const auto& p : study_parameters())
    description.add_options()(p.key.c_str(), po::value<std::vector<std::string>>(), p.help.c_str());
}

OptionValues option_values(const po::variables_map& vm) {
  OptionValues values;
  for (const auto& [key, value] : vm)
    if (const auto* texts = boost::any_cast<std::vector<std::string>>(&value.value()))
      values.emplace(key, *texts);
  return values;
}

}  // namespace mightysim
