#pragma once
// Subcommands of the `brainshift` CLI. Each adds itself to the app and does its work in a
// callback that calls the library; errors propagate as exceptions mapped in main.cpp.
#include <CLI/CLI.hpp>

namespace brainshift::cli {

void addPhantomCommand(CLI::App& app);
void addMeshCommand(CLI::App& app);
void addSolveCommand(CLI::App& app);
void addRegisterCommand(CLI::App& app);
void addWarpCommand(CLI::App& app);
void addReportCommand(CLI::App& app);
/// Slicer CLI-module XML of `register` (also printed by `brainshift --xml`).
const char* registerXml();

/// Thrown by a command whose computation ended with a failure status (exit code 4).
struct NumericalFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace brainshift::cli
