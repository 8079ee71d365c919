#pragma once
// `rockdem bench`: the engine benchmark (dem/app/bench.cpp).
#include <CLI/CLI.hpp>

namespace rockdem::app {

void add_bench_command(CLI::App& app);

}  // namespace rockdem::app
