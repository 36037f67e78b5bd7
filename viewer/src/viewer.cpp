#include "nprt/viewer/viewer.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/names.hpp"
#include "nprt/core/stages.hpp"
#include "nprt/imageio/image_io.hpp"
#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/icosphere.hpp"
#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/reference/compare.hpp"
#include "nprt/reference/gl_renderer.hpp"
#include "nprt/reference/line_visibility.hpp"
#include "nprt/viewer/controls.hpp"

#include <epoxy/gl.h>
// epoxy first: GLFW must not include its own GL header.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <glm/gtc/type_ptr.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <future>
#include <iostream>
#include <map>
#include <memory>
#include <tuple>
#include <utility>

namespace nprt::viewer {

namespace {

const char* kHelp = R"(nprt view controls (lowercase keys):
  left drag     look around              W A S D       forward, left, back, right
  Z / space     up / down                Q             spin the model about its up axis (toggle)
  E             print the frame rate once a second (toggle)
  R             next style (normals, depth, flat, three-tone, pencil, gooch, curvature)
  B             switch backend (cpu, gl)  L             lines on / off
  T             next curvature estimator (the hatching directions; the curvature style)
  right drag    move the light           O             hide / show the light's sphere
  P             screenshot (PNG of exactly what the window shows)
  C             split view: CPU | GL | overlay of their differences, mismatches in the title bar
  H             this help, and the keys in the title bar (toggle)      Esc   quit
Left drag, W A S D, Z, space, Q, E and R are the report's own keys.
)";

/// The keys in one line, for the title bar (H): the window shows them, not only the terminal.
const char* kTitleKeys = "keys: drag look | W A S D Z space move | Q spin | E fps | R style | B backend | L lines | "
                         "T estimator | right drag light | O sphere | P screenshot | C split | H help | Esc quit";

/// The styles R cycles through: every style of the table but the primitive-id and diffuse debug styles.
std::vector<shading::Style> cycleStyles() {
  std::vector<shading::Style> s;
  for (const shading::StyleInfo& i : shading::styles())
    if (i.style != shading::Style::PrimitiveId && i.style != shading::Style::Diffuse) s.push_back(i.style);
  return s;
}

std::string glfwMessage;
void onGlfwError(int, const char* description) { glfwMessage = description ? description : "unknown"; }

struct GlfwSession {
  GlfwSession() {
    glfwSetErrorCallback(onGlfwError);
    const char* display = std::getenv("DISPLAY");
    if (!display || !*display) throw Error("view: no display: DISPLAY is not set (run it under X, or xvfb-run)");
    if (!glfwInit()) throw Error(std::string("view: cannot open the display '") + display + "': " + glfwMessage);
  }
  ~GlfwSession() { glfwTerminate(); }
  GlfwSession(const GlfwSession&) = delete;
  GlfwSession& operator=(const GlfwSession&) = delete;
};

/// Draws an RGBA8 image (bottom row first) into the window, one texel per pixel: texelFetch at
/// gl_FragCoord, so no filtering or scaling can change a value.
class Presenter {
public:
  Presenter() {
    const char* vs = "#version 450 core\nvoid main() {\n"
                     "  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);\n"
                     "  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);\n}\n";
    const char* fs = "#version 450 core\nuniform sampler2D image;\nout vec4 colour;\n"
                     "void main() { colour = texelFetch(image, ivec2(gl_FragCoord.xy), 0); }\n";
    program_ = glCreateProgram();
    for (auto [type, src] : {std::pair{GL_VERTEX_SHADER, vs}, std::pair{GL_FRAGMENT_SHADER, fs}}) {
      const GLuint s = glCreateShader(type);
      glShaderSource(s, 1, &src, nullptr);
      glCompileShader(s);
      glAttachShader(program_, s);
      glDeleteShader(s);
    }
    glLinkProgram(program_);
    GLint ok = 0;
    glGetProgramiv(program_, GL_LINK_STATUS, &ok);
    if (!ok) throw Error("view: the presentation shader did not link");
    glGenVertexArrays(1, &vao_);
    glGenTextures(1, &texture_);
  }
  ~Presenter() {
    glDeleteTextures(1, &texture_);
    glDeleteVertexArrays(1, &vao_);
    glDeleteProgram(program_);
  }
  Presenter(const Presenter&) = delete;
  Presenter& operator=(const Presenter&) = delete;

