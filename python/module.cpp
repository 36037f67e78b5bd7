// nprt's Python module, `nprt._nprt` (wrapped by python/nprt/__init__.py): the command line's own
// functions over numpy arrays, so that a render from Python and from `nprt render` are the same
// bits. Scene options are parsed by the command line's parser (app/scene_args.cpp) from keyword
// arguments turned into `--name value`, so every option, its checks and its messages are the CLI's.
// The GIL is released while meshes are estimated and rendered; arrays are copied in and out while
// it is held.

#include "batch.hpp"
#include "cli_checks.hpp"
#include "commands.hpp"
#include "gl_plugin.hpp"
#include "legend.hpp"
#include "scene_args.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/names.hpp"
#include "nprt/core/parallel.hpp"
#include "nprt/core/suggest.hpp"
#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/mesh_cache.hpp"
#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/reference/embree_visibility.hpp"
#include "nprt/reference/line_visibility.hpp"
#include "nprt/shading/supersample.hpp"
#include "nprt/surfaces/surfaces.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

namespace py = pybind11;

namespace nprt::python {

namespace {

std::string shapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// V (n, 3) floats or integers and F (m, 3) integers, checked and copied (any dtype of those
/// kinds, any strides: converted), as a preprocess::Mesh built by the readers' rules.
preprocess::Mesh meshArg(const py::handle& vIn, const py::handle& fIn) {
  auto checked = [](const py::handle& in, const char* name, const char* kinds, const char* what) {
    py::array a = py::array::ensure(in);
    if (!a) throw py::value_error(std::string(name) + ": expected a numpy array of shape (n, 3) of " + what);
    if (a.ndim() != 2 || a.shape(1) != 3)
      throw py::value_error(std::string(name) + ": expected an array of shape (n, 3) of " + what + ", found shape " +
                            shapeText(a));
    if (std::string_view(kinds).find(a.dtype().kind()) == std::string_view::npos)
      throw py::value_error(std::string(name) + ": expected " + what + ", found dtype " +
                            py::str(a.dtype()).cast<std::string>());
    return a;
  };
  const auto v = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(
      checked(vIn, "V", "fiu", "vertex coordinates (float or integer)"));
  const auto f = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(
      checked(fIn, "F", "iu", "vertex indices (integers)"));
  return preprocess::meshFromArrays({v.data(), static_cast<std::size_t>(v.size())},
                                    {f.data(), static_cast<std::size_t>(f.size())});
}

/// ValueError "what: expected one of ..., found '...'; did you mean ...?" (the CLI's oneOf check).
void checkOneOf(const char* what, std::string value, std::vector<std::string> names) {
  if (const std::string error = app::oneOf(std::move(names))(value); !error.empty())
    throw py::value_error(std::string(what) + ": " + error);
}

/// A keyword naming a value of enum E (core/names.hpp), checked as the command line checks it.
template <class E> E namedArg(const char* what, const std::string& value) {
  checkOneOf(what, value, allNames<E>());
  return *fromName<E>(value);
}

/// A keyword's value as the command line would spell it: sequences as a comma list.
std::string optionValue(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) throw py::value_error("expected a number or a string, found a bool");
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::tuple>(value) || py::isinstance<py::list>(value)) {
    std::string s;
    for (const py::handle& item : value) s += (s.empty() ? "" : ",") + optionValue(item);
    return s;
  }
  return py::str(value).cast<std::string>();
}

/// Keyword arguments -> `--name value` (line_width -> --line-width), parsed by `cmd`, which the
/// caller has declared options on. A name `cmd` does not know is refused with the nearest one.
void parseKeywords(CLI::App& cmd, const py::dict& kwargs, std::vector<std::string> args = {}) {
  std::vector<std::string> known;
  for (const CLI::Option* o : cmd.get_options())
    for (const std::string& l : o->get_lnames())
      if (l != "mesh" && l != "help") {
        std::string k = l;
        std::replace(k.begin(), k.end(), '-', '_');
        known.push_back(k);
      }
  for (const auto& [key, value] : kwargs) {
    const std::string k = py::str(key).cast<std::string>();
    if (std::find(known.begin(), known.end(), k) == known.end())
      throw py::type_error("unknown keyword argument '" + k + "'" + didYouMean(k, known));
    std::string option = "--" + k;
    std::replace(option.begin(), option.end(), '_', '-');
    if (value.is_none()) continue;
    if (const CLI::Option* flag = cmd.get_option_no_throw(option); flag && flag->get_items_expected_max() == 0) {
      // A flag (lines' check): True sets it, False leaves it out.
      if (!py::isinstance<py::bool_>(value)) throw py::value_error(k + ": expected True or False");
      if (value.cast<bool>()) args.push_back(option);
      continue;
    }
    args.push_back(option);
    try {
      args.push_back(optionValue(value));
    } catch (const py::value_error& e) {
      throw py::value_error(k + ": " + e.what());
    }
  }
  std::reverse(args.begin(), args.end()); // CLI11 takes them last first
  try {
    cmd.parse(args);
  } catch (const CLI::ParseError& e) {
    throw py::value_error(e.what());
  }
}

