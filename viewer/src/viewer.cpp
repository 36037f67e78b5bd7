#include "nprt/viewer/viewer.hpp"
#include "nprt/preprocess/mesh_cache.hpp"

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
/// The style R goes to from `style`, and the estimator T goes to from `estimator`.
shading::Style nextStyle(shading::Style style) {
  static const std::vector<shading::Style> cycle = cycleStyles();
  std::size_t i = 0;
  while (i < cycle.size() && cycle[i] != style) ++i;
  return cycle[(i + 1) % cycle.size()];
}
std::size_t nextEstimator(std::size_t estimator) { return (estimator + 1) % preprocess::estimatorNames().size(); }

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

/// Live input: GLFW's callbacks queue events, stamped with the time since the start.
struct Live {
  std::vector<InputEvent> queue;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
};

/// The window and its OpenGL 4.5 core context, current, with no swap interval (the renderer is
/// measured, not the display's refresh).
GLFWwindow* openWindow(int width, int height) {
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_SAMPLES, 0);
  glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_FALSE);
  GLFWwindow* window = glfwCreateWindow(width, height, "nprt view - H: keys", nullptr, nullptr);
  if (!window) throw Error("view: the display offers no OpenGL 4.5 core context: " + glfwMessage);
  glfwMakeContextCurrent(window);
  glfwSwapInterval(0);
  std::cout << "nprt view: " << glGetString(GL_RENDERER) << ", OpenGL " << glGetString(GL_VERSION) << "\n";
  return window;
}

/// The input: keys (lowercase letters, digits, space, Esc), the cursor and the two buttons, into
/// `live`'s queue.
void installInput(GLFWwindow* window, Live& live) {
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
}

/// What the keys toggle and cycle.
struct ViewState {
  shading::Style style;
  shading::Backend backend;
  std::size_t estimator; ///< into preprocess::estimatorNames()
  bool linesAvailable, lines;
  bool printFps = false, split = false, marker = true, titleKeys = false, screenshot = false, quit = false;
};

/// A key pressed this frame (its letter; 27 Esc) applied to the state, each change printed.
void applyKey(char k, ViewState& v, GLFWwindow* window) {
  switch (k) {
  case 27: v.quit = true; break;
  case 'e': v.printFps = !v.printFps; break;
  case 'h':
    std::cout << kHelp;
    v.titleKeys = !v.titleKeys;
    if (v.titleKeys) glfwSetWindowTitle(window, (std::string("nprt view - ") + kTitleKeys).c_str());
    break;
  case 'o':
    v.marker = !v.marker;
    std::cout << "light sphere: " << (v.marker ? "shown" : "hidden") << "\n";
    break;
  case 'p': v.screenshot = true; break;
  case 'c':
    v.split = !v.split;
    std::cout << "split: " << (v.split ? "on" : "off") << "\n";
    break;
  case 'b':
    v.backend = v.backend == shading::Backend::Cpu ? shading::Backend::Gl : shading::Backend::Cpu;
    std::cout << "backend: " << nameOf(v.backend) << "\n";
    break;
  case 'l':
    if (v.linesAvailable) v.lines = !v.lines;
    std::cout << "lines: " << (v.lines ? "on" : "off") << "\n";
    break;
  case 'r':
    v.style = nextStyle(v.style);
    std::cout << "style: " << shading::styleName(v.style) << "\n";
    break;
  case 't':
    v.estimator = nextEstimator(v.estimator);
    std::cout << "estimator: " << preprocess::estimatorNames()[v.estimator] << "\n";
    break;
  default: break;
  }
}

