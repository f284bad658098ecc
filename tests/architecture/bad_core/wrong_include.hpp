#pragma once
// A fixture of test module_includes_refuses: core may include nothing above it, so the check
// must refuse this include of the results module. Never compiled.
#include "mightysim/results/reader.hpp"