  void draw(int width, int height, const std::vector<raster::Rgba8>& pixels) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, width, height);
    glDisable(GL_DEPTH_TEST), glDisable(GL_CULL_FACE), glDisable(GL_BLEND), glDisable(GL_DITHER);
    glColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    if (width != w_ || height != h_) {
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
      w_ = width, h_ = height;
    } else {
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
    }
    glUseProgram(program_);
    glUniform1i(glGetUniformLocation(program_, "image"), 0);
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }

private:
  GLuint program_ = 0, vao_ = 0, texture_ = 0;
  int w_ = 0, h_ = 0;
};

/// What the window shows now, bottom row first (the back buffer, before the swap).
std::vector<raster::Rgba8> readWindow(int width, int height) {
  std::vector<raster::Rgba8> pixels(static_cast<std::size_t>(width) * height);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  for (raster::Rgba8& p : pixels) p[3] = 255; // the window has no alpha to show
  return pixels;
}

std::string poseText(const shading::Pose& p) {
  char b[160];
  std::snprintf(b, sizeof b, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", p.eye.x, p.eye.y, p.eye.z, p.yawDeg, p.pitchDeg,
                p.spinDeg);
  return b;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string fmtLight(float az, float el) {
  char b[64];
  std::snprintf(b, sizeof b, "%.9g,%.9g", az, el);
  return b;
}

} // namespace