/// The scenes, made once per (style, estimator, lines) and kept: the preprocessing (curvature,
/// hatch coordinates, feature edges) is paid once, each frame only sets the camera and the lines.
/// The estimator counts only for the styles that estimate curvature. Scenes are made on another
/// thread, one at a time: the first while the window and its GL context open (some 150 ms on
/// llvmpipe under Xvfb), each later one, in a live session, while the window goes on drawing the
/// last. A cold pencil scene is some 300 ms of solves and CGAL's jet fitting as long, so a live
/// session also makes, as soon as the scene shown is made, the scenes that R and T would switch
/// to next (nextStyle, nextEstimator): a switch after a pause that long shows the new scene at once.
class SceneCache {
public:
  /// `background`: a scene not made yet is made on another thread while the frames go on showing
  /// the last one (a live session: a switch never stalls the window), and the next ones are made
  /// ahead; without it (a replay, whose frames are a function of its script), get() waits for it.
  SceneCache(const preprocess::Mesh& mesh, const shading::SceneOptions& options, const ViewState& first,
             bool background)
      : mesh_(mesh), options_(options), background_(background), pendingKey_(keyOf(first)) {
    pending_ = make(pendingKey_);
  }
  ~SceneCache() {
    if (pending_.valid()) pending_.wait();
  }
  SceneCache(const SceneCache&) = delete;
  SceneCache& operator=(const SceneCache&) = delete;

  /// v's scene; while it is being made in the background, the one shown last.
  shading::Scene& get(const ViewState& v) {
    const Key key = keyOf(v);
    const bool made = scenes_.count(key) > 0;
    if (!made && !pending_.valid()) pendingKey_ = key, pending_ = make(key);
    if (pending_.valid()) {
      if (!made && pendingKey_ == key) asked_ = true;
      // Waited for when the frame has nothing else to show (the first, or any in a replay).
      if ((!made && (!background_ || !shown_)) ||
          pending_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
        keep();
        return get(v);
      }
      if (!made) return ++meanwhile_, *shown_;
    }
    shown_ = scenes_[key].get();
    if (background_ && !pending_.valid()) // the switches R and T offer next, made ahead
      for (const Key& next : {keyOf(v, nextStyle(v.style), v.estimator), keyOf(v, v.style, nextEstimator(v.estimator))})
        if (!scenes_.count(next)) {
          pendingKey_ = next, pending_ = make(next), asked_ = false;
          break;
        }
    return *shown_;
  }

private:
  using Key = std::tuple<shading::Style, std::size_t, bool>;
  static Key keyOf(const ViewState& v) { return keyOf(v, v.style, v.estimator); }
  static Key keyOf(const ViewState& v, shading::Style style, std::size_t estimator) {
    return Key{style, shading::styleInfo(style).estimatesCurvature() ? estimator : 0, v.lines};
  }
  /// The pending scene, made: kept, and its time printed (with the frames that showed the last
  /// scene while it was asked for, or as made ahead).
  void keep() {
    auto [scene, seconds] = pending_.get();
    const shading::SceneOptions so = optionsFor(pendingKey_);
    std::cout << "scene: " << shading::styleName(so.style) << (so.lines.any() ? " with lines" : "") << ", estimator "
              << so.estimator << ", made in " << seconds * 1e3 << " ms, "
              << (asked_ ? std::to_string(meanwhile_) + " frames shown meanwhile" : std::string("ahead of a switch"))
              << "\n";
    scenes_[pendingKey_] = std::move(scene);
    if (asked_) meanwhile_ = 0; // else the frames go on counting for the scene asked for next
    asked_ = false;
  }
  shading::SceneOptions optionsFor(const Key& key) const {
    shading::SceneOptions so = options_;
    so.style = std::get<0>(key);
    so.estimator = std::string(preprocess::estimatorNames()[std::get<1>(key)]);
    if (so.estimator != options_.estimator)
      so.estimatorOptions.normals = preprocess::defaultNormalWeighting(so.estimator);
    so.lines = std::get<2>(key) ? options_.lines : preprocess::LineTypeSet{};
    return so;
  }
  std::future<std::pair<std::unique_ptr<shading::Scene>, double>> make(const Key& key) const {
    return std::async(std::launch::async, [this, so = optionsFor(key)] {
      const auto t0 = std::chrono::steady_clock::now();
      auto scene = std::make_unique<shading::Scene>(shading::makeScene(mesh_, so));
      return std::pair{std::move(scene), secondsSince(t0)};
    });
  }
  const preprocess::Mesh& mesh_;
  const shading::SceneOptions& options_;
  const bool background_;
  Key pendingKey_;
  std::future<std::pair<std::unique_ptr<shading::Scene>, double>> pending_;
  std::map<Key, std::unique_ptr<shading::Scene>> scenes_;
  shading::Scene* shown_ = nullptr;
  int meanwhile_ = 0; ///< frames that showed shown_ while the pending scene was asked for
  bool asked_ = true; ///< the pending scene was asked for (not only made ahead)
};

