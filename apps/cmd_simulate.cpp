#include "apps/commands.h"

namespace hvio::app {

void addSimulateCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("simulate", "not implemented yet");
  cmd->callback([] { throw NotImplemented{"simulate"}; });
}

}  // namespace hvio::app
