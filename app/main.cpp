// The `nprt` command line: one subcommand per job (ARCHITECTURE.md, "app").
// Errors: every nprt::Error is printed once here as "nprt: error: ..." with exit status 1;
// usage errors (CLI11's, a mistyped command, option or value: nprt::UsageError) with status 2,
// a mistyped name answered with the nearest known one ("did you mean ...?").

#include "batch.hpp"
#include "cli_checks.hpp"
#include "commands.hpp"

#include "nprt/core/cache.hpp"
#include "nprt/core/error.hpp"
#include "nprt/core/parallel.hpp"
#include "nprt/core/suggest.hpp"
#include "nprt/raster/simd.hpp"
#include "nprt/shading/memory.hpp"

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#ifndef NPRT_VERSION
#define NPRT_VERSION "0.0.0"
#endif

namespace {
using nprt::app::shellQuoted;

std::vector<std::string> longNames(const CLI::App& cmd) {
  std::vector<std::string> names;
  for (const CLI::Option* o : cmd.get_options())
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
  return names;
}

// The command and every --option named, checked before CLI11 parses, so that a mistyped one is
// answered with the nearest known name (CLI11 says only that an argument was not expected, or
// that a subcommand is required). "" when all are known; values are left to the validators.
std::string unknownName(CLI::App& app, int argc, char** argv) {
  const CLI::App* sub = nullptr;
  for (int i = 1; i < argc; ++i) {
    const std::string t = argv[i];
    if (t == "--") break;
    if (t.rfind("--", 0) == 0) {
      const std::string name = t.substr(0, t.find('='));
      const CLI::Option* o = sub ? sub->get_option_no_throw(name) : nullptr;
      if (!o) o = app.get_option_no_throw(name);
      if (!o) {
        std::vector<std::string> names = longNames(app);
        if (sub)
          for (std::string& n : longNames(*sub)) names.push_back(std::move(n));
        const std::string where = sub ? "nprt " + sub->get_name() + " --help" : "nprt --help";
        return "unknown option '" + name + "'" + nprt::didYouMean(name, names) + " ('" + where + "' lists them)";
      }
      if (t.find('=') == std::string::npos && o->get_items_expected_max() > 0) ++i; // its value (a flag has none)
      continue;
    }
    if (t.empty() || t[0] == '-' || sub) continue; // a short option, a negative number, a value
    for (const CLI::App* c : app.get_subcommands([](const CLI::App*) { return true; }))
      if (c->get_name() == t) sub = c;
    if (!sub) {
      std::vector<std::string> names;
      for (const CLI::App* c : app.get_subcommands([](const CLI::App*) { return true; }))
        names.push_back(c->get_name());
      return "unknown command '" + t + "'" + nprt::didYouMean(t, names) + " ('nprt --help' lists them)";
    }
  }
  return {};
}
} // namespace

/// One command line, parsed and run: main's, and each job's in a batch worker (batch.hpp).
int runMain(int argc, char** argv) {
  nprt::app::commandLine().clear();
  nprt::app::commandArgs().clear();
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
      ->check(nprt::app::oneOf({"on", "off"}))
      ->capture_default_str();

  std::string maxMemory;
  app.add_option("--max-memory", maxMemory,
                 "refuse a render whose estimated peak resident memory (the whole process: its start-up "
                 "footprint, threads and arrays) is larger, with the estimate (512M, 2G, ...; default: this "
                 "machine's memory, or its cgroup's limit)");

  std::string cacheDir, cacheMax;
  bool noCache = false;
  app.add_option("--cache", cacheDir,
                 "the folder of cached preprocessing products (default: $XDG_CACHE_HOME/nprt or ~/.cache/nprt; "
                 "also NPRT_CACHE_DIR)")
      ->check(nprt::app::nonEmptyPath());
  app.add_flag("--no-cache", noCache, "neither read nor write cached products (also NPRT_CACHE=off)");
  app.add_option("--cache-max", cacheMax,
                 "the cache folder's bound; the least recently used entries go first (default 2G; also "
                 "NPRT_CACHE_MAX)");

  nprt::app::Commands commands;
  for (int i = 0; i < argc; ++i) {
    nprt::app::commandLine().append(i ? " " : "").append(i ? shellQuoted(argv[i]) : "nprt");
    if (i) nprt::app::commandArgs().emplace_back(argv[i]);
  }
  nprt::app::addCommands(app, commands);

  if (argc == 1) { // bare `nprt`: what it can do
    std::cout << app.help();
    return 2;
  }
  if (const std::string unknown = unknownName(app, argc, argv); !unknown.empty()) {
    std::cerr << "nprt: error: " << unknown << '\n';
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "nprt: error: " << e.what() << " ('nprt --help' or 'nprt COMMAND --help' for the options)\n";
    return 2;
  }
  try {
    if (simd == "off") nprt::raster::setSimdEnabled(false);
    // Through the environment, so that batch jobs and other child processes share the choice.
    if (!cacheMax.empty()) ::setenv("NPRT_CACHE_MAX", std::to_string(nprt::shading::parseBytes(cacheMax)).c_str(), 1);
    if (!cacheDir.empty()) ::setenv("NPRT_CACHE_DIR", cacheDir.c_str(), 1);
    if (noCache) ::setenv("NPRT_CACHE", "off", 1);
    nprt::cache::configure(nprt::cache::settingsFromEnvironment());
    nprt::app::memoryBudget() =
        maxMemory.empty() ? nprt::shading::availableMemory() : nprt::shading::parseBytes(maxMemory);
    std::optional<nprt::parallel::ThreadLimit> limit;
    if (threads > 0) limit.emplace(threads);
    commands.batchThreads = threads;
    return nprt::app::runCommand(app, commands,
                                 threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency()));
  } catch (const nprt::UsageError& e) {
    std::cerr << "nprt: error: " << e.what() << '\n';
    return 2;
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

int main(int argc, char** argv) {
  nprt::shading::startupFootprint() = nprt::shading::residentBytes(); // --max-memory counts it
  // A batch's worker (batch.hpp): only under a batch, which sets kBatchJobEnv.
  if (argc >= 2 && std::string(argv[1]) == "--batch-worker" && std::getenv(nprt::app::kBatchJobEnv))
    return nprt::app::runBatchWorker(&runMain);
  return runMain(argc, argv);
}
