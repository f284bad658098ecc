#pragma once
// Export of a results folder to IOHexperimenter's analyzer format (JSON index + .dat files), the
// input of IOHanalyzer. docs/formats.md, "IOHprofiler export", fixes the mapping.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace mightysim::reports {

// All conditions share this nominal dimension, so that IOHanalyzer compares them in one
// (function, dimension) scenario: the weight count of the paper's feed-forward 6x14x2 network
// (6 x 14 + 14 x 2). Recurrent networks have more weights; the algorithm's `info` names the
// condition's overrides (network.delay, ...) instead.
inline constexpr int kIohNominalDimension = 112;

struct IohFile {
  std::filesystem::path relative_path;  // below the export folder
  std::string content;
};

struct IohExportOptions {
  // Registry position (from 1) of each fitness function name; a condition whose function is
  // missing here is an InputError.
  std::map<std::string, int> function_ids;
  std::string suite = "mightysim";
};

struct IohExport {
  std::vector<IohFile> files;
  std::size_t conditions = 0;
  std::size_t runs = 0;
  std::vector<std::string> warnings;  // trials skipped by the reader, named
};

// Reads the results folder DIR and returns the files of the export, one folder per condition
// (incomplete trials are left out and named in `warnings`). Throws InputError for a bad manifest,
// an unknown fitness function, or a complete trial whose generations.csv is damaged.
IohExport build_iohprofiler_export(const std::filesystem::path& dir,
                                   const IohExportOptions& options);

}  // namespace mightysim::reports