/// The scene's options on `cmd`, --mesh aside (the arrays are the mesh).
void addSceneKeywords(CLI::App& cmd, app::SceneArgs& a) {
  app::addSceneOptions(&cmd, a);
  cmd.get_option("--mesh")->required(false);
}

/// A Scene from arrays and scene keywords, as app::loadScene makes one from a file.
/// `view="auto"` is chosen here, once, and `a` then names the view chosen.
app::LoadedScene sceneArg(preprocess::Mesh mesh, app::SceneArgs& a) {
  shading::SceneOptions so = app::sceneOptions(a);
  if (so.camera.autoView && !so.pose) {
    shading::chooseView(mesh, so);
    a.view = std::to_string(so.camera.azimuthDeg) + "," + std::to_string(so.camera.elevationDeg);
  }
  app::LoadedScene l;
  l.path = "<arrays>";
  l.triangles = mesh.triangles.size();
  l.scene = shading::makeScene(mesh, so);
  if (a.lineVisibility == app::LineVisibility::Embree) (void)reference::applyEmbreeLineVisibility(l.scene);
  return l;
}

template <class T> py::array_t<T> image(int w, int h, int channels) {
  if (channels == 1) return py::array_t<T>({h, w});
  return py::array_t<T>({h, w, channels});
}

/// One image of a scene, by either backend, with the curvature legend when asked for (the GIL
/// released by the caller).
struct Frame {
  raster::Framebuffer fb;
  std::vector<raster::Rgba8> colours;
};
Frame renderFrame(const shading::Scene& scene, shading::Backend backend, bool legend) {
  std::optional<raster::Framebuffer> fb;
  if (backend == shading::Backend::Gl) {
    app::GlBackend gl;
    fb.emplace(gl.render(scene));
  } else {
    fb.emplace(shading::renderCpu(scene));
  }
  shading::straightenAlpha(*fb, scene.samples, scene.background);
  Frame f{shading::resolveSupersample(std::move(*fb), scene.supersample), {}};
  f.colours =
      shading::styleInfo(scene.style).curvature() && legend ? app::withCurvatureLegend(f.fb, scene) : f.fb.colours();
  return f;
}

/// The frame as numpy arrays, rows top first as the PNG holds them (the framebuffer: bottom first).
py::dict frameArrays(const Frame& frame) {
  const raster::Framebuffer& fb = frame.fb;
  const int w = fb.width(), h = fb.height();
  auto colour = image<std::uint8_t>(w, h, 4);
  auto depth = image<float>(w, h, 1);
  auto primid = image<std::uint32_t>(w, h, 1);
  auto c = colour.mutable_unchecked<3>();
  auto d = depth.mutable_unchecked<2>();
  auto p = primid.mutable_unchecked<2>();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int row = h - 1 - y;
      const raster::Rgba8 rgba = frame.colours[fb.index(x, row)];
      for (int k = 0; k < 4; ++k) c(y, x, k) = rgba[k];
      d(y, x) = fb.depth(x, row);
      p(y, x) = fb.primitiveId(x, row);
    }
  py::dict out;
  out["colour"] = colour;
  out["depth"] = depth;
  out["primid"] = primid;
  return out;
}

py::dict render(const py::handle& v, const py::handle& f, const py::dict& kwargs, const std::string& backend,
                bool legend, int threads) {
  const auto renderer = namedArg<shading::Backend>("backend", backend);
  app::SceneArgs a;
  CLI::App cmd;
  addSceneKeywords(cmd, a);
  parseKeywords(cmd, kwargs);
  preprocess::Mesh mesh = meshArg(v, f);
  std::optional<Frame> frame;
  {
    py::gil_scoped_release free;
    std::optional<parallel::ThreadLimit> limit;
    if (threads > 0) limit.emplace(threads);
    frame.emplace(renderFrame(sceneArg(std::move(mesh), a).scene, renderer, legend));
  }
  return frameArrays(*frame);
}

