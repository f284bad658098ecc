#pragma once
// The sections of report.md, in their order: a section's number is its place in this list.
// Adding a section: a file in this folder that defines `std::unique_ptr<Section> NAME_section()`
// (section.hpp declares it from this list), and one line `SECTION(NAME)` here.
#define MIGHTYSIM_REPORT_SECTIONS(SECTION) \
  SECTION(study)                           \
  SECTION(table1)                          \
  SECTION(figure8)                         \
  SECTION(paper_tests)                     \
  SECTION(run_level)                       \
  SECTION(main_effects)                    \
  SECTION(figure7)                         \
  SECTION(convergence)                     \
  SECTION(replay)
