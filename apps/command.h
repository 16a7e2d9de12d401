#pragma once
// Subcommand registration for the `superclothoid` tool.
//
// Each cmd_<name>.cpp defines a static CommandRegistration; main() adds every registered
// command to the CLI11 app in `order`. A command's setup function adds its options to the
// subcommand and returns the function that runs it (called only when it was chosen).
//
// Exit codes (STYLE.md): 0 success or --help, 2 usage error or bad input (sc::InputError),
// 1 any other failure.

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace sc::app {

using CommandRun = std::function<int()>;
using CommandSetup = std::function<CommandRun(CLI::App& subcommand)>;

struct CommandInfo {
  std::string name;
  std::string description;
  int order;
  CommandSetup setup;
};

std::vector<CommandInfo>& commandRegistry();

struct CommandRegistration {
  CommandRegistration(std::string name, std::string description, int order, CommandSetup setup) {
    commandRegistry().push_back({std::move(name), std::move(description), order, std::move(setup)});
  }
};

// Exit codes.
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

}  // namespace sc::app