/// nprt.Scene: a mesh made into a scene once, every preprocessing product kept (normals,
/// curvature, directions, hatch coordinates, the tonal art map, the line mesh, Embree's BVH);
/// each render only sets the size and the camera (shading::setCamera, the view-dependent lines
/// with it), as `nprt render --turntable` does, so it gives the bits of nprt.render with the same
/// options (tested). Renders of one Scene from several Python threads take turns.
class Scene {
public:
  Scene(const py::handle& v, const py::handle& f, const py::dict& kwargs) {
    CLI::App cmd;
    addSceneKeywords(cmd, args_);
    parseKeywords(cmd, kwargs);
    preprocess::Mesh mesh = meshArg(v, f);
    py::gil_scoped_release free;
    loaded_ = sceneArg(std::move(mesh), args_);
    if (args_.lineVisibility == app::LineVisibility::Embree)
      embree_ = std::make_unique<reference::EmbreeScene>(loaded_.scene.positions, loaded_.scene.indices);
  }

  py::dict render(const py::dict& view, const std::string& backend, bool legend, int threads) {
    const auto renderer = namedArg<shading::Backend>("backend", backend);
    const shading::SceneOptions so = optionsFor(view);
    std::optional<Frame> frame;
    {
      py::gil_scoped_release free;
      std::lock_guard<std::mutex> lock(mutex_);
      std::optional<parallel::ThreadLimit> limit;
      if (threads > 0) limit.emplace(threads);
      shading::Scene& s = loaded_.scene;
      s.width = so.width * s.supersample;
      s.height = so.height * s.supersample;
      shading::setCamera(s, cameraOf(so));
      if (embree_) (void)reference::applyEmbreeLineVisibility(s, *embree_);
      frame.emplace(renderFrame(s, renderer, legend));
    }
    return frameArrays(*frame);
  }

  py::dict camera(const py::dict& view) const {
    const shading::Camera c = cameraOf(optionsFor(view));
    auto matrix = [](const glm::mat4& m) {
      py::array_t<float> a({4, 4});
      auto r = a.mutable_unchecked<2>();
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r(i, j) = m[j][i]; // glm is column-major: rows as written on paper
      return a;
    };
    py::dict out;
    out["view"] = matrix(c.view);
    out["projection"] = matrix(c.projection);
    out["near"] = c.near;
    out["far"] = c.far;
    out["eye"] = py::make_tuple(c.eye.x, c.eye.y, c.eye.z);
    return out;
  }

private:
  /// The scene's options with the view, pose, width and height given (None: the scene's), parsed
  /// and checked as the command line's.
  shading::SceneOptions optionsFor(const py::dict& view) const {
    app::SceneArgs a = args_;
    CLI::App cmd;
    addSceneKeywords(cmd, a);
    parseKeywords(cmd, view);
    const shading::SceneOptions so = app::sceneOptions(a);
    shading::checkSceneOptions(so);
    return so;
  }
  static shading::Camera cameraOf(const shading::SceneOptions& so) {
    const float aspect = static_cast<float>(so.width) / static_cast<float>(so.height);
    return so.pose ? shading::poseCamera(*so.pose, so.camera, aspect) : shading::orbitCamera(so.camera, aspect);
  }
  app::SceneArgs args_;
  app::LoadedScene loaded_;
  std::unique_ptr<reference::EmbreeScene> embree_;
  std::mutex mutex_;
};

template <class T> py::array_t<T> vector1(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array_t<float> vectors3(const std::vector<glm::vec3>& v) {
  py::array_t<float> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  float* out = a.mutable_data();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) out[3 * i + k] = v[i][k];
  return a;
}

py::array_t<bool> flags(const std::vector<std::uint8_t>& v) {
  py::array_t<bool> a(static_cast<py::ssize_t>(v.size()));
  std::transform(v.begin(), v.end(), a.mutable_data(), [](std::uint8_t b) { return b != 0; });
  return a;
}

py::tuple meshArrays(const preprocess::Mesh& m) {
  py::array_t<std::int32_t> f({static_cast<py::ssize_t>(m.triangles.size()), py::ssize_t{3}});
  std::int32_t* out = f.mutable_data();
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) out[3 * t + k] = static_cast<std::int32_t>(m.triangles[t][k]);
  return py::make_tuple(vectors3(m.positions), f);
}

