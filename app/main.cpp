// The `nprt` command line: one subcommand per job (ARCHITECTURE.md, "app").
// Errors: every nprt::Error is printed once here as "nprt: error: ..." with exit status 1;
// usage errors (CLI11) exit with status 2.

#include "commands.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/parallel.hpp"
#include "nprt/raster/simd.hpp"
#include "nprt/shading/memory.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#ifndef NPRT_VERSION
#define NPRT_VERSION "0.0.0"
#endif

int main(int argc, char** argv) {
  CLI::App app{"nprt: a testbed for non-photorealistic rendering (three-tone, pencil hatching)"};
  app.set_version_flag("--version", "nprt " NPRT_VERSION);
  app.require_subcommand(1);
  app.fallthrough(); // global options (--threads) may also follow the subcommand
  int threads = 0;
  app.add_option("--threads", threads, "worker threads (default: all cores); results do not depend on it")
      ->check(CLI::Range(1, 1024));
  std::string simd = "on";
  app.add_option("--simd", simd,
                 "on: the CPU backend's AVX2 path where the CPU has it; off: the scalar path (the same bits; also "
                 "NPRT_SIMD=off)")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();

  std::string maxMemory;
  app.add_option("--max-memory", maxMemory,
                 "refuse a render whose estimated memory is larger, with the estimate (512M, 2G, ...; default: "
                 "this machine's memory, or its cgroup's limit)");

  nprt::app::Commands commands;
  nprt::app::addCommands(app, commands);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (simd == "off") nprt::raster::setSimdEnabled(false);
    nprt::app::memoryBudget() =
        maxMemory.empty() ? nprt::shading::availableMemory() : nprt::shading::parseBytes(maxMemory);
    std::optional<nprt::parallel::ThreadLimit> limit;
    if (threads > 0) limit.emplace(threads);
    return nprt::app::runCommand(app, commands,
                                 threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency()));
  } catch (const nprt::Error& e) {
    std::cerr << "nprt: error: " << e.what() << '\n';
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "nprt: error: out of memory\n";
    return 1;
  } catch (const std::exception& e) { // anything else (a filesystem error, a library's): one line, never an abort
    std::cerr << "nprt: error: " << e.what() << '\n';
    return 1;
  }
}
