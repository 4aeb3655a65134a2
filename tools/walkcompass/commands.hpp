// walkcompass command-line tool: each sub-command lives in its own cmd_*.cpp and registers here.
#pragma once

#include <CLI/CLI.hpp>

namespace walkcompass::cli {

void register_run(CLI::App& app);
void register_batch(CLI::App& app);
void register_simulate(CLI::App& app);
void register_eval(CLI::App& app);
void register_hwa(CLI::App& app);
void register_geomag(CLI::App& app);
void register_info(CLI::App& app);
void register_convert(CLI::App& app);
void register_report(CLI::App& app);

}  // namespace walkcompass::cli