/// k1, k2, t1, t2 and normal per vertex as numpy arrays: an estimate's, or a surface's exact ones.
py::dict principalArrays(const std::vector<float>& k1, const std::vector<float>& k2, const std::vector<glm::vec3>& t1,
                         const std::vector<glm::vec3>& t2, const std::vector<glm::vec3>& normal) {
  py::dict out;
  out["k1"] = vector1(k1);
  out["k2"] = vector1(k2);
  out["t1"] = vectors3(t1);
  out["t2"] = vectors3(t2);
  out["normal"] = vectors3(normal);
  return out;
}

py::dict curvature(const py::handle& v, const py::handle& f, const py::dict& kwargs) {
  app::EstimatorArgs e;
  CLI::App cmd;
  app::addEstimatorOptions(&cmd, e, "");
  parseKeywords(cmd, kwargs);
  const preprocess::Mesh mesh = meshArg(v, f);
  preprocess::Curvature c;
  {
    py::gil_scoped_release free;
    c = preprocess::estimateCurvature(e.name, mesh.positions, mesh.triangles, app::estimatorOptions(e));
  }
  py::dict out = principalArrays(c.k1, c.k2, c.t1, c.t2, c.normal);
  out["valid"] = flags(c.valid);
  return out;
}

py::object jsonToPython(const nlohmann::ordered_json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

py::object compare(const py::handle& v, const py::handle& f, const py::dict& kwargs, const std::string& backends,
                   const std::string& out, int threads) {
  app::CompareOptions o;
  o.backends = namedArg<app::ComparePeer>("backends", backends);
  o.out = out;
  CLI::App cmd;
  addSceneKeywords(cmd, o.scene);
  parseKeywords(cmd, kwargs);
  preprocess::Mesh mesh = meshArg(v, f);
  nlohmann::ordered_json report;
  {
    py::gil_scoped_release free;
    std::optional<parallel::ThreadLimit> limit;
    if (threads > 0) limit.emplace(threads);
    app::LoadedScene l = sceneArg(std::move(mesh), o.scene);
    int status = 0;
    report =
        app::compareScene(o, l, threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency()), status);
  }
  return jsonToPython(report);
}

py::dict lines(const py::handle& v, const py::handle& f, const py::dict& kwargs, int threads) {
  app::LinesOptions o;
  CLI::App cmd;
  app::addLinesOptions(&cmd, o);
  cmd.get_option("--mesh")->required(false);
  cmd.get_option("--out")->required(false);
  parseKeywords(cmd, kwargs);
  app::SceneArgs args = app::linesSceneArgs(o);
  if (args.lines == "none") throw py::value_error("lines: expected at least one line type for a drawing of lines");
  preprocess::Mesh mesh = meshArg(v, f);
  nlohmann::ordered_json figures;
  reference::LineDrawing drawing;
  {
    py::gil_scoped_release free;
    std::optional<parallel::ThreadLimit> limit;
    if (threads > 0) limit.emplace(threads);
    app::LoadedScene l = sceneArg(std::move(mesh), args);
    figures =
        app::linesScene(o, l, threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency()), drawing);
  }
  py::dict out = jsonToPython(figures).cast<py::dict>();
  py::list paths;
  for (const reference::DrawnPath& p : drawing.paths) {
    py::array_t<float> pts({static_cast<py::ssize_t>(p.points.size()), py::ssize_t{2}});
    auto a = pts.mutable_unchecked<2>();
    for (std::size_t i = 0; i < p.points.size(); ++i) a(i, 0) = p.points[i].x, a(i, 1) = p.points[i].y;
    py::dict d;
    d["type"] = std::string(preprocess::lineTypeName(p.type));
    d["points"] = pts;
    d["closed"] = p.closed;
    d["qi"] = p.qi;
    paths.append(d);
  }
  out["path_list"] = paths;
  return out;
}

