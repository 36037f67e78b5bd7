#pragma once
// `nprt batch`: a manifest of jobs, one JSON object per line, each a command line as `nprt` takes
// it ({"id": "cow-pencil", "args": ["render", "--mesh", "cow.off", "--out", "cow.png"]}), run one
// after another in the batch's worker process (BatchWorker: a job that fails, or crashes, takes
// nothing else down; a crash or a timeout costs a new worker).
//
// A job runs in a staging folder of its own, so that every relative output path lands there;
// only when it exits 0 are its files moved into the output folder (renames: each file appears
// whole) and its status line appended to DIR/status.jsonl. A rerun reads status.jsonl, skips what
// is done and redoes what failed or was cut off. The Dask driver (python/nprt/dask.py) runs the
// same jobs through the same runJob on its workers and writes the same layout.
//
// Confinement: a job's output paths (--out, --out-dir, --record) must be relative and stay inside
// DIR (no "..", not status.jsonl or a .nprt-* name); the move into DIR never follows a symlink
// planted there. A run holds a lock on DIR (the whole folder, or its shard), stages in a private
// mkdtemp folder, removes only what it made, and runs each job in a process group of its own that
// dies with the batch (PR_SET_PDEATHSIG) or after --job-timeout.

#include "manifest.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <sys/types.h>
#include <vector>

namespace nprt::app {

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

/// Set in every job's environment; `nprt batch` refuses to run where it is set (no nested batch).
inline constexpr const char* kBatchJobEnv = "NPRT_BATCH_JOB";

/// Runs `nprt ARGS` (`exe`; --threads N first when threads > 0) in `staging`/out (a folder made
/// there; `staging` is the caller's, private and empty), its stdout and stderr read through pipes,
/// in a process group of its own, killed after `timeoutSeconds` (0: never) or when this thread
/// ends. Input paths (--mesh, --replay) are resolved first: relative to `manifestDir` when there,
/// else as the command line looks them up (preprocess::resolveMesh), made absolute. Throws
/// nprt::Error only when the child cannot be started.
JobResult runJob(const BatchJob& job, const std::filesystem::path& manifestDir, const std::filesystem::path& staging,
                 const std::filesystem::path& exe, int threads, double timeoutSeconds = 0);

/// The worker `nprt batch` runs its jobs in: one long-lived process (`nprt --batch-worker DIR`,
/// with kBatchJobEnv set) that runs job after job in itself, so that a job pays no process start
/// and no loading of nprt's libraries, and finds its mesh's products in memory or in the cache.
/// runJob's promises hold: the job runs in `staging`/out with its input paths resolved, its
/// stdout and stderr are its own (the worker flushes both before it reports the job's exit
/// status on its result pipe), a --job-timeout kills the worker's group, and the worker dies with
/// the batch (PR_SET_PDEATHSIG). A job that crashes, exits or times out ends the worker: that job
/// fails with its signal, status or the timeout, and the next job starts a new worker.
class BatchWorker {
public:
  BatchWorker(std::filesystem::path exe, int threads, std::filesystem::path out);
  ~BatchWorker();
  BatchWorker(const BatchWorker&) = delete;
  BatchWorker& operator=(const BatchWorker&) = delete;
  JobResult run(const BatchJob& job, const std::filesystem::path& manifestDir, const std::filesystem::path& staging,
                double timeoutSeconds = 0);

private:
  void start();
  void stop();
  std::filesystem::path exe_, out_dir_;
  int threads_;
  pid_t pid_ = -1;
  int jobs_ = -1, out_ = -1, err_ = -1, results_ = -1;
};

/// The worker's side (main.cpp, for `nprt --batch-worker`): reads jobs on fd 3, one JSON line each
/// ({"dir", "args"}), runs each as `run(argc, argv)` (main's own dispatch) in its folder, and
/// after each writes {"exit": N} on fd 4. What a job may change for the next (the streams'
/// format, the SIMD switch, the cache's settings) is put back before each.
int runBatchWorker(int (*run)(int, char**));
/// What the worker keeps of the cache in memory (cache::keepInMemory).
inline constexpr std::uint64_t kWorkerMemoryCache = 256ULL << 20;

/// status.jsonl's line for a result: {"id", "status": "done"|"failed", "exit", "seconds",
/// "outputs", then "result" (stdout parsed, when it is one JSON value) or "stdout", and "error"}.
nlohmann::ordered_json statusJson(const JobResult& r);
/// That line as text, valid UTF-8 JSON whatever bytes the job printed (invalid ones as U+FFFD).
std::string statusLine(const JobResult& r);

/// DIR/status.jsonl read back: each id's last status ("done" or "failed"); lines that do not
/// parse (one cut off by a kill) are skipped.
std::map<std::string, std::string> readStatus(const std::filesystem::path& statusFile);

/// Appends one line to `statusFile` with one write(2) under an flock(2), fsync'ed, so that shards
/// sharing DIR never interleave: the line is written whole or not at all (a short write is cut
/// back), and a torn last line left by a kill is removed first.
void appendStatus(const std::filesystem::path& statusFile, const std::string& line);

/// Moves the files of `from` (relative paths `files`) into `dir`, making folders as needed, never
/// following a symlink inside `dir`; throws nprt::Error naming the path that cannot be moved.
void moveOutputs(const std::filesystem::path& from, const std::vector<std::string>& files,
                 const std::filesystem::path& dir);

struct BatchOptions {
  std::string manifest, out, shard;
  bool wait = false;         ///< wait for another run's lock on --out instead of refusing
  double jobTimeout = 86400; ///< seconds; a job still running then is killed and failed
};
/// 0 when every job of the shard is done (now or before), else 1.
int runBatch(const BatchOptions& o, int threads);

/// The `nprt` executable that runs jobs: this process's own (/proc/self/exe).
std::filesystem::path selfExecutable();

} // namespace nprt::app
