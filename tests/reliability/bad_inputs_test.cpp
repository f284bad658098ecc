// Runs the real binary on every case of the bad-input corpus (tests/data/bad/cases.tsv) and
// checks the answer: the expected exit status, a message naming the file and the problem, no
// signal, no core dump, no hang (timeout), no sanitizer report, nothing written for a refusal.
#include <gtest/gtest.h>

#include <set>

#include "process.hpp"

namespace {

using namespace mightysim::test_support;

const fs::path kBad = fs::path(kSource) / "tests" / "data" / "bad";

struct Case {
  int line = 0;
  int exit_code = 0;
  std::string args;
  std::vector<std::string> expected;
};

std::vector<std::string> split(const std::string& text, const std::string& separator) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto at = text.find(separator, start);
    out.push_back(text.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return out;
    start = at + separator.size();
  }
}

std::vector<Case> load_cases() {
  std::vector<Case> cases;
  std::istringstream in(slurp(kBad / "cases.tsv"));
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    const auto fields = split(line, "\t");
    if (fields.size() != 3) {
      ADD_FAILURE() << "cases.tsv:" << number << ": expected 3 TAB-separated fields";
      continue;
    }
    cases.push_back({number, std::stoi(fields[0]), fields[1], split(fields[2], " | ")});
  }
  return cases;
}

TEST(BadInputs, EveryCaseGetsItsExitStatusAndANamedMessage) {
  const std::vector<Case> cases = load_cases();
  ASSERT_GT(cases.size(), 60u);
  int index = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(fmt::format("cases.tsv:{}: mightysim {}", c.line, c.args));
    const fs::path out = scratch(fmt::format("out{}", index));
    std::vector<std::string> args;
    for (std::string word : split(c.args, " ")) {
      if (word.empty()) continue;
      if (word == "{out}") {
        word = out.string();
      } else if (word.rfind("{copy:", 0) == 0) {
        const std::string rel = word.substr(6, word.size() - 7);
        word = copy_to_scratch(kBad / rel,
                               fmt::format("copy{}/{}", index, fs::path(rel).filename().string()))
                   .string();
      } else if (const auto at = word.find("{bad}"); at != std::string::npos) {
        word.replace(at, 5, kBad.string());
      }
      args.push_back(word);
    }
    ++index;
    const Result r = run(args, {}, std::chrono::seconds(60));
    EXPECT_FALSE(r.timed_out) << r.describe();
    EXPECT_EQ(r.signal, 0) << r.describe();
    EXPECT_FALSE(r.core_dumped) << r.describe();
    EXPECT_EQ(r.exit_code, c.exit_code) << r.describe();
    for (const auto& part : c.expected)
      EXPECT_NE(r.output.find(part), std::string::npos) << "missing '" << part << "' in\n"
                                                        << r.output;
    for (const char* never : {"internal error", "runtime error:", "AddressSanitizer",
                              "LeakSanitizer", "terminate called"})
      EXPECT_EQ(r.output.find(never), std::string::npos) << r.output;
    if (c.exit_code == 2) {
      EXPECT_NE(r.output.find("error:"), std::string::npos) << r.output;
      EXPECT_FALSE(fs::exists(out)) << "a refused command wrote " << out;
    }
  }
}

// Every corpus file is used by a case, and says why it is bad (a "# BAD:" comment, or its name
// for the files that cannot hold a comment).
TEST(BadInputs, EveryCorpusFileIsACaseAndSaysWhyItIsBad) {
  std::string all;
  for (const Case& c : load_cases()) all += c.args + "\n";
  const std::set<std::string> commentless = {"empty.ini", "whitespace_only.ini",
                                             "binary_garbage_with_nul.ini",
                                             "binary_garbage_no_nul.ini", "empty.txt"};
  for (const char* folder : {"config", "stats", "weights"}) {
    int files = 0;
    for (const auto& e : fs::directory_iterator(kBad / folder)) {
      const std::string name = e.path().filename().string();
      ++files;
      EXPECT_NE(all.find(std::string(folder) + "/" + name), std::string::npos)
          << name << " is in the corpus but no case of cases.tsv uses it";
      if (std::string(folder) != "weights" && !commentless.count(name)) {
        EXPECT_EQ(slurp(e.path()).rfind("# BAD:", 0), 0u) << name << " lacks its # BAD: comment";
      }
    }
    EXPECT_GT(files, 5) << folder;
  }
  for (const auto& e : fs::directory_iterator(kBad / "results")) {
    if (!e.is_directory()) continue;
    {
      EXPECT_TRUE(fs::exists(e.path() / "WHY.txt")) << e.path();
      EXPECT_NE(all.find("results/" + e.path().filename().string()), std::string::npos) << e.path();
    }
  }
}

}  // namespace
