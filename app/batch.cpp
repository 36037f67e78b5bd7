// `nprt batch` (batch.hpp): the manifest, a job in a child process or in the batch's worker,
// status.jsonl, the loop.

#include "batch.hpp"

#include "nprt/imageio/image_io.hpp"

#include "nprt/core/cache.hpp"
#include "nprt/core/error.hpp"
#include "nprt/core/file.hpp"
#include "nprt/core/progress.hpp"
#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/raster/simd.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

extern char** environ;

namespace nprt::app {

namespace fs = std::filesystem;

fs::path selfExecutable() { return fs::read_symlink("/proc/self/exe"); }

namespace {

/// An input path as the child must see it from its staging folder: absolute.
std::string resolveInput(const std::string& value, const fs::path& manifestDir, bool mesh) {
  const fs::path p(value);
  if (p.is_absolute()) return value;
  std::error_code ec;
  if (fs::exists(manifestDir / p, ec)) return fs::absolute(manifestDir / p).lexically_normal().string();
  if (!mesh) return fs::exists(p, ec) ? fs::absolute(p).string() : value;
  try {
    return fs::absolute(preprocess::resolveMesh(value)).lexically_normal().string();
  } catch (const Error&) {
    return value; // not found: the child says so, with the meshes it knows
  }
}

std::vector<std::string> resolvedArgs(const std::vector<std::string>& args, const fs::path& manifestDir) {
  std::vector<std::string> out = args;
  for (std::size_t i = 0; i < out.size(); ++i)
    for (const std::string o : {"--mesh", "--replay"}) {
      const bool mesh = o == "--mesh";
      if (out[i] == o && i + 1 < out.size()) {
        ++i, out[i] = resolveInput(out[i], manifestDir, mesh);
        break;
      }
      if (out[i].rfind(o + "=", 0) == 0) {
        out[i] = o + "=" + resolveInput(out[i].substr(o.size() + 1), manifestDir, mesh);
        break;
      }
    }
  return out;
}

std::string lastErrorLine(const std::string& err) {
  std::string last, lastError;
  std::istringstream in(err);
  for (std::string l; std::getline(in, l);) {
    if (l.find_first_not_of(" \t\r") == std::string::npos) continue;
    last = l;
    if (l.rfind("nprt: error:", 0) == 0) lastError = l;
  }
  return lastError.empty() ? last : lastError;
}

/// The regular files under `dir`, relative, sorted; symlinks and other kinds are not outputs.
std::vector<std::string> filesUnder(const fs::path& dir) {
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir))
    if (e.symlink_status().type() == fs::file_type::regular)
      files.push_back(fs::relative(e.path(), dir).generic_string());
  std::sort(files.begin(), files.end());
  return files;
}

/// A child's two pipes read to their ends, keeping the first `limit` bytes of stdout and the last
/// `limit` of stderr (where its error line is); false when the deadline passed first.
bool readPipes(int outFd, int errFd, std::string& out, std::string& err, std::size_t limit,
               std::chrono::steady_clock::time_point deadline, bool hasDeadline) {
  pollfd fds[2] = {{outFd, POLLIN, 0}, {errFd, POLLIN, 0}};
  char buf[65536];
  while (fds[0].fd >= 0 || fds[1].fd >= 0) {
    int wait = -1;
    if (hasDeadline) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      wait = static_cast<int>(std::min<long long>(left.count(), 1 << 30));
    }
    const int n = ::poll(fds, 2, wait);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw Error(std::string("batch: poll: ") + std::strerror(errno));
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || fds[k].revents == 0) continue;
      const ssize_t got = ::read(fds[k].fd, buf, sizeof buf);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) {
        fds[k].fd = -1;
        continue;
      }
      std::string& s = k == 0 ? out : err;
      if (k == 0) {
        s.append(buf, static_cast<std::size_t>(
                          std::min<ssize_t>(got, static_cast<ssize_t>(limit - std::min(limit, s.size())))));
      } else {
        s.append(buf, static_cast<std::size_t>(got));
        if (s.size() > 2 * limit) s.erase(0, s.size() - limit);
      }
    }
  }
  return true;
}

