#include "apps/commands.h"

namespace hvio::app {

void addDemoCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("demo", "not implemented yet");
  cmd->callback([] { throw NotImplemented{"demo"}; });
}

}  // namespace hvio::app
