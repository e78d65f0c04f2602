#pragma once
/// \file
/// Each subcommand registers itself on the CLI11 app and, when chosen, stores its exit code.

#include <CLI/CLI.hpp>

namespace gw::cli {

void AddConfigCommand(CLI::App& app, int& exit_code);
void AddBenchCommand(CLI::App& app, int& exit_code);
void AddDemoCommand(CLI::App& app, int& exit_code);
void AddSimCommand(CLI::App& app, int& exit_code);
void AddReplayCommand(CLI::App& app, int& exit_code);
void AddEvaluateCommand(CLI::App& app, int& exit_code);
void AddReportCommand(CLI::App& app, int& exit_code);
void AddConvertCommand(CLI::App& app, int& exit_code);
void AddRunCommand(CLI::App& app, int& exit_code);
void AddMonitorCommand(CLI::App& app, int& exit_code);
void AddServiceCommand(CLI::App& app, int& exit_code);
void AddHandsimCommand(CLI::App& app, int& exit_code);
void AddSensorsCommand(CLI::App& app, int& exit_code);
void AddRecordCommand(CLI::App& app, int& exit_code); 

}  // namespace gw::cli
