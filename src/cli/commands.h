#pragma once
/// \file
/// Each subcommand registers itself on the CLI11 app and, when chosen, stores its exit code.
/// Exit codes of every command: 0 success; 1 the command ran and found or reported a failure
/// (the command's help says which); 2 a usage error (an unknown option, a value out of range: the
/// parser's message) or an input that cannot be used (a missing or malformed file: its message).

#include <CLI/CLI.hpp>

#include <string>

namespace gw::cli {

/// The exit code of a usage error (the parser's) and of an input that cannot be used.
inline constexpr int kUsageExit = 2;

/// An option's check: an empty path given explicitly is refused (`--config ""` would otherwise
/// silently mean the built-in default).
inline const CLI::Validator kNonEmptyPath(
    [](std::string& s) { return s.empty() ? std::string("an empty path") : std::string(); }, "PATH");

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
void AddCalibrateCommand(CLI::App& app, int& exit_code);

}  // namespace gw::cli
