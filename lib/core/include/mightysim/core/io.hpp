#pragma once
#include <filesystem>
#include <string>
#include <string_view>

namespace mightysim {

// Reads a whole file; throws InputError naming it when it cannot be opened or read.
std::string read_file(const std::filesystem::path& path);

// Writes `content` to a temporary file beside `path`, flushes it, then renames it over `path`,
// so a reader never sees a half-written file. Throws std::runtime_error (with the path and the
// system's reason) when any step fails; the temporary file is removed then. A results-folder
// file names its fault injection point: FAULT_POINT.tmp is reached once the temporary file is
// flushed, FAULT_POINT.renamed once it replaced `path` (mightysim/core/fault.hpp).
void write_file_atomically(const std::filesystem::path& path, const std::string& content,
                           std::string_view fault_point = {});

}  // namespace mightysim