/// The light's sphere: a subdivided icosahedron of radius 0.04 (as the test sphere has it), placed
/// each frame 1.2 model radii out from the centre in the light's direction (the light itself is
/// 100 units away, off screen).
struct LightSphere {
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> indices;
  LightSphere() {
    const preprocess::Icosphere ico = preprocess::icosphere(2);
    for (const glm::dvec3& q : ico.positions) positions.emplace_back(glm::normalize(glm::dvec3(glm::vec3(q))) * 0.04);
    for (const auto& t : ico.triangles) indices.insert(indices.end(), t.begin(), t.end());
  }
  shading::Marker at(const glm::vec3& direction) const {
    shading::Marker m;
    for (const glm::vec3& p : positions) m.positions.push_back(p + 1.2F * direction);
    m.indices = indices;
    return m;
  }
};

/// The scene set for this frame's view: size (`panel` x `height`), light, camera, the lines seen
/// from it, the light's sphere. Returns its seconds (the lines' share of a frame).
double setUpView(shading::Scene& scene, const Controls& controls, const ViewState& v, const ViewerOptions& o,
                 const LightSphere& sphere, int panel, int height) {
  scene.width = panel, scene.height = height;
  scene.lightEye = shading::lightEyeFrom(controls.lightAzimuthDeg(), controls.lightElevationDeg());
  const auto t0 = std::chrono::steady_clock::now();
  shading::setCamera(scene, shading::poseCamera(controls.pose(), o.scene.camera,
                                                static_cast<float>(panel) / static_cast<float>(height)));
  if (o.embreeLines && !scene.linePoints.empty()) (void)reference::applyEmbreeLineVisibility(scene);
  scene.marker.reset();
  if (v.marker) scene.marker = sphere.at(glm::normalize(glm::inverse(glm::mat3(scene.camera.view)) * scene.lightEye));
  return secondsSince(t0);
}

/// A replay's frame (--out-dir): the window's image as frame-NNNN.png, and its line in poses.txt.
void writeReplayFrame(const std::filesystem::path& dir, std::size_t frame, const std::vector<raster::Rgba8>& shown,
                      int width, int height, const Controls& controls, const ViewState& v, std::ofstream& poses) {
  char name[64];
  std::snprintf(name, sizeof name, "frame-%04zu.png", frame);
  nprt::imageio::writeImage(dir / name, width, height, shown);
  poses << name << " " << poseText(controls.pose()) << " " << shading::styleName(v.style) << " " << nameOf(v.backend)
        << " " << width << "x" << height << " " << (v.lines ? "lines" : "nolines") << " "
        << fmtLight(controls.lightAzimuthDeg(), controls.lightElevationDeg()) << " "
        << preprocess::estimatorNames()[v.estimator] << (v.marker ? " light-sphere" : "") << "\n";
}

/// Renders and presents frames: the CPU backend's image drawn texel for texel, the GL backend's
/// FBO blitted, or the split view (CPU | GL | the compare module's overlay).
class FrameDrawer {
public:
  FrameDrawer(GLFWwindow* window, std::string meshName) : window_(window), meshName_(std::move(meshName)) {}

