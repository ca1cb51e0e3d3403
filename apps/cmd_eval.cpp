#include "apps/commands.h"

namespace hvio::app {

void addEvalCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("eval", "not implemented yet");
  cmd->callback([] { throw NotImplemented{"eval"}; });
}

}  // namespace hvio::app
