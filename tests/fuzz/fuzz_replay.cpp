// libFuzzer harness: the viewer's replay format (viewer/replay.hpp). A finding is an exception
// other than nprt::FileError, a sanitizer report, an accepted event with a time that decreases or
// a coordinate that is not finite or beyond +-1e7 (a pose made NaN by it), or a record that does
// not read back as the events it was written from (formatEvent -> parseReplay).

#include "nprt/core/error.hpp"
#include "nprt/viewer/controls.hpp"
#include "nprt/viewer/replay.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {
[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "fuzz_replay: %s\n", what);
  std::abort();
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace nprt::viewer;
  std::vector<InputEvent> events;
  try {
    events = parseReplay(std::string(reinterpret_cast<const char*>(data), size), "replay.txt");
  } catch (const nprt::FileError&) {
    return 0;
  }
  std::string record;
  Controls controls({{0, 0, 3}, 180, 0, 0}, nprt::shading::UpAxis::Y, -30, 30);
  for (std::size_t i = 0; i < events.size(); ++i) {
    const InputEvent& e = events[i];
    if (!std::isfinite(e.time) || e.time < 0 || e.time > 1e7 || (i > 0 && e.time < events[i - 1].time))
      finding("a bad time accepted");
    if (!std::isfinite(e.x) || !std::isfinite(e.y) || std::abs(e.x) > 1e7 || std::abs(e.y) > 1e7)
      finding("a coordinate out of range accepted");
    controls.apply(e);
    controls.advance(1.0 / 60);
    const nprt::shading::Pose& p = controls.pose();
    if (!std::isfinite(p.eye.x) || !std::isfinite(p.eye.y) || !std::isfinite(p.eye.z) || !std::isfinite(p.yawDeg) ||
        !std::isfinite(p.pitchDeg) || !std::isfinite(p.spinDeg))
      finding("the pose became non-finite");
    record += formatEvent(e) + "\n";
  }
  std::vector<InputEvent> back;
  try {
    back = parseReplay(record, "record.txt");
  } catch (const nprt::FileError&) {
    finding("a record that its own reader refuses");
  }
  if (back.size() != events.size()) finding("a record with another event count");
  for (std::size_t i = 0; i < events.size(); ++i)
    if (back[i].type != events[i].type || back[i].key != events[i].key || back[i].button != events[i].button)
      finding("a record whose events differ");
  return 0;
}
