// The viewer's controls and replay format, without a window (the window itself: viewer_x11.py).

#include "nprt/core/error.hpp"
#include "nprt/viewer/controls.hpp"
#include "nprt/viewer/replay.hpp"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <cmath>

using namespace nprt;
using namespace nprt::viewer;
using Catch::Matchers::Contains;

namespace {
InputEvent key(double t, char k, bool down) {
  InputEvent e;
  e.time = t, e.key = k, e.type = down ? InputEvent::Type::KeyDown : InputEvent::Type::KeyUp;
  return e;
}
} // namespace

TEST_CASE("Controls: a held key moves the eye by speed x time, whatever the frame rate", "[viewer]") {
  for (double frame : {1.0 / 240, 1.0 / 60, 1.0 / 7}) {
    INFO("frame " << frame);
    shading::Pose start;
    start.eye = {0, 0, 3}, start.yawDeg = 180; // looking down -z from +z (y up): the orbit camera's front view
    Controls c(start, shading::UpAxis::Y, 0, 0);
    c.apply(key(0, 'w', true));
    const int frames = static_cast<int>(std::lround(1.5 / frame));
    for (int i = 0; i < frames; ++i) c.advance(frame);
    c.apply(key(1.5, 'w', false));
    c.advance(frame); // nothing held: no motion
    const double moved = frames * frame * Controls::kSpeed;
    CHECK(c.pose().eye.z == Approx(3.0 - moved).margin(1e-4));
    CHECK(c.pose().eye.x == Approx(0).margin(1e-4));
    CHECK(c.pose().eye.y == Approx(0).margin(1e-6));
  }
  // A, D strafe along the right vector; Z and space move along up; opposite keys cancel.
  Controls c({{0, 0, 3}, 180, 0, 0}, shading::UpAxis::Y, 0, 0);
  c.apply(key(0, 'd', true));
  c.apply(key(0, 'z', true));
  c.advance(0.5);
  CHECK(c.pose().eye.x == Approx(0.5).margin(1e-5)); // facing -z with y up (GL eye space), the right hand is +x
  CHECK(c.pose().eye.y == Approx(0.5).margin(1e-6));
  c.apply(key(0.5, 'a', true));
  c.apply(key(0.5, ' ', true));
  const glm::vec3 before = c.pose().eye;
  c.advance(0.5);
  CHECK(glm::length(c.pose().eye - before) == Approx(0).margin(1e-6));
}

TEST_CASE("Controls: left drag looks, right drag moves the light, Q spins, one-shot keys are handed over", "[viewer]") {
  Controls c({{0, 0, 3}, 180, 0, 0}, shading::UpAxis::Y, -30, 30);
  InputEvent m;
  m.type = InputEvent::Type::MouseMove, m.x = 100, m.y = 100;
  c.apply(m);
  m.type = InputEvent::Type::MouseDown, m.button = 0;
  c.apply(m);
  m.type = InputEvent::Type::MouseMove, m.x = 150, m.y = 80;
  c.apply(m);
  CHECK(c.pose().yawDeg == Approx(180 + 50 * Controls::kLookDegPerPixel));
  CHECK(c.pose().pitchDeg == Approx(20 * Controls::kLookDegPerPixel));
  CHECK(c.moving());
  m.type = InputEvent::Type::MouseUp;
  c.apply(m);
  CHECK_FALSE(c.moving());
  m.type = InputEvent::Type::MouseDown, m.button = 1;
  c.apply(m);
  m.type = InputEvent::Type::MouseMove, m.x = 160, m.y = 90;
  c.apply(m);
  CHECK(c.lightAzimuthDeg() == Approx(-30 + 10 * Controls::kLightDegPerPixel));
  CHECK(c.lightElevationDeg() == Approx(30 - 10 * Controls::kLightDegPerPixel));
  CHECK(c.pose().yawDeg == Approx(180 + 50 * Controls::kLookDegPerPixel)); // the view did not move
  c.apply(key(1, 'q', true));
  c.advance(2.0);
  CHECK(c.pose().spinDeg == Approx(2 * Controls::kSpinDegPerSecond));
  for (char k : {'r', 'e', 'b', 'w'}) c.apply(key(2, k, true));
  CHECK(c.pressed() == std::vector<char>{'r', 'e', 'b'}); // movement keys are held, not pressed
  CHECK(c.pressed().empty());
}

