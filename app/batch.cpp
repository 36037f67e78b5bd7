// `nprt batch` (batch.hpp): the manifest, one job in a child process, status.jsonl, the loop.

#include "batch.hpp"

#include "image_io.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/hash.hpp"
#include "nprt/core/progress.hpp"
#include "nprt/preprocess/mesh_io.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/file.h>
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
#include <sstream>

extern char** environ;

namespace nprt::app {

namespace fs = std::filesystem;

Manifest parseManifest(const std::string& text, const std::string& name) {
  Manifest m;
  std::map<std::string, std::size_t> firstLine; // id -> the line it was first on
  std::size_t lineNo = 0, start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    std::string line = text.substr(start, end - start);
    start = end + 1;
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::size_t index = m.entries++;
    auto bad = [&](const std::string& what) { m.errors.emplace_back(index, FileError(name, lineNo, what).what()); };
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded()) {
      bad(R"(expected one JSON object {"id": "...", "args": ["render", ...]}, found text that is not JSON)");
      continue;
    }
    if (!j.is_object() || !j.contains("id") || !j.contains("args")) {
      bad(R"(expected a JSON object with "id" (a string) and "args" (the command line after nprt, a list of strings))");
      continue;
    }
    if (!j["id"].is_string() || j["id"].get<std::string>().empty()) {
      bad(R"(expected "id" to be a non-empty string)");
      continue;
    }
    BatchJob job;
    job.id = j["id"].get<std::string>();
    job.line = lineNo;
    job.index = index;
    const nlohmann::json& args = j["args"];
    if (!args.is_array() || args.empty() ||
        !std::all_of(args.begin(), args.end(), [](const nlohmann::json& a) { return a.is_string(); })) {
      bad(R"(expected "args" to be a non-empty list of strings, the subcommand first)");
      continue;
    }
    for (const nlohmann::json& a : args) job.args.push_back(a.get<std::string>());
    if (job.args[0] == "batch") {
      bad("expected a subcommand other than batch (a job may not run a manifest)");
      continue;
    }
    if (const auto [first, isNew] = firstLine.emplace(job.id, lineNo); !isNew) {
      bad("expected a new id, found '" + job.id + "' again (first on line " + std::to_string(first->second) + ")");
      continue;
    }
    m.jobs.push_back(std::move(job));
  }
  return m;
}

Manifest readManifest(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw FileError(file.string(), 0, std::string("cannot read: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  return parseManifest(text.str(), file.string());
}

std::pair<std::size_t, std::size_t> parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  std::size_t i = 0, n = 0;
  auto number = [](std::string_view s, std::size_t& v) {
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return !s.empty() && ec == std::errc() && p == s.data() + s.size();
  };
  if (slash == std::string::npos || !number(std::string_view(text).substr(0, slash), i) ||
      !number(std::string_view(text).substr(slash + 1), n) || n == 0 || i >= n)
    throw UsageError("--shard: expected I/N with 0 <= I < N (e.g. 0/4, or $SLURM_ARRAY_TASK_ID/4), found '" + text +
                     "'");
  return {i, n};
}

std::string stagingName(const std::string& id) {
  std::string safe;
  for (char c : id.substr(0, 40)) safe += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  char hex[17]; // the hash keeps distinct ids that sanitise alike apart
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(id.data(), id.size())));
  return safe + "-" + hex;
}

fs::path selfExecutable() { return fs::read_symlink("/proc/self/exe"); }

namespace {

std::string readFile(const fs::path& p, std::size_t limit) {
  std::ifstream in(p, std::ios::binary);
  std::string s(limit, '\0');
  in.read(s.data(), static_cast<std::streamsize>(limit));
  s.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, in.gcount())));
  return s;
}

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

std::vector<std::string> filesUnder(const fs::path& dir) {
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), dir).generic_string());
  std::sort(files.begin(), files.end());
  return files;
}

} // namespace

