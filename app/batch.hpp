#pragma once
// `nprt batch`: a manifest of jobs, one JSON object per line, each a command line as `nprt` takes
// it ({"id": "cow-pencil", "args": ["render", "--mesh", "cow.off", "--out", "cow.png"]}), run one
// after another, each in a child process (a job that fails, or crashes, takes nothing else down).
//
// A job runs in a staging folder of its own, so that every relative output path lands there;
// only when it exits 0 are its files moved into the output folder (renames: each file appears
// whole) and its status line appended to DIR/status.jsonl. A rerun reads status.jsonl, skips what
// is done and redoes what failed or was cut off. The Dask driver (python/nprt/dask.py) runs the
// same jobs through the same runJob on its workers and writes the same layout.

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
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

struct JobResult {
  std::string id;
  bool done = false; ///< exit status 0
  int exitStatus = -1;
  std::string signal;               ///< the signal that ended the child ("SIGKILL"), else empty
  double seconds = 0;               ///< wall time of the child
  std::string error;                ///< when not done: its last "nprt: error:" line, else its last line of stderr
  std::string stdoutText;           ///< what it printed (the first 1 MiB)
  std::vector<std::string> outputs; ///< files it wrote under its staging folder, relative, sorted
};

/// Runs `nprt ARGS` (`exe`; --threads N first when threads > 0) with `work` (made empty first) as
/// its working folder, stdout and stderr to work/../NAME.stdout, .stderr. Input paths (--mesh,
/// --replay) are resolved first: relative to `manifestDir` when there, else as the command line
/// looks them up (preprocess::resolveMesh), made absolute. Throws nprt::Error only when the child
/// cannot be started.
JobResult runJob(const BatchJob& job, const std::filesystem::path& manifestDir, const std::filesystem::path& work,
                 const std::filesystem::path& exe, int threads);

/// status.jsonl's line for a result: {"id", "status": "done"|"failed", "exit", "seconds",
/// "outputs", then "result" (stdout parsed, when it is one JSON value) or "stdout", and "error"}.
nlohmann::ordered_json statusJson(const JobResult& r);

/// DIR/status.jsonl read back: each id's last status ("done" or "failed"); lines that do not
/// parse (one cut off by a kill) are skipped.
std::map<std::string, std::string> readStatus(const std::filesystem::path& statusFile);

/// Appends one line to `statusFile` with one write(2) under an flock(2), fsync'ed, so that shards
/// sharing DIR never interleave; a last line left without its newline (a kill) is ended first.
void appendStatus(const std::filesystem::path& statusFile, const std::string& line);

/// The folder name of a job's staging area: its id made safe for a file name, and a hash of it.
std::string stagingName(const std::string& id);

struct BatchOptions {
  std::string manifest, out, shard;
};
/// 0 when every job of the shard is done (now or before), else 1.
int runBatch(const BatchOptions& o, int threads);

/// The `nprt` executable that runs jobs: this process's own (/proc/self/exe).
std::filesystem::path selfExecutable();

} // namespace nprt::app
