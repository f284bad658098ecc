#pragma once
#include <string>
#include <vector>

namespace mightysim::cli {

using Args = std::vector<std::string>;

// Each subcommand takes its arguments (without the program and subcommand names) and returns
// the exit status. Bad input is thrown as mightysim::InputError (exit 2), never printed here.
int run_train(const Args& args);
int run_evaluate(const Args& args);
int run_stats(const Args& args);
int run_study(const Args& args);
int run_merge(const Args& args);
int run_report(const Args& args);
int run_fitness(const Args& args);
int run_slurm(const Args& args);
int run_export(const Args& args);

}  // namespace mightysim::cli
