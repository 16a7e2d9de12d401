// superclothoid: sketch -> G2 clothoid fit -> elastic rods -> simulation -> frames.
#include <algorithm>
#include <exception>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "command.h"
#include "superclothoid/geometry/input_error.h"

int main(int argc, char** argv) {
  using namespace sc::app;
  CLI::App app{"superclothoid " SUPERCLOTHOID_VERSION
               " - turn a 2D sketch into an animation of elastic super-clothoid rods"};
  app.set_version_flag("--version", std::string("superclothoid ") + SUPERCLOTHOID_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);

  auto& registry = commandRegistry();
  std::sort(registry.begin(), registry.end(),
            [](const CommandInfo& a, const CommandInfo& b) { return a.order < b.order; });
  std::vector<std::pair<CLI::App*, CommandRun>> runs;
  for (const CommandInfo& info : registry) {
    CLI::App* sub = app.add_subcommand(info.name, info.description);
    runs.emplace_back(sub, info.setup(*sub));
  }

  // A usage error is one line naming the command and the option (CLI11 adds a second line
  // pointing at --help; the message says it instead).
  app.failure_message([](const CLI::App* top, const CLI::Error& e) {
    std::string command = "superclothoid";
    for (const CLI::App* sub : top->get_subcommands()) command += " " + sub->get_name();
    return command + ": " + e.what() + " (see " + command + " --help)\n";
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help/version on stdout, errors on stderr
    return code == 0 ? kExitOk : kExitUsage;
  }

  for (auto& [sub, run] : runs) {
    if (!sub->parsed()) continue;
    try {
      return run();
    } catch (const sc::geometry::InputError& e) {
      std::cerr << "superclothoid " << sub->get_name() << ": " << e.what() << "\n";
      return kExitUsage;
    } catch (const std::exception& e) {
      std::cerr << "superclothoid " << sub->get_name() << ": error: " << e.what() << "\n";
      return kExitFailure;
    }
  }
  return kExitUsage;
}