  /// Seconds spent rendering `scene` (already set for the view) and drawing it, `width` x
  /// `height` in all (each panel scene.width wide).
  double draw(shading::Scene& scene, const ViewState& v, int width, int height) {
    const auto t1 = std::chrono::steady_clock::now();
    if (v.split) {
      renderCpu(scene);
      renderGl(scene);
      const raster::Framebuffer glFrame = gl_.readBack();
      const double seconds = secondsSince(t1);
      presentSplit(glFrame, v, width, height);
      return seconds;
    }
    if (v.backend == shading::Backend::Cpu) {
      renderCpu(scene);
      const double seconds = secondsSince(t1);
      presenter_.draw(width, height, std::as_const(cpuFrame_).colours());
      return seconds;
    }
    renderGl(scene);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, gl_.framebuffer());
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glFinish();
    return secondsSince(t1);
  }

private:
  void renderCpu(const shading::Scene& scene) {
    if (cpuFrame_.width() != scene.width || cpuFrame_.height() != scene.height)
      cpuFrame_ = raster::Framebuffer(scene.width, scene.height, raster::DepthFormat::D24, true);
    shading::renderCpu(scene, cpuFrame_);
  }
  void renderGl(const shading::Scene& scene) {
    if (uploaded_ != &scene) gl_.upload(scene), uploaded_ = &scene;
    gl_.draw(scene);
  }
  /// CPU | GL | the compare module's overlay (reference/compare.hpp), the mismatches in the title.
  void presentSplit(const raster::Framebuffer& glFrame, const ViewState& v, int width, int height) {
    const reference::CompareMetrics m = reference::compareImages(cpuFrame_, glFrame);
    const std::vector<raster::Rgba8> overlay = reference::overlayImage(cpuFrame_, glFrame);
    const int panel = cpuFrame_.width();
    std::vector<raster::Rgba8> composite(static_cast<std::size_t>(width) * height, raster::Rgba8{0, 0, 0, 255});
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < panel; ++x) {
        const raster::Rgba8 a = cpuFrame_.colour(x, y), b = glFrame.colour(x, y);
        const std::size_t row = static_cast<std::size_t>(y) * width;
        composite[row + x] = {a[0], a[1], a[2], 255};
        if (panel + x < width) composite[row + panel + x] = {b[0], b[1], b[2], 255};
        if (2 * panel + x < width) composite[row + 2 * panel + x] = overlay[cpuFrame_.index(x, y)];
      }
    presenter_.draw(width, height, composite);
    char title[256];
    std::snprintf(title, sizeof title,
                  "nprt view - %s - %s - split CPU | GL | overlay - %llu mismatches, %.4f%% within 1",
                  meshName_.c_str(), std::string(shading::styleName(v.style)).c_str(),
                  static_cast<unsigned long long>(m.pixels - m.within1Pixels),
                  100.0 * static_cast<double>(m.within1Pixels) / static_cast<double>(m.pixels));
    glfwSetWindowTitle(window_, title);
  }

  GLFWwindow* window_;
  std::string meshName_;
  reference::GlRenderer gl_;
  const shading::Scene* uploaded_ = nullptr;
  Presenter presenter_;
  raster::Framebuffer cpuFrame_{1, 1, raster::DepthFormat::D24, true};
};

/// Frame rate and stage times over each second: printed (E), and in the title bar.
struct FpsMeter {
  double since = 0, frames = 0, linesMs = 0, renderMs = 0, presentMs = 0;
  void add(double wall, double lines, double render, double present, const ViewState& v, GLFWwindow* window,
           const std::string& meshName, int width, int height) {
    frames += 1, linesMs += lines * 1e3, renderMs += render * 1e3, presentMs += present * 1e3;
    if (wall - since < 1.0) return;
    const double fps = frames / (wall - since);
    if (v.printFps)
      std::printf("fps: %.1f, %.2f ms/frame (lines for the view %.2f ms, render %.2f ms, present %.2f ms), backend "
                  "%s, %dx%d\n",
                  fps, 1e3 / fps, linesMs / frames, renderMs / frames, presentMs / frames,
                  std::string(nameOf(v.backend)).c_str(), width, height);
    std::fflush(stdout);
    since = wall, frames = linesMs = renderMs = presentMs = 0;
    if (!v.split && !v.titleKeys) {
      char title[256];
      std::snprintf(title, sizeof title, "nprt view - %s - %s - %s - %.0f FPS - H: keys", meshName.c_str(),
                    std::string(shading::styleName(v.style)).c_str(), std::string(nameOf(v.backend)).c_str(), fps);
      glfwSetWindowTitle(window, title);
    }
  }
};

