#pragma once
// cairo, as a plugin opened on demand (as OpenImageIO is: oiio_plugin.hpp). cairo brings about
// fifteen libraries (X11, xcb, fontconfig, freetype, pixman, ...) into every process that links
// it, for `nprt lines`' PDF alone; libnprt_pdf.so (pdf_plugin.cpp) links it, and nprt opens it the
// first time a command writes a PDF. `nprt lines` describes the drawing here (lines.cpp); the
// plugin replays the description with cairo, in order.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace nprt::imageio {

/// One thing drawn: a filled set of rings (black, nonzero winding) or a stroked polyline.
struct PdfItem {
  bool fill = false;
  std::vector<std::vector<float>> rings; ///< x0, y0, x1, y1, ... per ring (a stroke: one)
  bool closed = false;                   ///< a stroke's path is closed
  double grey = 0, width = 1;            ///< a stroke's colour (0 black) and width
  double dash[2] = {0, 0};               ///< a stroke's dash and gap; 0: solid
};

/// A page of `width` x `height` points on white, the `argb` image underneath when not empty
/// (premultiplied ARGB32, top row first, `stride` bytes a row), then the items.
struct PdfDrawing {
  int width = 0, height = 0, stride = 0;
  std::vector<unsigned char> argb;
  std::vector<PdfItem> items;
};

struct PdfPlugin {
  int abi; // kPdfPluginAbi
  bool (*render)(const PdfDrawing& drawing, std::string& out, std::string& error);
};

inline constexpr int kPdfPluginAbi = 1;

/// The plugin, opened once per process; throws nprt::Error naming it and the reason when it
/// cannot be opened.
const PdfPlugin& pdfPlugin();

} // namespace nprt::imageio
