// The kinetri command's subcommands. Each cmd_*.cpp registers one subcommand on the CLI11
// app and returns the callback's exit code through `exit_code`. Exit codes: 0 success,
// 1 an invariant broke (verify), 2 bad input (scene file, flag, checkpoint), 3 a run
// stopped by SIGINT or SIGTERM after writing its checkpoint (cmd_run.cpp, kExitInterrupted).
#pragma once

#include <CLI/CLI.hpp>

namespace kinetri::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInvariant = 1;
inline constexpr int kExitBadInput = 2;

void add_triangulate(CLI::App& app, int& exit_code);
void add_run(CLI::App& app, int& exit_code);
void add_streams(CLI::App& app, int& exit_code);
void add_campaign(CLI::App& app, int& exit_code);
void add_verify(CLI::App& app, int& exit_code);
void add_trade(CLI::App& app, int& exit_code);
void add_extremes(CLI::App& app, int& exit_code);
void add_horizon(CLI::App& app, int& exit_code);

}  // namespace kinetri::cli