py::tuple testSurface(const std::string& name, int level, const std::string& sampling, std::uint64_t seed) {
  const auto& names = surfaces::testSurfaceNames();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw py::value_error("name: expected one of " +
                          [&] {
                            std::string l;
                            for (std::string_view n : names) l.append(l.empty() ? "" : ", ").append(n);
                            return l;
                          }() +
                          ", found '" + name + "'" +
                          didYouMean(name, std::vector<std::string>(names.begin(), names.end())));
  if (level < 0 || level > 5) throw py::value_error("level: expected 0 .. 5, found " + std::to_string(level));
  surfaces::TestSurface s;
  {
    py::gil_scoped_release free;
    s = surfaces::testSurface(name, level, surfaces::parseSampling(sampling), seed);
  }
  py::tuple vf = meshArrays(s.mesh);
  py::dict exact = principalArrays(s.k1, s.k2, s.t1, s.t2, s.normal);
  exact["umbilic"] = flags(s.umbilic);
  exact["boundary"] = flags(s.boundary);
  exact["curvature_scale"] = s.curvatureScale;
  return py::make_tuple(vf[0], vf[1], exact);
}

/// The nprt executable the jobs run: NPRT_EXECUTABLE, else the one built beside this module.
std::filesystem::path jobExecutable() {
  if (const char* e = std::getenv("NPRT_EXECUTABLE"); e && *e) return e;
  return NPRT_EXECUTABLE;
}

py::dict runJob(const std::string& id, const std::vector<std::string>& args, const std::string& manifestDir,
                const std::string& staging, int threads, double timeout) {
  app::BatchJob job;
  job.id = id;
  job.args = args;
  app::JobResult r;
  {
    py::gil_scoped_release free;
    r = app::runJob(job, manifestDir, staging, jobExecutable(), threads, timeout);
  }
  py::dict out;
  out["id"] = r.id;
  out["done"] = r.done;
  out["outputs"] = r.outputs;
  out["status_line"] = app::statusLine(r);
  return out;
}

py::dict readManifest(const std::string& path) {
  const app::Manifest m = app::readManifest(path);
  py::list jobs, errors;
  for (const app::BatchJob& j : m.jobs) {
    py::dict d;
    d["id"] = j.id;
    d["args"] = j.args;
    d["line"] = j.line;
    d["index"] = j.index;
    jobs.append(d);
  }
  for (const auto& [index, message] : m.errors) errors.append(py::make_tuple(index, message));
  py::dict out;
  out["jobs"] = jobs;
  out["errors"] = errors;
  out["entries"] = m.entries;
  return out;
}

} // namespace

} // namespace nprt::python

PYBIND11_MODULE(_nprt, m) {
  using namespace nprt::python;
  m.doc() = "nprt's C++ core; use the nprt package (python/nprt/__init__.py), which documents every function";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const nprt::Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.def("read_mesh", [](const std::string& path) {
    nprt::preprocess::Mesh mesh;
    {
      py::gil_scoped_release free;
      mesh = nprt::preprocess::readMeshCached(nprt::preprocess::resolveMesh(path));
    }
    return meshArrays(mesh);
  });
  m.def("resolve_mesh", [](const std::string& path) { return nprt::preprocess::resolveMesh(path).string(); });
  m.def("sidecar", [](const std::string& path) {
    const nprt::preprocess::MeshSidecar s = nprt::preprocess::readSidecar(nprt::preprocess::resolveMesh(path));
    py::dict d;
    if (!s.up.empty()) d["up"] = s.up;
    if (s.rotate) d["rotate"] = py::make_tuple((*s.rotate)[0], (*s.rotate)[1], (*s.rotate)[2]);
    if (s.view) d["view"] = py::make_tuple((*s.view)[0], (*s.view)[1]);
    return d;
  });
  m.def("mesh_info", [](const py::handle& v, const py::handle& f, const std::string& name) {
    return jsonToPython(nprt::app::meshInfoJson(meshArg(v, f), name));
  });
  m.def("render", &render);
  py::class_<Scene>(m, "Scene")
      .def(py::init<const py::handle&, const py::handle&, const py::dict&>())
      .def("render", &Scene::render)
      .def("camera", &Scene::camera);
  m.def("curvature", &curvature);
  m.def("compare", &compare);
  m.def("lines", &lines);
  m.def("test_surface", &testSurface);
  m.def("test_surface_names", [] {
    std::vector<std::string> names;
    for (std::string_view n : nprt::surfaces::testSurfaceNames()) names.emplace_back(n);
    return names;
  });
  m.def("run_job", &runJob);
  // status.jsonl's append, nprt batch's own (app/batch.hpp: whole lines under an flock, a torn tail
  // removed first).
  m.def("append_status", [](const std::string& file, const std::string& line) { nprt::app::appendStatus(file, line); });
  m.def("read_manifest", &readManifest);
  m.def("executable", [] { return jobExecutable().string(); });
}
