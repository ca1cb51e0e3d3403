#include "apps/commands.h"

namespace hvio::app {

void addCompareCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("compare", "not implemented yet");
  cmd->callback([] { throw NotImplemented{"compare"}; });
}

}  // namespace hvio::app
