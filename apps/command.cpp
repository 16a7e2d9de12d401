#include "command.h"

namespace sc::app {

std::vector<CommandInfo>& commandRegistry() {
  static std::vector<CommandInfo> registry;
  return registry;
}

}  // namespace sc::app
