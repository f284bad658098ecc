#pragma once
// The whole results folder as the reports read it (docs/formats.md "Results folder"): the
// manifest (hash checked), provenance.jsonl and every trial's files, through the readers of
// manifest.hpp, provenance.hpp and trial_files.hpp. It needs nothing of the simulator but
// world's types, so that the reports link only this, world and the statistics module.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mightysim/results/manifest.hpp"
#include "mightysim/results/provenance.hpp"
#include "mightysim/results/trial_files.hpp"
#include "mightysim/world/path.hpp"
#include "mightysim/world/world.hpp"

namespace mightysim::results {

// The simulator's own types: the figures draw what it recorded.
using mightysim::CellMark;
using mightysim::PathPoint;
using mightysim::Phase;
using mightysim::Rect;

// Running mean and variance (Welford), so that a condition's mean curve needs one accumulator
// per generation and not every run's curve.
struct RunningStats {
  std::size_t n = 0;
  double mean = 0;
  double m2 = 0;

  void add(double x) {
    ++n;
    const double d = x - mean;
    mean += d / static_cast<double>(n);
    m2 += d * (x - mean);
  }
  // Sample sd (divisor n - 1); empty for n < 2.
  std::optional<double> sd() const {
    if (n < 2) return std::nullopt;
    return std::sqrt(m2 / static_cast<double>(n - 1));
  }
};

// A complete trial: its summary.json, its run index and the ends of its gbest curve.
struct Trial : TrialSummary {
  int run = 0;
  double first_gbest = 0;  // generation 0 of generations.csv
  double last_gbest = 0;   // last generation
};

struct ConditionResults {
  Condition condition;
  std::vector<Trial> trials;        // the complete trials, in run order
  std::vector<RunningStats> curve;  // gbest fitness per generation 0..G across the trials
                                    // (empty when no trial is complete)
  // Index into `trials` of the best trial (highest final fitness, lowest run on ties).
  std::optional<std::size_t> best_trial;
  std::vector<PathPoint> best_path;  // that trial's best_path.tsv
  std::vector<CellMark> best_cells;  // and its best_cells.tsv (empty in a format 1 folder)
};

struct ResultsFolder {
  std::filesystem::path dir;
  Manifest manifest;
  std::vector<Provenance> provenance;        // file order
  std::vector<ConditionResults> conditions;  // manifest order
  // Each missing, truncated or malformed trial file (or provenance line), named, with the
  // reason. The trial it belongs to is skipped.
  std::vector<std::string> warnings;
  std::size_t trials_expected = 0;
  std::size_t trials_complete = 0;
};

// Reads the whole folder. A missing or bad manifest (config_hash checked: read_manifest)
// throws InputError; bad trial files become warnings.
ResultsFolder read_results(const std::filesystem::path& dir);

}  // namespace mightysim::results
