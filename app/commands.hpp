#pragma once
// Subcommands of `nprt`: each has an options struct, filled by CLI11, and a run function.

#include <CLI/CLI.hpp>

#include <string>

namespace nprt::app {

struct InfoOptions {
  std::string mesh;
  bool json = false;
};

struct Commands {
  InfoOptions info;
  CLI::App* infoCmd = nullptr;
};

void addCommands(CLI::App& app, Commands& c);
int runCommand(const CLI::App& app, const Commands& c, int threads);

int runInfo(const InfoOptions& o);

} // namespace nprt::app
