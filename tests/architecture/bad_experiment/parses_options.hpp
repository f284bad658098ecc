#pragma once
// Not compiled: an experiment header that parses options with Boost.Program_options, which only
// apps/ may use (test module_includes_refuses_program_options).
#include <boost/program_options.hpp>
