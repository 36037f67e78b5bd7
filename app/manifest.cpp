// The batch manifest (manifest.hpp): its lines, its jobs' subcommands and output paths, --shard.

#include "manifest.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/file.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <map>

namespace nprt::app {

namespace fs = std::filesystem;

bool isOutputOption(const std::string& name) {
  // --cache writes too: a job's cache folder is held to the output folder as its outputs are.
  return name == "--out" || name == "--out-dir" || name == "--record" || name == "--animation" || name == "--cache" ||
         name == "--depth-out";
}

namespace {
/// The value of every output option in `args`, with its option's name. The word after `--out`
/// is taken as its value and still read as a word of its own: in `--out --out=/x` the parser may
/// take either as the option (fuzz_manifest found the second escaping when it was skipped).
std::vector<std::pair<std::string, std::string>> outputValues(const std::vector<std::string>& args) {
  std::vector<std::pair<std::string, std::string>> v;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::size_t eq = args[i].find('=');
    const std::string name = args[i].substr(0, eq);
    if (!isOutputOption(name)) continue;
    if (eq != std::string::npos)
      v.emplace_back(name, args[i].substr(eq + 1));
    else if (i + 1 < args.size())
      v.emplace_back(name, args[i + 1]);
  }
  return v;
}

// The global options that take a value (main.cpp), skipped when looking for the subcommand.
bool isGlobalOptionWithValue(const std::string& a) {
  return a == "--threads" || a == "--simd" || a == "--max-memory" || a == "--cache" || a == "--cache-max";
}
} // namespace

std::string subcommandOf(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (isGlobalOptionWithValue(args[i])) {
      ++i;
      continue;
    }
    if (!args[i].empty() && args[i][0] == '-') continue;
    return args[i];
  }
  return {};
}

std::string outputPathProblem(const std::vector<std::string>& args) {
  for (const auto& option : outputValues(args)) {
    const std::string &name = option.first, &value = option.second; // lambdas cannot capture bindings in C++20
    const fs::path p(value);
    auto bad = [&](const std::string& why) {
      return "expected " + name + " to be a path inside the output folder (" + why + "), found '" + value + "'";
    };
    if (value.empty()) return bad("not empty");
    if (p.is_absolute()) return bad("relative, not absolute");
    bool first = true;
    for (const fs::path& part : p.lexically_normal()) {
      const std::string s = part.string();
      if (s == "..") return bad("without '..'");
      if (first && (s == "status.jsonl" || s.rfind(".nprt", 0) == 0))
        return bad("not status.jsonl or a .nprt* name, which the batch keeps");
      first = false;
    }
    for (const fs::path& part : p)
      if (part == "..") return bad("without '..'");
  }
  return {};
}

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
    if (subcommandOf(job.args) == "batch") {
      bad("expected a subcommand other than batch (a job may not run a manifest)");
      continue;
    }
    if (const std::string problem = outputPathProblem(job.args); !problem.empty()) {
      bad(problem);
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
  return parseManifest(readRegularFile(file, "a manifest (JSON Lines)", std::uintmax_t(1) << 30), file.string());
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

} // namespace nprt::app