int runViewer(const ViewerOptions& o) {
  const auto started = std::chrono::steady_clock::now(); // for the first frame's latency, printed
  // Everything that can be wrong with the input is found before a window opens.
  std::vector<InputEvent> script;
  if (!o.replay.empty()) script = readReplay(o.replay);
  if (o.frames > 0 && o.replay.empty()) throw Error("view: --frames needs --replay");
  if (!o.outDir.empty() && o.frames == 0) throw Error("view: --out-dir needs --replay and --frames");
  std::ofstream record;
  if (!o.record.empty()) {
    record.open(o.record);
    if (!record) throw FileError(o.record, 0, "cannot write the record file");
    record << "# nprt view --record: time in seconds, then the event (nprt view --replay reads it)\n";
  }
  Stage stage("view: mesh");
  const preprocess::Mesh mesh = preprocess::readMesh(o.mesh);
  shading::checkSceneOptions(o.scene);

  // The scenes' options: one per (style, estimator, lines), the estimator only for the styles
  // that estimate curvature.
  const auto estimators = preprocess::estimatorNames();
  using SceneKey = std::tuple<shading::Style, std::size_t, bool>;
  auto optionsFor = [&](const SceneKey& key) {
    shading::SceneOptions so = o.scene;
    so.style = std::get<0>(key);
    so.estimator = std::string(estimators[std::get<1>(key)]);
    if (so.estimator != o.scene.estimator)
      so.estimatorOptions.normals = preprocess::defaultNormalWeighting(so.estimator);
    so.lines = std::get<2>(key) ? o.scene.lines : preprocess::LineTypeSet{};
    return so;
  };
  std::size_t estimator = 0;
  for (std::size_t i = 0; i < estimators.size(); ++i)
    if (estimators[i] == o.scene.estimator) estimator = i;
  auto keyOf = [&](shading::Style st, bool withLines) {
    return SceneKey{st, shading::styleInfo(st).estimatesCurvature() ? estimator : 0, withLines};
  };
  // The first scene is made on another thread while the window and its GL context open (some
  // 150 ms on llvmpipe under Xvfb, as long as a cold pencil scene's solves).
  const SceneKey firstKey = keyOf(o.scene.style, o.scene.lines.any());
  auto firstScene = std::async(std::launch::async, [&, so = optionsFor(firstKey)] {
    const auto t0 = std::chrono::steady_clock::now();
    auto scene = std::make_unique<shading::Scene>(shading::makeScene(mesh, so));
    return std::pair{std::move(scene), secondsSince(t0)};
  });
  const std::string meshName = o.mesh.stem().string();

  stage.next("view: window and GL context");
  GlfwSession glfw;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_SAMPLES, 0);
  glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_FALSE);
  GLFWwindow* window = glfwCreateWindow(o.scene.width, o.scene.height, "nprt view - H: keys", nullptr, nullptr);
  if (!window) throw Error("view: the display offers no OpenGL 4.5 core context: " + glfwMessage);
  struct WindowGuard {
    GLFWwindow* w;
    ~WindowGuard() { glfwDestroyWindow(w); }
  } windowGuard{window};
  glfwMakeContextCurrent(window);
  glfwSwapInterval(0); // measure the renderer, not the display's refresh
  std::cout << "nprt view: " << glGetString(GL_RENDERER) << ", OpenGL " << glGetString(GL_VERSION) << "\n";

  // Live input: GLFW's callbacks queue events, stamped with the time since the start.
  struct Live {
    std::vector<InputEvent> queue;
    std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  } live;
  glfwSetWindowUserPointer(window, &live);
  glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int) {
    auto& l = *static_cast<Live*>(glfwGetWindowUserPointer(w));
    if (action == GLFW_REPEAT) return;
    InputEvent e;
    e.time = secondsSince(l.t0);
    e.type = action == GLFW_PRESS ? InputEvent::Type::KeyDown : InputEvent::Type::KeyUp;
    if (key >= GLFW_KEY_A && key <= GLFW_KEY_Z)
      e.key = static_cast<char>('a' + (key - GLFW_KEY_A));
    else if (key >= GLFW_KEY_0 && key <= GLFW_KEY_9)
      e.key = static_cast<char>('0' + (key - GLFW_KEY_0));
    else if (key == GLFW_KEY_SPACE)
      e.key = ' ';
    else if (key == GLFW_KEY_ESCAPE)
      e.key = 27;
    else
      return;
    l.queue.push_back(e);
  });
  glfwSetCursorPosCallback(window, [](GLFWwindow* w, double x, double y) {
    auto& l = *static_cast<Live*>(glfwGetWindowUserPointer(w));
    InputEvent e;
    e.time = secondsSince(l.t0), e.type = InputEvent::Type::MouseMove, e.x = x, e.y = y;
    l.queue.push_back(e);
  });
  glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int button, int action, int) {
    if (button != GLFW_MOUSE_BUTTON_LEFT && button != GLFW_MOUSE_BUTTON_RIGHT) return;
    auto& l = *static_cast<Live*>(glfwGetWindowUserPointer(w));
    InputEvent e;
    e.time = secondsSince(l.t0);
    e.type = action == GLFW_PRESS ? InputEvent::Type::MouseDown : InputEvent::Type::MouseUp;
    e.button = button == GLFW_MOUSE_BUTTON_LEFT ? 0 : 1;
    l.queue.push_back(e);
  });

  // State: the start pose is `nprt render`'s camera for the same options.
  const float aspect0 = static_cast<float>(o.scene.width) / static_cast<float>(o.scene.height);
  Controls controls(o.scene.pose ? *o.scene.pose : shading::orbitPose(o.scene.camera, aspect0), o.scene.camera.up,
                    o.scene.lightAzimuthDeg, o.scene.lightElevationDeg);
  const std::vector<shading::Style> styleCycle = cycleStyles();
  shading::Style style = o.scene.style;
  const bool linesAvailable = o.scene.lines.any();
  bool lines = linesAvailable, printFps = false, split = false, marker = true, titleKeys = false;
  // The light's sphere: a subdivided icosahedron, placed each frame 1.2 model radii out from the
  // centre in the light's direction (the light itself is 100 units away, off screen).
  preprocess::Mesh sphere;
  const preprocess::Icosphere ico = preprocess::icosphere(2);
  for (const glm::dvec3& q : ico.positions)
    sphere.positions.emplace_back(glm::normalize(glm::dvec3(glm::vec3(q))) *
                                  0.04); // as the test sphere of radius 0.04 has them
  sphere.triangles = ico.triangles;
  shading::Backend backend = o.backend;

  // Scenes, made once per (style, estimator, lines) and kept: the preprocessing (curvature, hatch
  // coordinates, feature edges) is paid once, each frame only sets the camera and the lines.
  std::map<SceneKey, std::unique_ptr<shading::Scene>> scenes;
  auto sceneNow = [&]() -> shading::Scene& {
    const SceneKey key = keyOf(style, lines);
    auto& s = scenes[key];
    if (!s) {
      const shading::SceneOptions so = optionsFor(key);
      double seconds = 0;
      if (firstScene.valid() && key == firstKey) {
        std::tie(s, seconds) = firstScene.get();
      } else {
        const auto t0 = std::chrono::steady_clock::now();
        s = std::make_unique<shading::Scene>(shading::makeScene(mesh, so));
        seconds = secondsSince(t0);
      }
      std::cout << "scene: " << shading::styleName(style) << (lines ? " with lines" : "") << ", estimator "
                << so.estimator << ", made in " << seconds * 1e3 << " ms\n";
    }
    return *s;
  };

  stage.next("view: GL programs");
  reference::GlRenderer gl;
  stage.stop();
  const shading::Scene* uploaded = nullptr;
  Presenter presenter;
  raster::Framebuffer cpuFrame(1, 1, raster::DepthFormat::D24, true);
  std::size_t frame = 0, screenshots = 0, scriptAt = 0;
  double fpsSince = 0, fpsFrames = 0, linesMs = 0, renderMs = 0, presentMs = 0;
  bool quit = false;
  std::ofstream poses;
  if (!o.outDir.empty()) {
    std::filesystem::create_directories(o.outDir);
    poses.open(o.outDir / "poses.txt");
  }
  std::string lastPose = poseText(controls.pose());
  std::cout << "pose: " << lastPose << "\nstyle: " << shading::styleName(style) << "\nbackend: " << nameOf(backend)
            << "\n"
            << std::flush;
  double lastTime = 0;

  while (!quit && !glfwWindowShouldClose(window)) {
    // Time: the replay's fixed clock, or the wall clock.
    const double now = o.replay.empty() ? secondsSince(live.t0) : static_cast<double>(frame) * kReplayFrameSeconds;
    const double dt = frame == 0 ? 0.0 : now - lastTime;
    lastTime = now;
    std::vector<InputEvent> events;
    if (o.replay.empty()) {
      events.swap(live.queue);
    } else {
      live.queue.clear(); // a replay ignores the live input
      while (scriptAt < script.size() && script[scriptAt].time <= now) events.push_back(script[scriptAt++]);
      // A replay ends: at its frame count, at a quit, or at the end of its script.
      if (o.frames == 0 && scriptAt == script.size()) quit = true;
    }
    // The keys held since the last frame move the eye over [last, now]; then this frame's events.
    controls.advance(dt);
    for (const InputEvent& e : events) {
      if (record.is_open()) record << formatEvent(e) << "\n";
      if (e.type == InputEvent::Type::Quit) quit = true;
      if (e.type == InputEvent::Type::Resize) glfwSetWindowSize(window, static_cast<int>(e.x), static_cast<int>(e.y));
      controls.apply(e);
    }
    bool screenshot = false;
    for (char k : controls.pressed()) {
      switch (k) {
      case 27: quit = true; break;
      case 'e': printFps = !printFps; break;
      case 'h':
        std::cout << kHelp;
        titleKeys = !titleKeys;
        if (titleKeys) glfwSetWindowTitle(window, (std::string("nprt view - ") + kTitleKeys).c_str());
        break;
      case 'o':
        marker = !marker;
        std::cout << "light sphere: " << (marker ? "shown" : "hidden") << "\n";
        break;
      case 'p': screenshot = true; break;
      case 'c':
        split = !split;
        std::cout << "split: " << (split ? "on" : "off") << "\n";
        break;
      case 'b':
        backend = backend == shading::Backend::Cpu ? shading::Backend::Gl : shading::Backend::Cpu;
        std::cout << "backend: " << nameOf(backend) << "\n";
        break;
      case 'l':
        if (linesAvailable) lines = !lines;
        std::cout << "lines: " << (lines ? "on" : "off") << "\n";
        break;
      case 'r': {
        std::size_t i = 0;
        while (i < styleCycle.size() && styleCycle[i] != style) ++i;
        style = styleCycle[(i + 1) % styleCycle.size()];
        std::cout << "style: " << shading::styleName(style) << "\n";
        break;
      }
      case 't':
        estimator = (estimator + 1) % estimators.size();
        std::cout << "estimator: " << estimators[estimator] << "\n";
        break;
      default: break;
      }
    }
    if (quit) break;
    // The pose, whenever it has changed and come to rest (no key or button held, no spin).
    if (!controls.moving() && !controls.spinning() && poseText(controls.pose()) != lastPose) {
      lastPose = poseText(controls.pose());
      std::cout << "pose: " << lastPose << "\n";
    }

    // The frame: the scene for this pose, size and light.
    int width = 0, height = 0;
    glfwGetFramebufferSize(window, &width, &height);
    width = std::max(width, 1), height = std::max(height, 1);
    shading::Scene& scene = sceneNow();
    const int panel = split ? std::max(1, width / 3) : width;
    scene.width = panel, scene.height = height;
    scene.lightEye = shading::lightEyeFrom(controls.lightAzimuthDeg(), controls.lightElevationDeg());
    const auto t0 = std::chrono::steady_clock::now();
    shading::setCamera(scene, shading::poseCamera(controls.pose(), o.scene.camera,
                                                  static_cast<float>(panel) / static_cast<float>(height)));
    if (o.embreeLines && !scene.linePoints.empty()) (void)reference::applyEmbreeLineVisibility(scene);
    scene.marker.reset();
    if (marker) {
      const glm::vec3 dir = glm::normalize(glm::inverse(glm::mat3(scene.camera.view)) * scene.lightEye);
      shading::Marker m;
      for (const glm::vec3& p : sphere.positions) m.positions.push_back(p + 1.2F * dir);
      for (const auto& t : sphere.triangles) m.indices.insert(m.indices.end(), t.begin(), t.end());
      scene.marker = std::move(m);
    }
    const double tLines = secondsSince(t0);

    const auto t1 = std::chrono::steady_clock::now();
    auto renderCpu = [&] {
      if (cpuFrame.width() != scene.width || cpuFrame.height() != scene.height)
        cpuFrame = raster::Framebuffer(scene.width, scene.height, raster::DepthFormat::D24, true);
      shading::renderCpu(scene, cpuFrame);
    };
    auto renderGl = [&] {
      if (uploaded != &scene) gl.upload(scene), uploaded = &scene;
      gl.draw(scene);
    };
    double tRender = 0;
    if (split) {
      renderCpu();
      renderGl();
      const raster::Framebuffer glFrame = gl.readBack();
      tRender = secondsSince(t1);
      const reference::CompareMetrics m = reference::compareImages(cpuFrame, glFrame);
      // CPU | GL | the compare module's overlay (reference/compare.hpp).
      const std::vector<raster::Rgba8> overlay = reference::overlayImage(cpuFrame, glFrame);
      std::vector<raster::Rgba8> composite(static_cast<std::size_t>(width) * height, raster::Rgba8{0, 0, 0, 255});
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < panel; ++x) {
          const raster::Rgba8 a = cpuFrame.colour(x, y), b = glFrame.colour(x, y);
          const std::size_t row = static_cast<std::size_t>(y) * width;
          composite[row + x] = {a[0], a[1], a[2], 255};
          if (panel + x < width) composite[row + panel + x] = {b[0], b[1], b[2], 255};
          if (2 * panel + x < width) composite[row + 2 * panel + x] = overlay[cpuFrame.index(x, y)];
        }
      presenter.draw(width, height, composite);
      char title[256];
      std::snprintf(title, sizeof title,
                    "nprt view - %s - %s - split CPU | GL | overlay - %llu mismatches, %.4f%% within 1",
                    meshName.c_str(), std::string(shading::styleName(style)).c_str(),
                    static_cast<unsigned long long>(m.pixels - m.within1Pixels),
                    100.0 * static_cast<double>(m.within1Pixels) / static_cast<double>(m.pixels));
      glfwSetWindowTitle(window, title);
    } else if (backend == shading::Backend::Cpu) {
      renderCpu();
      tRender = secondsSince(t1);
      presenter.draw(width, height, std::as_const(cpuFrame).colours());
    } else {
      renderGl();
      glBindFramebuffer(GL_READ_FRAMEBUFFER, gl.framebuffer());
      glReadBuffer(GL_COLOR_ATTACHMENT0);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
      glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      glFinish();
      tRender = secondsSince(t1);
    }
    const auto t2 = std::chrono::steady_clock::now();
    if (screenshot || poses.is_open()) {
      const std::vector<raster::Rgba8> shown = readWindow(width, height);
      if (screenshot) {
        const std::filesystem::path path = (o.outDir.empty() ? std::filesystem::path(".") : o.outDir) /
                                           ("nprt-view-" + std::to_string(++screenshots) + ".png");
        nprt::imageio::writeImage(path, width, height, shown);
        std::cout << "screenshot: " << path.string() << "\n";
      }
      if (poses.is_open() && frame < static_cast<std::size_t>(o.frames)) {
        char name[64];
        std::snprintf(name, sizeof name, "frame-%04zu.png", frame);
        nprt::imageio::writeImage(o.outDir / name, width, height, shown);
        poses << name << " " << poseText(controls.pose()) << " " << shading::styleName(style) << " " << nameOf(backend)
              << " " << width << "x" << height << " " << (lines ? "lines" : "nolines") << " "
              << fmtLight(controls.lightAzimuthDeg(), controls.lightElevationDeg()) << " " << estimators[estimator]
              << (marker ? " light-sphere" : "") << "\n";
      }
    }
    glfwSwapBuffers(window);
    glfwPollEvents();
    const double tPresent = secondsSince(t2);
    if (frame == 0) // what the issue of latency asks of the viewer: start to the first frame shown
      std::cout << "first frame: " << secondsSince(started) * 1e3 << " ms after the viewer started (render "
                << tRender * 1e3 << " ms, present " << tPresent * 1e3 << " ms)\n";

    ++frame;
    if (o.frames > 0 && frame >= static_cast<std::size_t>(o.frames)) quit = true;
    fpsFrames += 1, linesMs += tLines * 1e3, renderMs += tRender * 1e3, presentMs += tPresent * 1e3;
    const double wall = secondsSince(live.t0);
    if (wall - fpsSince >= 1.0) {
      const double fps = fpsFrames / (wall - fpsSince);
      if (printFps)
        std::printf(
            "fps: %.1f, %.2f ms/frame (lines for the view %.2f ms, render %.2f ms, present %.2f ms), backend %s, "
            "%dx%d\n",
            fps, 1e3 / fps, linesMs / fpsFrames, renderMs / fpsFrames, presentMs / fpsFrames,
            std::string(nameOf(backend)).c_str(), width, height);
      std::fflush(stdout);
      fpsSince = wall, fpsFrames = linesMs = renderMs = presentMs = 0;
      if (!split && !titleKeys) {
        char title[256];
        std::snprintf(title, sizeof title, "nprt view - %s - %s - %s - %.0f FPS - H: keys", meshName.c_str(),
                      std::string(shading::styleName(style)).c_str(), std::string(nameOf(backend)).c_str(), fps);
        glfwSetWindowTitle(window, title);
      }
    }
    std::cout << std::flush;
  }
  std::cout << "pose: " << poseText(controls.pose()) << "\n" << std::flush;
  return 0;
}

} // namespace nprt::viewer
