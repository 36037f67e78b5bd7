#pragma once
// The viewer's input as a timed script (`nprt view --replay FILE`, `--record FILE`): one event per
// line, time in seconds since the start, then what happened. Replayed with a fixed simulated
// clock (kReplayFrameSeconds per frame), so a replay gives the same frames on every machine.
//
//   # comment
//   0.00 key down w              keys: a-z, 0-9, space, escape
//   1.00 key up w
//   1.20 mouse move 320 240      window coordinates, origin top left
//   1.20 mouse down left         buttons: left, right
//   1.50 mouse up left
//   2.00 resize 800 600
//   9.00 quit

#include <string>
#include <vector>

namespace nprt::viewer {

/// The simulated frame time of a replay: 60 frames per second.
inline constexpr double kReplayFrameSeconds = 1.0 / 60.0;

struct InputEvent {
  enum class Type { KeyDown, KeyUp, MouseMove, MouseDown, MouseUp, Resize, Quit };
  double time = 0;
  Type type = Type::Quit;
  char key = 0;        ///< 'a'..'z', '0'..'9', ' ' (space), 27 (escape)
  int button = 0;      ///< 0 left, 1 right
  double x = 0, y = 0; ///< mouse position, or the new width and height
};

/// Reads a replay file; throws nprt::FileError with its line on anything malformed (times must
/// lie in [0, 1e7] seconds and not decrease).
std::vector<InputEvent> readReplay(const std::string& path);
/// The same from text (`name` for messages).
std::vector<InputEvent> parseReplay(const std::string& text, const std::string& name);
/// One event as a line of the format (no newline).
std::string formatEvent(const InputEvent& e);

} // namespace nprt::viewer
