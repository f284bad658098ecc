#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mightysim/stats/two_sample.hpp"

// The paper's Tables 2-4 as printed (strings, so that the printed precision is known), and
// their recomputation from the printed summary statistics.
namespace mightysim::stats {

struct PaperSample {
  std::string label;
  std::string mean;      // printed to 3 decimals
  std::string variance;  // printed as an integer
  std::size_t n = 1001;
};

struct PaperTable {
  int number = 0;
  PaperSample a;
  PaperSample b;
  std::string f;
  std::string p_f_one_tail;
  std::string f_critical_one_tail;
  std::string f_decision;  // the printed decision line
  TTestKind printed_test = TTestKind::Pooled;
  std::optional<std::string> pooled_variance;
  std::string df;
  std::string t;
  std::string p_one_tail;
  std::string t_critical_one_tail;
  std::string p_two_tail;
  std::string t_critical_two_tail;
  std::string t_decision;
};

const std::vector<PaperTable>& paper_tables();

// The paper's three architectures under the condition names of configs/paper.ini: Table 1's best
// fitness and the average curve's summary as Tables 2-4 print it.
struct PaperArchitecture {
  std::string condition;  // ff, td1, td2
  std::string label;      // the paper's name, as Table 1 prints it
  double best_fitness = 0;
  PaperSample curve;
};
const std::vector<PaperArchitecture>& paper_architectures();

// Half a unit in the last printed digit: "0.947157" -> 5e-7, "2030651" -> 0.5.
double printed_half_unit(std::string_view printed);

enum class CheckStatus { Match, KnownDifference, Mismatch };
const char* to_string(CheckStatus s);  // "match" / "known difference" / "MISMATCH"

struct PaperCheck {
  int table = 0;
  std::string quantity;  // the ToolPak row label
  std::string printed;
  std::string recomputed;                  // the number (%.10g) or the decision
  std::optional<double> printed_value;     // numeric rows
  std::optional<double> recomputed_value;  // numeric rows, full precision
  std::optional<double> difference;        // recomputed - printed
  std::optional<double> tolerance;
  CheckStatus status = CheckStatus::Match;
  std::string comment;
};

// Numeric rows: recomputed at the printed inputs; the tolerance is the spread of the
// recomputed value over every corner of the input rounding box (means +-0.0005, variances
// +-0.5) plus half a unit in the last printed digit of the output. t critical values depend
// on df only and are compared with the printed half unit; when they differ by more, but by
// less than kKnownTCriticalBound, they are the known spreadsheet inaccuracy.
inline constexpr double kKnownTCriticalBound = 1e-5;

struct PaperVerification {
  std::vector<PaperCheck> checks;
  bool ok = true;  // no Mismatch
  std::vector<std::string> notes;
};

PaperVerification verify_paper(double alpha = 0.05);

}  // namespace mightysim::stats
