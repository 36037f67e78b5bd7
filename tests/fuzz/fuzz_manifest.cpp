// libFuzzer harness: a batch manifest (app/manifest.hpp). A finding is an exception escaping
// parseManifest (a bad line is an entry of Manifest::errors, never a throw), a sanitizer report,
// or a job the parser accepted that a batch must never run: one that runs `batch` (in any
// position after the global options) or writes outside the output folder.

#include "manifest.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

namespace {
[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_manifest: %s\n", what.c_str());
  std::abort();
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const nprt::app::Manifest m = nprt::app::parseManifest(text, "jobs.jsonl");
  if (m.jobs.size() + m.errors.size() != m.entries) finding("jobs and errors do not add up to the entries");
  std::set<std::string> ids;
  for (const nprt::app::BatchJob& j : m.jobs) {
    if (j.id.empty() || j.args.empty()) finding("a job without an id or arguments");
    if (!ids.insert(j.id).second) finding("an id accepted twice");
    if (nprt::app::subcommandOf(j.args) == "batch") finding("a job that runs batch");
    if (!nprt::app::outputPathProblem(j.args).empty()) finding("a job that writes outside its folder");
    // An independent check of the same promise: every output value relative, non-empty, and no
    // component "..".
    for (std::size_t i = 0; i < j.args.size(); ++i) {
      const std::string& a = j.args[i];
      const std::size_t eq = a.find('=');
      if (!nprt::app::isOutputOption(a.substr(0, eq))) continue;
      const std::string value = eq != std::string::npos ? a.substr(eq + 1)
                                : i + 1 < j.args.size() ? j.args[i + 1]
                                                        : "x";
      bool up = false;
      for (std::size_t s = 0; s <= value.size();) {
        const std::size_t e = std::min(value.find('/', s), value.size());
        up |= value.compare(s, e - s, "..") == 0 && e - s == 2;
        s = e + 1;
      }
      if (value.empty() || value[0] == '/' || up) finding("an output path outside the folder was accepted: " + value);
    }
  }
  return 0;
}
