#pragma once
// Subcommands of the `brainshift` CLI. Each adds itself to the app and does its work in a
// callback that calls the library; errors propagate as exceptions mapped in main.cpp.
#include <CLI/CLI.hpp>
#include <map>
#include <string>
#include <vector>

#include "core/image_grid.h"

namespace brainshift::cli {

void addPhantomCommand(CLI::App& app);
void addMeshCommand(CLI::App& app);
void addSolveCommand(CLI::App& app);
void addRegisterCommand(CLI::App& app);
void addWarpCommand(CLI::App& app);
void addReportCommand(CLI::App& app);
/// Slicer CLI-module XML of `register` (also printed by `brainshift --xml`).
const char* registerXml();

/// LABEL:MM items of a repeatable --label-size option. Throws CLI::ValidationError.
std::map<Label, double> parseLabelSizes(const std::vector<std::string>& items);

/// Thrown by a command whose computation ended with a failure status (exit code 4).
struct NumericalFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace brainshift::cli