struct Fd {
  int fd = -1;
  Fd() = default;
  explicit Fd(int f) : fd(f) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

/// The part of a result both ways of running a job share: its error line from how it ended.
void finishResult(JobResult& r, bool inTime, const std::string& errText, double timeoutSeconds) {
  r.done = inTime && r.exitStatus == 0;
  if (r.done) return;
  r.error = lastErrorLine(errText);
  if (!inTime) {
    char t[96];
    std::snprintf(t, sizeof t, "timed out after %g s (--job-timeout)", timeoutSeconds);
    r.error = t + (r.error.empty() ? "" : " (" + r.error + ")");
  } else if (!r.signal.empty()) {
    r.error = "killed by " + r.signal + (r.error.empty() ? "" : " (" + r.error + ")");
  }
  if (r.error.empty()) r.error = "exit status " + std::to_string(r.exitStatus) + ", nothing on stderr";
}

/// How a child ended, into the result: its exit status or the signal's name.
void endedWith(JobResult& r, int status) {
  if (WIFEXITED(status)) {
    r.exitStatus = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    const char* name = sigabbrev_np(WTERMSIG(status));
    r.signal = std::string("SIG") + (name ? name : std::to_string(WTERMSIG(status)).c_str());
  }
}

/// The environment of every job: this process's, with kBatchJobEnv set (no nested batch).
std::vector<std::string> jobEnvironment() {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, kBatchJobEnv, std::strlen(kBatchJobEnv)) != 0 || (*e)[std::strlen(kBatchJobEnv)] != '=')
      env.emplace_back(*e);
  env.push_back(std::string(kBatchJobEnv) + "=1");
  return env;
}

/// Appends what `fd` has now (it is non-blocking) to `s`, at most up to `limit` bytes kept from
/// the start (`keepTail`: the last `limit` kept); false at its end (the writer closed it).
bool drain(int fd, std::string& s, std::size_t limit, bool keepTail) {
  char buf[65536];
  for (;;) {
    const ssize_t got = ::read(fd, buf, sizeof buf);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) return true; // EAGAIN: nothing more for now
    if (got == 0) return false;
    if (!keepTail) {
      s.append(buf, static_cast<std::size_t>(
                        std::min<ssize_t>(got, static_cast<ssize_t>(limit - std::min(limit, s.size())))));
    } else {
      s.append(buf, static_cast<std::size_t>(got));
      if (s.size() > 2 * limit) s.erase(0, s.size() - limit);
    }
  }
}

/// Starts `cargv` with `cenv` in a process group of its own (killed whole after a timeout) that
/// is killed when the batch dies, stdin /dev/null, each `dups` pair's first fd as its second, in
/// `dir` when not null. Everything is made before fork(): after it, only async-signal-safe calls.
pid_t spawnInGroup(const std::vector<char*>& cargv, const std::vector<char*>& cenv,
                   const std::vector<std::pair<int, int>>& dups, const char* dir, const std::string& what) {
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw Error(std::string(cargv[0]) + ": cannot start " + what + ": " + std::strerror(errno));
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    const int in = ::open("/dev/null", O_RDONLY);
    if (in < 0 || ::dup2(in, STDIN_FILENO) < 0) ::_exit(127);
    for (const auto& [from, to] : dups)
      if (::dup2(from, to) < 0) ::_exit(127);
    if (dir && ::chdir(dir) != 0) ::_exit(127);
    ::execve(cargv[0], cargv.data(), cenv.data());
    ::_exit(127);
  }
  ::setpgid(pid, pid); // as the child does: whichever runs first
  return pid;
}

} // namespace

