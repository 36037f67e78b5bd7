#include "commands.hpp"

namespace nprt::app {

void addCommands(CLI::App& app, Commands& c) {
  c.infoCmd = app.add_subcommand("info", "counts and topology of a mesh");
  c.infoCmd->add_option("--mesh", c.info.mesh, "mesh file, or a name looked up in NPRT_MODEL_PATH")->required();
  c.infoCmd->add_flag("--json", c.info.json, "print exactly one JSON object");
}

int runCommand(const CLI::App& /*app*/, const Commands& c, int /*threads*/) {
  if (c.infoCmd->parsed()) return runInfo(c.info);
  return 2;
}

} // namespace nprt::app