/// This frame's events, recorded (--record) and applied: the live queue's, or the replay
/// script's up to `now` (a replay without --frames ends at the end of its script).
void applyEvents(const ViewerOptions& o, Live& live, const std::vector<InputEvent>& script, std::size_t& scriptAt,
                 double now, std::ofstream& record, GLFWwindow* window, Controls& controls, ViewState& v) {
  std::vector<InputEvent> events;
  if (o.replay.empty()) {
    events.swap(live.queue);
  } else {
    live.queue.clear(); // a replay ignores the live input
    while (scriptAt < script.size() && script[scriptAt].time <= now) events.push_back(script[scriptAt++]);
    if (o.frames == 0 && scriptAt == script.size()) v.quit = true;
  }
  for (const InputEvent& e : events) {
    if (record.is_open()) record << formatEvent(e) << "\n";
    if (e.type == InputEvent::Type::Quit) v.quit = true;
    if (e.type == InputEvent::Type::Resize) glfwSetWindowSize(window, static_cast<int>(e.x), static_cast<int>(e.y));
    controls.apply(e);
  }
}

/// The options' checks that need no window, and the record file opened.
std::vector<InputEvent> checkedScript(const ViewerOptions& o, std::ofstream& record) {
  std::vector<InputEvent> script;
  if (!o.replay.empty()) script = readReplay(o.replay);
  if (o.frames > 0 && o.replay.empty()) throw Error("view: --frames needs --replay");
  if (!o.outDir.empty() && o.frames == 0) throw Error("view: --out-dir needs --replay and --frames");
  if (!o.record.empty()) {
    record.open(o.record);
    if (!record) throw FileError(o.record, 0, "cannot write the record file");
    record << "# nprt view --record: time in seconds, then the event (nprt view --replay reads it)\n";
  }
  return script;
}

/// What the frame just drawn writes besides the window, read back from it: the screenshot P asked
/// for, and a replay's numbered frame with its pose (--out-dir, the first --frames frames).
void writeFrameFiles(const ViewerOptions& o, const ViewState& v, const Controls& controls, std::size_t frame, int width,
                     int height, std::size_t& screenshots, std::ofstream& poses) {
  const std::vector<raster::Rgba8> shown = readWindow(width, height);
  if (v.screenshot) {
    const std::filesystem::path path = (o.outDir.empty() ? std::filesystem::path(".") : o.outDir) /
                                       ("nprt-view-" + std::to_string(++screenshots) + ".png");
    nprt::imageio::writeImage(path, width, height, shown);
    std::cout << "screenshot: " << path.string() << "\n";
  }
  if (poses.is_open() && frame < static_cast<std::size_t>(o.frames))
    writeReplayFrame(o.outDir, frame, shown, width, height, controls, v, poses);
}

} // namespace