TEST_CASE("Replay: the format read back as written, malformed lines named with file and line", "[viewer]") {
  const std::string text = "# a flight\n0 key down w\n0.5 key up w\n0.5 mouse move 10.5 20\n0.6 mouse down right\n"
                           "0.7 mouse up right\n1 resize 640 480\n1.25 key down space\n1.5 key down escape\n2 quit\n";
  const std::vector<InputEvent> events = parseReplay(text, "flight.txt");
  REQUIRE(events.size() == 9);
  std::string again;
  for (const InputEvent& e : events) again += formatEvent(e) + "\n";
  const std::vector<InputEvent> reread = parseReplay(again, "again.txt");
  REQUIRE(reread.size() == events.size());
  for (std::size_t i = 0; i < events.size(); ++i) {
    CHECK(reread[i].type == events[i].type);
    CHECK(reread[i].time == Approx(events[i].time));
    CHECK(reread[i].key == events[i].key);
    CHECK(reread[i].x == events[i].x);
  }
  CHECK(events[6].key == ' ');
  CHECK(events[7].key == 27);
  auto error = [](const std::string& t) {
    try {
      (void)parseReplay(t, "bad.txt");
    } catch (const FileError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  CHECK_THAT(error("0 key down w\nx key up w\n"), Contains("bad.txt:2: expected a time in seconds"));
  CHECK_THAT(error("1 key down w\n0.5 key up w\n"), Contains("bad.txt:2: expected times that do not decrease"));
  CHECK_THAT(error("0 key down F1\n"), Contains("bad.txt:1: expected a key a-z, 0-9, space or escape"));
  CHECK_THAT(error("0 resize 0 480\n"), Contains("bad.txt:1: expected 'resize W H' with whole sizes"));
  CHECK_THAT(error("0 mouse down middle\n"), Contains("bad.txt:1: expected a mouse button left or right"));
  CHECK_THAT(error("\n\n0 jump\n"), Contains("bad.txt:3: expected 'key down|up K'"));
  CHECK_THROWS_WITH(readReplay("/nonexistent/replay.txt"), Contains("/nonexistent/replay.txt: cannot open"));
}

TEST_CASE("Replay: huge drags keep the pose finite, records round-trip, folders and far coordinates are refused",
          "[viewer][reliability]") {
  // A drag of 1e308 pixels (the reliability issue's item 7) made the pose NaN: black frames.
  Controls c({{0, 0, 3}, 180, 0, 0}, shading::UpAxis::Y, -30, 30);
  InputEvent m;
  m.type = InputEvent::Type::MouseMove, m.x = 0, m.y = 0;
  c.apply(m);
  for (int button : {0, 1}) {
    m.type = InputEvent::Type::MouseDown, m.button = button;
    c.apply(m);
  }
  m.type = InputEvent::Type::MouseMove, m.x = 1e308, m.y = 1e308; // a drag of 1e308
  c.apply(m);
  CHECK(std::isfinite(c.pose().yawDeg));
  CHECK(c.pose().pitchDeg == -89.0F);
  CHECK(std::isfinite(c.lightAzimuthDeg()));
  m.x = -1e308, m.y = -1e308; // a drag of -2e308: infinite in double, taken as no drag
  c.apply(m);
  CHECK(std::isfinite(c.pose().yawDeg));
  CHECK(c.pose().pitchDeg == -89.0F);
  CHECK(std::isfinite(c.lightAzimuthDeg()));
  // The record of the largest coordinates a replay takes reads back as written, never cut.
  m.x = -1e7, m.y = 9999999.5;
  const std::string line = formatEvent(m);
  const std::vector<InputEvent> back = parseReplay(line + "\n", "rec.txt");
  REQUIRE(back.size() == 1);
  CHECK(back[0].x == m.x);
  CHECK(back[0].y == m.y);
  // The latest time a replay takes reads back exactly; a later one (fuzz_replay's finding: 4.4e41 s was
  // cut to 31 characters and read back as another, earlier time) is refused.
  m.time = 1e7;
  CHECK(parseReplay(formatEvent(m) + "\n", "rec.txt").at(0).time == 1e7);
  CHECK_THROWS_WITH(parseReplay("1e7 quit\n4.4e41 quit\n", "rec.txt"),
                    Contains("rec.txt:2: expected a time in seconds in [0, 1e7], found '4.4e41'"));
  m.time = 0;
  m.x = 1e308;
  CHECK(formatEvent(m).size() > 300); // the whole number, not 64 bytes of it
  CHECK_THROWS_WITH(parseReplay(formatEvent(m) + "\n", "rec.txt"),
                    Contains("rec.txt:1: expected 'mouse move X Y' with two numbers within +-1e7"));
  CHECK_THROWS_WITH(readReplay("/tmp"), Contains("/tmp: expected a replay file, found a directory"));
}
