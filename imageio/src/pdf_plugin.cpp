// libnprt_pdf.so: the only code of nprt that links cairo (pdf_plugin.hpp).

#include "nprt/imageio/pdf_plugin.hpp"

#include <cairo-pdf.h>
#include <cairo.h>

namespace {
using nprt::imageio::PdfDrawing;

cairo_status_t appendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

bool render(const PdfDrawing& d, std::string& bytes, std::string& error) {
  cairo_surface_t* surface = cairo_pdf_surface_create_for_stream(appendToString, &bytes, d.width, d.height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  std::vector<unsigned char> argb = d.argb; // cairo's image surface takes writable memory
  cairo_surface_t* image = nullptr;
  if (!argb.empty()) {
    image = cairo_image_surface_create_for_data(argb.data(), CAIRO_FORMAT_ARGB32, d.width, d.height, d.stride);
    cairo_set_source_surface(cr, image, 0, 0);
    cairo_paint(cr);
  }
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const nprt::imageio::PdfItem& item : d.items) {
    for (const std::vector<float>& ring : item.rings) {
      for (std::size_t k = 0; k + 1 < ring.size(); k += 2)
        (k == 0 ? cairo_move_to : cairo_line_to)(cr, ring[k], ring[k + 1]);
      if (item.fill || item.closed) cairo_close_path(cr);
    }
    if (item.fill) {
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
      cairo_fill(cr);
      continue;
    }
    cairo_set_source_rgb(cr, item.grey, item.grey, item.grey);
    cairo_set_line_width(cr, item.width);
    cairo_set_dash(cr, item.dash, item.dash[0] > 0 ? 2 : 0, 0);
    cairo_stroke(cr);
  }
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  if (image) cairo_surface_destroy(image);
  if (status != CAIRO_STATUS_SUCCESS) {
    error = std::string("cairo: ") + cairo_status_to_string(status);
    return false;
  }
  return true;
}

const nprt::imageio::PdfPlugin kPlugin{nprt::imageio::kPdfPluginAbi, render};
} // namespace

extern "C" __attribute__((visibility("default"))) const nprt::imageio::PdfPlugin* nprt_pdf_plugin() { return &kPlugin; }