JobResult runJob(const BatchJob& job, const fs::path& manifestDir, const fs::path& staging, const fs::path& exe,
                 int threads, double timeoutSeconds) {
  JobResult r;
  r.id = job.id;
  const fs::path work = staging / "out";
  fs::remove_all(work);
  fs::create_directory(work);

  // Everything the child needs is made before fork(): after it, only async-signal-safe calls.
  std::vector<std::string> argv{exe.string()};
  if (threads > 0) argv.insert(argv.end(), {"--threads", std::to_string(threads)});
  for (std::string& a : resolvedArgs(job.args, manifestDir)) argv.push_back(std::move(a));
  std::vector<char*> cargv;
  for (std::string& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  std::vector<std::string> env = jobEnvironment();
  std::vector<char*> cenv;
  for (std::string& e : env) cenv.push_back(e.data());
  cenv.push_back(nullptr);
  const std::string workDir = work.string();

  int outPipe[2], errPipe[2];
  if (::pipe2(outPipe, O_CLOEXEC) != 0) throw Error(std::string("batch: pipe: ") + std::strerror(errno));
  Fd outRead(outPipe[0]), outWrite(outPipe[1]);
  if (::pipe2(errPipe, O_CLOEXEC) != 0) throw Error(std::string("batch: pipe: ") + std::strerror(errno));
  Fd errRead(errPipe[0]), errWrite(errPipe[1]);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid =
      spawnInGroup(cargv, cenv, {{outWrite.fd, STDOUT_FILENO}, {errWrite.fd, STDERR_FILENO}}, workDir.c_str(), "a job");
  ::close(outWrite.fd), outWrite.fd = -1;
  ::close(errWrite.fd), errWrite.fd = -1;
  const auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(timeoutSeconds));
  std::string errText;
  const bool inTime =
      readPipes(outRead.fd, errRead.fd, r.stdoutText, errText, std::size_t{1} << 20, deadline, timeoutSeconds > 0);
  if (!inTime) ::kill(-pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  ::kill(-pid, SIGKILL); // whatever the job left running in its group
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  endedWith(r, status);
  finishResult(r, inTime, errText, timeoutSeconds);
  r.outputs = filesUnder(work);
  return r;
}

BatchWorker::BatchWorker(fs::path exe, int threads, fs::path out)
    : exe_(std::move(exe)), out_dir_(std::move(out)), threads_(threads) {}

BatchWorker::~BatchWorker() { stop(); }

void BatchWorker::stop() {
  if (pid_ > 0) {
    ::kill(-pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  pid_ = -1;
  for (int* fd : {&jobs_, &out_, &err_, &results_})
    if (*fd >= 0) ::close(*fd), *fd = -1;
}

void BatchWorker::start() {
  // Everything the child needs is made before fork(): after it, only async-signal-safe calls.
  // The output folder on the worker's command line names it for ps and pgrep; it reads nothing else.
  std::vector<std::string> argv{exe_.string(), "--batch-worker", out_dir_.string()};
  std::vector<char*> cargv;
  for (std::string& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  std::vector<std::string> env = jobEnvironment();
  std::vector<char*> cenv;
  for (std::string& e : env) cenv.push_back(e.data());
  cenv.push_back(nullptr);
  int p[4][2]; // jobs in, stdout, stderr, results out
  for (auto& q : p)
    if (::pipe2(q, O_CLOEXEC) != 0) throw Error(std::string("batch: pipe: ") + std::strerror(errno));
  // The jobs on fd 3, their results on fd 4 (stdin is /dev/null: a job reads no job lines).
  const pid_t pid =
      spawnInGroup(cargv, cenv, {{p[1][1], STDOUT_FILENO}, {p[2][1], STDERR_FILENO}, {p[0][0], 3}, {p[3][1], 4}},
                   nullptr, "a worker");
  ::close(p[0][0]), ::close(p[1][1]), ::close(p[2][1]), ::close(p[3][1]);
  pid_ = pid, jobs_ = p[0][1], out_ = p[1][0], err_ = p[2][0], results_ = p[3][0];
  for (int fd : {out_, err_, results_}) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
}

JobResult BatchWorker::run(const BatchJob& job, const fs::path& manifestDir, const fs::path& staging,
                           double timeoutSeconds) {
  JobResult r;
  r.id = job.id;
  const fs::path work = staging / "out";
  fs::remove_all(work);
  fs::create_directory(work);
  nlohmann::json args = nlohmann::json::array();
  if (threads_ > 0) args.push_back("--threads"), args.push_back(std::to_string(threads_));
  for (std::string& a : resolvedArgs(job.args, manifestDir)) args.push_back(std::move(a));
  const std::string line = nlohmann::json{{"dir", work.string()}, {"args", args}}.dump() + "\n";
  // A worker that died since its last job (its pipe broken) is replaced once.
  for (int attempt = 0;; ++attempt) {
    if (pid_ < 0) start();
    std::size_t done = 0;
    while (done < line.size()) {
      const ssize_t n = ::write(jobs_, line.data() + done, line.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      done += static_cast<std::size_t>(n);
    }
    if (done == line.size()) break;
    stop();
    if (attempt == 1) throw Error(exe_.string() + ": the batch worker does not take jobs");
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(timeoutSeconds));
  constexpr std::size_t limit = std::size_t{1} << 20;
  std::string errText, result;
  bool finished = false, died = false, inTime = true;
  while (!finished && !died) {
    int wait = -1;
    if (timeoutSeconds > 0) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) {
        inTime = false;
        break;
      }
      wait = static_cast<int>(std::min<long long>(left.count(), 1 << 30));
    }
    pollfd fds[3] = {{out_, POLLIN, 0}, {err_, POLLIN, 0}, {results_, POLLIN, 0}};
    const int n = ::poll(fds, 3, wait);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw Error(std::string("batch: poll: ") + std::strerror(errno));
    if (fds[0].revents) drain(out_, r.stdoutText, limit, false);
    if (fds[1].revents) drain(err_, errText, limit, true);
    if (fds[2].revents) {
      died = !drain(results_, result, limit, false);
      finished = result.find('\n') != std::string::npos;
    }
  }
  if (finished) { // what the job printed is in the pipes already: the worker flushed before its result
    drain(out_, r.stdoutText, limit, false);
    drain(err_, errText, limit, true);
    try {
      r.exitStatus = nlohmann::json::parse(result.substr(0, result.find('\n'))).at("exit").get<int>();
    } catch (const std::exception&) {
      finished = false, died = true;
    }
  }
  if (!finished) {
    // Timed out, or the worker ended mid-job (a crash, an exit): its group killed, its end read,
    // and the next job starts a new worker.
    if (!inTime) ::kill(-pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    while (drain(out_, r.stdoutText, limit, false)) {
    }
    while (drain(err_, errText, limit, true)) {
    }
    endedWith(r, status);
    stop();
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  finishResult(r, inTime, errText, timeoutSeconds);
  r.outputs = filesUnder(work);
  return r;
}

int runBatchWorker(int (*run)(int, char**)) {
  // What a job may change for the next one is put back before each: the streams' format, the
  // SIMD switch, the cache's settings (the CLI sets them through the environment).
  const std::ios::fmtflags outFlags = std::cout.flags(), errFlags = std::cerr.flags();
  const std::streamsize outPrecision = std::cout.precision(), errPrecision = std::cerr.precision();
  const bool simd = raster::simdEnabled();
  std::vector<std::pair<std::string, std::optional<std::string>>> env;
  for (const char* name : {"NPRT_CACHE", "NPRT_CACHE_DIR", "NPRT_CACHE_MAX"}) {
    const char* v = std::getenv(name);
    env.emplace_back(name, v ? std::optional<std::string>(v) : std::nullopt);
  }
  // Jobs of one mesh find its products in memory (core/cache.hpp's memory layer, and the line
  // mesh kept with it): counted in each job's --max-memory estimate (commands.cpp).
  cache::keepInMemory(kWorkerMemoryCache);
  FILE* jobs = ::fdopen(3, "r");
  if (!jobs) return 127;
  char* buf = nullptr;
  std::size_t cap = 0;
  for (ssize_t n; (n = ::getline(&buf, &cap, jobs)) > 0;) {
    int status = 1;
    try {
      const nlohmann::json j = nlohmann::json::parse(std::string(buf, static_cast<std::size_t>(n)));
      for (const auto& [name, value] : env)
        value ? ::setenv(name.c_str(), value->c_str(), 1) : ::unsetenv(name.c_str());
      cache::configure(cache::settingsFromEnvironment());
      raster::setSimdEnabled(simd);
      std::cout.flags(outFlags), std::cerr.flags(errFlags);
      std::cout.precision(outPrecision), std::cerr.precision(errPrecision);
      std::cout.clear(), std::cerr.clear();
      const std::string dir = j.at("dir").get<std::string>();
      std::vector<std::string> args{"nprt"};
      for (const auto& a : j.at("args")) args.push_back(a.get<std::string>());
      if (::chdir(dir.c_str()) != 0) {
        std::cerr << "nprt: error: " << dir << ": cannot enter the job's folder: " << std::strerror(errno) << '\n';
      } else {
        std::vector<char*> argv;
        for (std::string& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        status = run(static_cast<int>(args.size()), argv.data());
      }
    } catch (const std::exception& e) {
      std::cerr << "nprt: error: batch worker: " << e.what() << '\n';
    }
    std::cout.flush(), std::cerr.flush();
    std::fflush(nullptr);
    const std::string result = "{\"exit\": " + std::to_string(status) + "}\n";
    std::size_t done = 0;
    while (done < result.size()) {
      const ssize_t w = ::write(4, result.data() + done, result.size() - done);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) return 1; // the batch is gone
      done += static_cast<std::size_t>(w);
    }
  }
  std::free(buf);
  return 0;
}

nlohmann::ordered_json statusJson(const JobResult& r) {
  nlohmann::ordered_json j;
  j["id"] = r.id;
  j["status"] = r.done ? "done" : "failed";
  j["exit"] = r.signal.empty() ? nlohmann::ordered_json(r.exitStatus) : nlohmann::ordered_json(r.signal);
  j["seconds"] = std::round(r.seconds * 1000) / 1000;
  j["outputs"] = r.done ? r.outputs : std::vector<std::string>{};
  if (!r.stdoutText.empty()) {
    const nlohmann::ordered_json parsed = nlohmann::ordered_json::parse(r.stdoutText, nullptr, false);
    if (!parsed.is_discarded())
      j["result"] = parsed;
    else
      j["stdout"] = r.stdoutText.substr(0, 65536);
  }
  if (!r.done) j["error"] = r.error;
  return j;
}

std::string statusLine(const JobResult& r) {
  return statusJson(r).dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::map<std::string, std::string> readStatus(const fs::path& statusFile) {
  std::map<std::string, std::string> last;
  std::ifstream in(statusFile);
  for (std::string l; std::getline(in, l);) {
    const nlohmann::json j = nlohmann::json::parse(l, nullptr, false);
    if (j.is_object() && j.contains("id") && j["id"].is_string() && j.contains("status") && j["status"].is_string())
      last[j["id"].get<std::string>()] = j["status"].get<std::string>();
  }
  return last;
}

namespace {
/// The size of `fd`'s contents up to and including its last newline (0 when it has none).
off_t wholeLinesSize(int fd, off_t size) {
  char buf[4096];
  for (off_t end = size; end > 0;) {
    const off_t start = std::max<off_t>(0, end - static_cast<off_t>(sizeof buf));
    const ssize_t got = ::pread(fd, buf, static_cast<std::size_t>(end - start), start);
    if (got != end - start) return size; // unreadable: leave it as it is
    for (ssize_t k = got - 1; k >= 0; --k)
      if (buf[k] == '\n') return start + k + 1;
    end = start;
  }
  return 0;
}
} // namespace

void appendStatus(const fs::path& statusFile, const std::string& line) {
  const Fd fd(::open(statusFile.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC | O_NOFOLLOW, 0644));
  if (fd.fd < 0) throw FileError(statusFile.string(), 0, std::string("cannot write: ") + std::strerror(errno));
  ::flock(fd.fd, LOCK_EX);
  const std::string text = line + "\n";
  // Every writer holds the lock and writes whole lines: a tail without its newline is a line cut
  // off by a kill or a full disk, not a record; it goes.
  off_t size = ::lseek(fd.fd, 0, SEEK_END);
  if (const off_t whole = size > 0 ? wholeLinesSize(fd.fd, size) : 0; whole < size && ::ftruncate(fd.fd, whole) == 0)
    size = whole;
  const ssize_t wrote = ::write(fd.fd, text.data(), text.size());
  const bool ok = wrote == static_cast<ssize_t>(text.size()) && ::fsync(fd.fd) == 0;
  const int err = wrote >= 0 && wrote < static_cast<ssize_t>(text.size()) ? ENOSPC : errno;
  if (!ok && size >= 0) (void)!::ftruncate(fd.fd, size); // the line whole or not at all
  ::flock(fd.fd, LOCK_UN);
  if (!ok) throw FileError(statusFile.string(), 0, std::string("cannot write: ") + std::strerror(err));
}

void moveOutputs(const fs::path& from, const std::vector<std::string>& files, const fs::path& dir) {
  const Fd root(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (root.fd < 0) throw FileError(dir.string(), 0, std::string("cannot open: ") + std::strerror(errno));
  for (const std::string& f : files) {
    const fs::path rel(f);
    auto fail = [&](const std::string& why) { throw Error("cannot move " + f + " into " + dir.string() + ": " + why); };
    // Walk the folders one at a time from DIR, each opened with O_NOFOLLOW: a symlink planted in
    // DIR (to /etc, say) is refused rather than followed.
    int at = root.fd;
    std::vector<std::unique_ptr<Fd>> opened;
    const fs::path parent = rel.parent_path();
    for (const fs::path& part : parent) {
      const std::string name = part.string();
      if (name == ".." || name == "." || name.empty()) fail("expected a plain relative path");
      if (::mkdirat(at, name.c_str(), 0755) != 0 && errno != EEXIST) fail(name + ": " + std::strerror(errno));
      const int next = ::openat(at, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
      if (next < 0)
        fail((dir / parent).string() + ": " +
             (errno == ELOOP || errno == ENOTDIR ? std::string("not a folder (a symlink?)") : std::strerror(errno)));
      opened.push_back(std::make_unique<Fd>(next));
      at = next;
    }
    const std::string name = rel.filename().string();
    struct stat st {};
    if (::fstatat(at, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISDIR(st.st_mode))
      fail("a folder of that name is there");
    // renameat replaces a symlink of that name itself, never its target.
    if (::renameat(AT_FDCWD, (from / rel).c_str(), at, name.c_str()) != 0) fail(std::strerror(errno));
  }
}

namespace {

/// A lock on the output folder, held for the run: an open-file-description lock (fcntl
/// F_OFD_SETLK) on DIR/.nprt-batch.lock. A whole run locks every byte; shard I of N locks byte
/// 1 + N(N-1)/2 + I alone, a byte of its own. So two runs of the same work refuse each other,
/// a whole run refuses every shard, and a cluster's shards share DIR. One file, never removed
/// (removing a lock file races with the next run's open of it).
class FolderLock {
public:
  FolderLock(const fs::path& out, std::size_t shard, std::size_t shards, bool wait) {
    const fs::path file = out / ".nprt-batch.lock";
    fd_.fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd_.fd < 0)
      throw FileError(file.string(), 0, std::string("cannot open the batch lock: ") + std::strerror(errno));
    struct flock l {};
    l.l_type = F_WRLCK;
    l.l_whence = SEEK_SET;
    l.l_start = shards > 1 ? static_cast<off_t>(1 + shards * (shards - 1) / 2 + shard) : 0;
    l.l_len = shards > 1 ? 1 : 0; // 0: to the end of any file
    while (::fcntl(fd_.fd, wait ? F_OFD_SETLKW : F_OFD_SETLK, &l) != 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EACCES)
        throw Error(
            out.string() + ": another nprt batch is running on this output folder" +
            (shards > 1 ? " (the whole manifest, or shard " + std::to_string(shard) + "/" + std::to_string(shards) + ")"
                        : std::string()) +
            "; wait for it to end, or give --wait");
      throw FileError(file.string(), 0, std::string("cannot lock: ") + std::strerror(errno));
    }
  }

private:
  Fd fd_;
};

/// The run's private staging folder, DIR/.nprt-staging-XXXXXX (mkdtemp: mode 0700, a new name
/// that cannot be a planted symlink), flock'ed while the run lives so that a later run can tell a
/// killed run's folder (unlocked) from a running shard's; removed with the run.
class Staging {
public:
  explicit Staging(const fs::path& out) {
    std::string tmpl = (out / ".nprt-staging-XXXXXX").string();
    if (!::mkdtemp(tmpl.data()))
      throw FileError(out.string(), 0, std::string("cannot make a staging folder: ") + std::strerror(errno));
    path_ = tmpl;
    fd_.fd = ::open(path_.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd_.fd >= 0) ::flock(fd_.fd, LOCK_EX);
  }
  ~Staging() {
    std::error_code ec;
    fs::remove_all(path_, ec); // remove_all removes the links inside, never what they point to
  }
  Staging(const Staging&) = delete;
  Staging& operator=(const Staging&) = delete;
  const fs::path& path() const { return path_; }

  /// Removes the staging folders of runs that were killed: real folders of ours, not locked.
  static void removeStale(const fs::path& out) {
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(out, ec)) {
      if (e.path().filename().string().rfind(".nprt-staging-", 0) != 0) continue;
      const Fd fd(::open(e.path().c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
      struct stat st {};
      if (fd.fd < 0 || ::fstat(fd.fd, &st) != 0 || st.st_uid != ::geteuid()) continue;
      if (::flock(fd.fd, LOCK_EX | LOCK_NB) != 0) continue; // a running shard's
      fs::remove_all(e.path(), ec);
    }
  }

private:
  fs::path path_;
  Fd fd_;
};

} // namespace

int runBatch(const BatchOptions& o, int threads) {
  if (const char* e = std::getenv(kBatchJobEnv); e && *e)
    throw UsageError("batch: a batch job may not run a batch (the manifest would run itself)");
  const fs::path manifestPath = o.manifest;
  const Manifest m = readManifest(manifestPath);
  const auto [shard, shards] = o.shard.empty() ? std::pair<std::size_t, std::size_t>{0, 1} : parseShard(o.shard);
  const fs::path out = o.out, status = out / "status.jsonl";
  fs::create_directories(out);
  const FolderLock lock(out, shard, shards, o.wait);
  Staging::removeStale(out);
  const Staging staging(out);
  const fs::path manifestDir = fs::absolute(manifestPath).parent_path();
  const fs::path exe = selfExecutable();
  std::size_t badLines = 0;
  for (const auto& [index, message] : m.errors)
    if (index % shards == shard) std::cerr << "nprt: error: " << message << '\n', ++badLines;

  std::vector<const BatchJob*> mine;
  for (const BatchJob& j : m.jobs)
    if (j.index % shards == shard) mine.push_back(&j);
  const std::map<std::string, std::string> before = readStatus(status);
  std::size_t skipped = 0, done = 0, failed = 0;
  char task[64] = "nprt: batch"; // snprintf: GCC 12 warns falsely (-Wrestrict) on the operator+ chain
  if (shards > 1) std::snprintf(task, sizeof task, "nprt: batch %zu/%zu", shard, shards);
  Progress progress(task, mine.size());
  std::signal(SIGPIPE, SIG_IGN); // a worker that died is a failed job, not the end of the batch
  BatchWorker worker(exe, threads, out);
  const auto t0 = std::chrono::steady_clock::now();
  for (const BatchJob* job : mine) {
    if (auto it = before.find(job->id); it != before.end() && it->second == "done") {
      ++skipped;
      progress.step(job->id + " skipped (done before)");
      continue;
    }
    JobResult r = worker.run(*job, manifestDir, staging.path(), o.jobTimeout);
    if (r.done) {
      try {
        moveOutputs(staging.path() / "out", r.outputs, out);
      } catch (const Error& e) {
        r.done = false;
        r.error = e.what();
      }
    }
    appendStatus(status, statusLine(r));
    ++(r.done ? done : failed);
    progress.step(job->id + (r.done ? " done" : " failed: " + r.error));
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  char rate[64];
  std::snprintf(rate, sizeof rate, "%.1f s, %.2f jobs/s", s, s > 0 ? static_cast<double>(done + failed) / s : 0.0);
  std::cerr << task << ": " << mine.size() << " jobs: " << done << " done, " << skipped << " skipped (done before), "
            << failed << " failed; " << badLines << " bad lines; " << rate << " -> " << status.string() << '\n';
  return failed == 0 && badLines == 0 ? 0 : 1;
}

} // namespace nprt::app
