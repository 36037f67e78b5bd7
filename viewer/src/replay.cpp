#include "nprt/viewer/replay.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/file.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace nprt::viewer {

namespace {
std::string keyName(char k) {
  if (k == ' ') return "space";
  if (k == 27) return "escape";
  return std::string(1, k);
}

bool parseKey(const std::string& s, char& k) {
  if (s == "space") return k = ' ', true;
  if (s == "escape") return k = 27, true;
  if (s.size() == 1 && ((s[0] >= 'a' && s[0] <= 'z') || (s[0] >= '0' && s[0] <= '9'))) return k = s[0], true;
  return false;
}

bool parseNumber(const std::string& s, double& v) {
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(v);
}
} // namespace

std::vector<InputEvent> parseReplay(const std::string& text, const std::string& name) {
  std::vector<InputEvent> events;
  std::istringstream in(text);
  std::string line;
  std::size_t lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string t; words >> t;) w.push_back(t);
    if (w.empty()) continue;
    auto fail = [&](const std::string& what) -> void { throw FileError(name, lineNo, what); };
    InputEvent e;
    // A session is recorded in seconds from its start; 1e7 s (four months) bounds any real one and keeps the
    // record's fixed-point time exact to its four decimals.
    if (!parseNumber(w[0], e.time) || e.time < 0 || e.time > 1e7)
      fail("expected a time in seconds in [0, 1e7], found '" + w[0] + "'");
    if (!events.empty() && e.time < events.back().time) fail("expected times that do not decrease");
    const std::size_t n = w.size();
    if (n == 4 && w[1] == "key" && (w[2] == "down" || w[2] == "up")) {
      e.type = w[2] == "down" ? InputEvent::Type::KeyDown : InputEvent::Type::KeyUp;
      if (!parseKey(w[3], e.key)) fail("expected a key a-z, 0-9, space or escape, found '" + w[3] + "'");
    } else if (n == 5 && w[1] == "mouse" && w[2] == "move") {
      e.type = InputEvent::Type::MouseMove;
      // Window coordinates: a window is at most 8192 pixels, a drag beyond it far less than 1e7.
      if (!parseNumber(w[3], e.x) || !parseNumber(w[4], e.y) || std::abs(e.x) > 1e7 || std::abs(e.y) > 1e7)
        fail("expected 'mouse move X Y' with two numbers within +-1e7");
    } else if (n == 4 && w[1] == "mouse" && (w[2] == "down" || w[2] == "up")) {
      e.type = w[2] == "down" ? InputEvent::Type::MouseDown : InputEvent::Type::MouseUp;
      if (w[3] != "left" && w[3] != "right") fail("expected a mouse button left or right, found '" + w[3] + "'");
      e.button = w[3] == "left" ? 0 : 1;
    } else if (n == 4 && w[1] == "resize") {
      e.type = InputEvent::Type::Resize;
      if (!parseNumber(w[2], e.x) || !parseNumber(w[3], e.y) || e.x < 1 || e.y < 1 || e.x > 8192 || e.y > 8192 ||
          e.x != std::floor(e.x) || e.y != std::floor(e.y))
        fail("expected 'resize W H' with whole sizes in [1, 8192]");
    } else if (n == 2 && w[1] == "quit") {
      e.type = InputEvent::Type::Quit;
    } else {
      fail("expected 'key down|up K', 'mouse move X Y', 'mouse down|up left|right', 'resize W H' or 'quit' after "
           "the time, found '" +
           line.substr(line.find_first_not_of(" \t")) + "'");
    }
    events.push_back(e);
  }
  return events;
}

std::vector<InputEvent> readReplay(const std::string& path) {
  return parseReplay(readRegularFile(path, "a replay file", std::uintmax_t(1) << 30), path);
}

std::string formatEvent(const InputEvent& e) {
  char t[32]; // a time is at most 1e7 (parseReplay): 13 characters
  std::snprintf(t, sizeof t, "%.4f", e.time);
  std::string s = t;
  switch (e.type) {
  case InputEvent::Type::KeyDown: return s + " key down " + keyName(e.key);
  case InputEvent::Type::KeyUp: return s + " key up " + keyName(e.key);
  case InputEvent::Type::MouseMove: {
    char b[720]; // two doubles of up to 309 digits each: no record line is ever cut
    std::snprintf(b, sizeof b, " mouse move %.1f %.1f", e.x, e.y);
    return s + b;
  }
  case InputEvent::Type::MouseDown: return s + " mouse down " + (e.button ? "right" : "left");
  case InputEvent::Type::MouseUp: return s + " mouse up " + (e.button ? "right" : "left");
  case InputEvent::Type::Resize:
    return s + " resize " + std::to_string(static_cast<int>(e.x)) + " " + std::to_string(static_cast<int>(e.y));
  case InputEvent::Type::Quit: return s + " quit";
  }
  return s;
}

} // namespace nprt::viewer