JobResult runJob(const BatchJob& job, const fs::path& manifestDir, const fs::path& work, const fs::path& exe,
                 int threads) {
  JobResult r;
  r.id = job.id;
  fs::remove_all(work);
  fs::create_directories(work);
  const fs::path outLog = fs::path(work.string() + ".stdout"), errLog = fs::path(work.string() + ".stderr");

  std::vector<std::string> argv{exe.string()};
  if (threads > 0) argv.insert(argv.end(), {"--threads", std::to_string(threads)});
  for (std::string& a : resolvedArgs(job.args, manifestDir)) argv.push_back(std::move(a));
  std::vector<char*> cargv;
  for (std::string& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, outLog.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, errLog.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addchdir_np(&actions, work.c_str());
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, cargv[0], &actions, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw Error(exe.string() + ": cannot start a job: " + std::strerror(rc));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (WIFEXITED(status)) {
    r.exitStatus = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    const char* name = sigabbrev_np(WTERMSIG(status));
    r.signal = std::string("SIG") + (name ? name : std::to_string(WTERMSIG(status)).c_str());
  }
  r.done = r.exitStatus == 0;
  r.stdoutText = readFile(outLog, std::size_t{1} << 20);
  if (!r.done) {
    r.error = lastErrorLine(readFile(errLog, std::size_t{1} << 20));
    if (!r.signal.empty()) r.error = "killed by " + r.signal + (r.error.empty() ? "" : " (" + r.error + ")");
    if (r.error.empty()) r.error = "exit status " + std::to_string(r.exitStatus) + ", nothing on stderr";
  }
  r.outputs = filesUnder(work);
  return r;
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

void appendStatus(const fs::path& statusFile, const std::string& line) {
  const int fd = ::open(statusFile.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw FileError(statusFile.string(), 0, std::string("cannot write: ") + std::strerror(errno));
  ::flock(fd, LOCK_EX);
  std::string text = line + "\n";
  // A line cut off by a kill has no newline: end it, so that this one stays a line of its own.
  char last = '\n';
  if (const off_t size = ::lseek(fd, 0, SEEK_END); size > 0 && ::pread(fd, &last, 1, size - 1) == 1 && last != '\n')
    text.insert(text.begin(), '\n');
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) && ::fsync(fd) == 0;
  const int err = errno;
  ::flock(fd, LOCK_UN);
  ::close(fd);
  if (!ok) throw FileError(statusFile.string(), 0, std::string("cannot write: ") + std::strerror(err));
}

int runBatch(const BatchOptions& o, int threads) {
  const fs::path manifestPath = o.manifest;
  const Manifest m = readManifest(manifestPath);
  const auto [shard, shards] = o.shard.empty() ? std::pair<std::size_t, std::size_t>{0, 1} : parseShard(o.shard);
  const fs::path out = o.out, status = out / "status.jsonl", staging = out / ".nprt-batch";
  fs::create_directories(staging);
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
  const auto t0 = std::chrono::steady_clock::now();
  for (const BatchJob* job : mine) {
    if (auto it = before.find(job->id); it != before.end() && it->second == "done") {
      ++skipped;
      progress.step(job->id + " skipped (done before)");
      continue;
    }
    const fs::path work = staging / stagingName(job->id);
    const JobResult r = runJob(*job, manifestDir, work, exe, threads);
    if (r.done)
      for (const std::string& f : r.outputs) { // each file was written whole by the job; a rename keeps it so
        const fs::path to = out / f;
        fs::create_directories(to.parent_path());
        fs::rename(work / f, to);
      }
    fs::remove_all(work);
    fs::remove(work.string() + ".stdout");
    fs::remove(work.string() + ".stderr");
    appendStatus(status, statusJson(r).dump());
    ++(r.done ? done : failed);
    progress.step(job->id + (r.done ? " done" : " failed: " + r.error));
  }
  std::error_code ec;
  fs::remove(staging, ec); // only when empty: another shard may be at work in it
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  char rate[64];
  std::snprintf(rate, sizeof rate, "%.1f s, %.2f jobs/s", s, s > 0 ? static_cast<double>(done + failed) / s : 0.0);
  std::cerr << task << ": " << mine.size() << " jobs: " << done << " done, " << skipped << " skipped (done before), "
            << failed << " failed; " << badLines << " bad lines; " << rate << " -> " << status.string() << '\n';
  return failed == 0 && badLines == 0 ? 0 : 1;
}

} // namespace nprt::app
