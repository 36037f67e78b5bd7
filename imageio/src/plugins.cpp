// Opening nprt's plugins, libnprt_oiio.so (oiio_plugin.hpp), libnprt_pdf.so (pdf_plugin.hpp) and
// libnprt_gl.so (gl_plugin.hpp):
// beside the object this code is linked into (the nprt executable in bin/, the Python module), in
// ../lib from there, or in the build tree's lib/; NPRT_PLUGIN_DIR, when set, is looked in first.

#include "nprt/imageio/plugins.hpp"
#include "nprt/imageio/oiio_plugin.hpp"
#include "nprt/imageio/pdf_plugin.hpp"

#include "nprt/core/error.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

namespace nprt::imageio {

namespace {
std::vector<std::filesystem::path> candidates() {
  std::vector<std::filesystem::path> dirs;
  if (const char* env = std::getenv("NPRT_PLUGIN_DIR"); env && *env) dirs.emplace_back(env);
  Dl_info self{};
  if (::dladdr(reinterpret_cast<void*>(&candidates), &self) && self.dli_fname) {
    const std::filesystem::path here = std::filesystem::path(self.dli_fname).parent_path();
    dirs.push_back(here);
    dirs.push_back(here.parent_path() / "lib");
    dirs.push_back(here.parent_path().parent_path() / "lib"); // python/nprt/_nprt.so in the build tree
  }
#ifdef NPRT_PLUGIN_DIR
  dirs.emplace_back(NPRT_PLUGIN_DIR);
#endif
  return dirs;
}
} // namespace

const void* openPlugin(const char* library, const char* entry, int abi, std::string& error) {
  for (const auto& dir : candidates()) {
    const std::filesystem::path lib = dir / library;
    std::error_code ec;
    if (!std::filesystem::exists(lib, ec)) continue;
    void* handle = ::dlopen(lib.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = ::dlerror();
      error = lib.string() + ": " + (why ? why : "cannot be opened");
      return nullptr;
    }
    auto get = reinterpret_cast<const void* (*)()>(::dlsym(handle, entry));
    const void* p = get ? get() : nullptr;
    if (!p || *static_cast<const int*>(p) != abi) { // every table starts with its abi
      error = lib.string() + ": not this build's plugin (rebuild nprt)";
      return nullptr;
    }
    return p; // never closed: a library's own threads and state live as long as the process
  }
  error = std::string(library) + " not found beside the program, in ../lib or in $NPRT_PLUGIN_DIR";
  return nullptr;
}

const OiioPlugin& oiioPlugin(const char* what) {
  static std::string error;
  static const OiioPlugin* plugin =
      static_cast<const OiioPlugin*>(openPlugin("libnprt_oiio.so", "nprt_oiio_plugin", kOiioPluginAbi, error));
  if (!plugin) throw Error(std::string(what).append(" needs OpenImageIO's plugin: ").append(error));
  return *plugin;
}

const PdfPlugin& pdfPlugin() {
  static std::string error;
  static const PdfPlugin* plugin =
      static_cast<const PdfPlugin*>(openPlugin("libnprt_pdf.so", "nprt_pdf_plugin", kPdfPluginAbi, error));
  if (!plugin) throw Error(std::string("writing a PDF needs cairo's plugin: ").append(error));
  return *plugin;
}

} // namespace nprt::imageio
