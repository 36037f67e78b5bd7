#pragma once
// The manifest of `nprt batch` (batch.hpp): one JSON object per line, {"id", "args"}, each a
// command line as `nprt` takes it. Apart from the batch runner, so that its fuzzer
// (tests/fuzz/fuzz_manifest.cpp) links it alone.

#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace nprt::app {

struct BatchJob {
  std::string id;
  std::vector<std::string> args; ///< after `nprt`: the subcommand, then its options
  std::size_t line = 0;          ///< in the manifest, from 1
  std::size_t index = 0;         ///< among the manifest's non-blank lines, from 0 (what --shard splits)
};

struct Manifest {
  std::vector<BatchJob> jobs;
  /// The lines that are not jobs, each "FILE:LINE: what was expected"; with their index (as
  /// BatchJob::index), so that only the shard that owns a line reports it.
  std::vector<std::pair<std::size_t, std::string>> errors;
  std::size_t entries = 0; ///< non-blank lines
};
/// Throws nprt::FileError when the file cannot be read; a bad line is an entry of `errors`.
Manifest readManifest(const std::filesystem::path& file);
/// The same from text already read (the fuzzers' and the Python module's way in).
Manifest parseManifest(const std::string& text, const std::string& name);

/// "I/N" -> (I, N), 0 <= I < N; throws nprt::UsageError otherwise.
std::pair<std::size_t, std::size_t> parseShard(const std::string& text);

/// The options whose values are paths a job writes (`--out`, `--out-dir`, `--record`).
bool isOutputOption(const std::string& name);
/// "" when every output path of `args` stays inside the output folder, else what was expected.
std::string outputPathProblem(const std::vector<std::string>& args);
/// The subcommand of a command line (the first word that is not a global option or its value).
std::string subcommandOf(const std::vector<std::string>& args);

} // namespace nprt::app
