#include "apps/commands.h"

namespace hvio::app {

void addRunCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("run", "not implemented yet");
  cmd->callback([] { throw NotImplemented{"run"}; });
}

}  // namespace hvio::app