int runViewer(const ViewerOptions& given) {
  const auto started = std::chrono::steady_clock::now(); // for the first frame's latency, printed
  // Everything that can be wrong with the input is found before a window opens.
  std::ofstream record;
  const std::vector<InputEvent> script = checkedScript(given, record);
  Stage stage("view: mesh");
  const preprocess::Mesh mesh = preprocess::readMeshCached(given.mesh);
  ViewerOptions o = given; // --view auto: the view chosen for the mesh, the start of the viewer
  shading::chooseView(mesh, o.scene);
  shading::checkSceneOptions(o.scene);
  const auto estimators = preprocess::estimatorNames();
  ViewState v{o.scene.style, o.backend, 0, o.scene.lines.any(), o.scene.lines.any()};
  for (std::size_t i = 0; i < estimators.size(); ++i)
    if (estimators[i] == o.scene.estimator) v.estimator = i;
  SceneCache scenes(mesh, o.scene, v, o.replay.empty());
  const std::string meshName = o.mesh.stem().string();

  stage.next("view: window and GL context");
  GlfwSession glfw;
  GLFWwindow* window = openWindow(o.scene.width, o.scene.height);
  struct WindowGuard {
    GLFWwindow* w;
    ~WindowGuard() { glfwDestroyWindow(w); }
  } windowGuard{window};
  Live live;
  installInput(window, live);

  // The start pose is `nprt render`'s camera for the same options.
  const float aspect0 = static_cast<float>(o.scene.width) / static_cast<float>(o.scene.height);
  Controls controls(o.scene.pose ? *o.scene.pose : shading::orbitPose(o.scene.camera, aspect0), o.scene.camera.up,
                    o.scene.lightAzimuthDeg, o.scene.lightElevationDeg);
  const LightSphere lightSphere;

  stage.next("view: GL programs");
  FrameDrawer drawer(window, meshName);
  stage.stop();
  std::size_t frame = 0, screenshots = 0, scriptAt = 0;
  FpsMeter fps;
  std::ofstream poses;
  if (!o.outDir.empty()) {
    std::filesystem::create_directories(o.outDir);
    poses.open(o.outDir / "poses.txt");
  }
  std::string lastPose = poseText(controls.pose());
  std::cout << "pose: " << lastPose << "\nstyle: " << shading::styleName(v.style) << "\nbackend: " << nameOf(v.backend)
            << "\n"
            << std::flush;
  double lastTime = 0;

  while (!v.quit && !glfwWindowShouldClose(window)) {
    // Time: the replay's fixed clock, or the wall clock.
    const double now = o.replay.empty() ? secondsSince(live.t0) : static_cast<double>(frame) * kReplayFrameSeconds;
    const double dt = frame == 0 ? 0.0 : now - lastTime;
    lastTime = now;
    // The keys held since the last frame move the eye over [last, now]; then this frame's events.
    controls.advance(dt);
    applyEvents(o, live, script, scriptAt, now, record, window, controls, v);
    v.screenshot = false;
    for (char k : controls.pressed()) applyKey(k, v, window);
    if (v.quit) break;
    // The pose, whenever it has changed and come to rest (no key or button held, no spin).
    if (!controls.moving() && !controls.spinning() && poseText(controls.pose()) != lastPose) {
      lastPose = poseText(controls.pose());
      std::cout << "pose: " << lastPose << "\n";
    }

    // The frame: the scene for this pose, size and light.
    int width = 0, height = 0;
    glfwGetFramebufferSize(window, &width, &height);
    width = std::max(width, 1), height = std::max(height, 1);
    shading::Scene& scene = scenes.get(v);
    const double tLines =
        setUpView(scene, controls, v, o, lightSphere, v.split ? std::max(1, width / 3) : width, height);
    const double tRender = drawer.draw(scene, v, width, height);

    const auto t2 = std::chrono::steady_clock::now();
    if (v.screenshot || poses.is_open()) writeFrameFiles(o, v, controls, frame, width, height, screenshots, poses);
    glfwSwapBuffers(window);
    glfwPollEvents();
    const double tPresent = secondsSince(t2);
    if (frame == 0) // what the issue of latency asks of the viewer: start to the first frame shown
      std::cout << "first frame: " << secondsSince(started) * 1e3 << " ms after the viewer started (render "
                << tRender * 1e3 << " ms, present " << tPresent * 1e3 << " ms)\n";

    ++frame;
    if (o.frames > 0 && frame >= static_cast<std::size_t>(o.frames)) v.quit = true;
    fps.add(secondsSince(live.t0), tLines, tRender, tPresent, v, window, meshName, width, height);
    std::cout << std::flush;
  }
  std::cout << "pose: " << poseText(controls.pose()) << "\n" << std::flush;
  return 0;
}

} // namespace nprt::viewer
