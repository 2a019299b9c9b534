#include "envs/render/frame.h"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rv::envs::render {

FrameStats frame_stats(const Frame& f) {
  FrameStats s;
  std::size_t pixels = static_cast<std::size_t>(f.width) * f.height;
  if (pixels == 0) return s;
  std::vector<uint32_t> histogram(4096, 0);
  double sum = 0, grey_sum = 0, grey_sq = 0;
  for (std::size_t p = 0; p < pixels; ++p) {
    const uint8_t* c = &f.rgb[3 * p];
    sum += c[0] + c[1] + c[2];
    double grey = (c[0] + c[1] + c[2]) / 3.0;
    grey_sum += grey;
    grey_sq += grey * grey;
    ++histogram[(c[0] >> 4) << 8 | (c[1] >> 4) << 4 | (c[2] >> 4)];
  }
  double n = static_cast<double>(pixels);
  s.mean = sum / (3 * n);
  s.stddev = std::sqrt(std::max(0.0, grey_sq / n - (grey_sum / n) * (grey_sum / n)));
  s.distinct_colours = static_cast<int>(std::count_if(histogram.begin(), histogram.end(), [](uint32_t h) { return h > 0; }));
  s.dominant_share = *std::max_element(histogram.begin(), histogram.end()) / n;
  return s;
}

void write_png(const Frame& f, const std::string& path) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, f.width, f.height);
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < f.height; ++y) {
    auto* row = reinterpret_cast<uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < f.width; ++x) {
      const uint8_t* c = &f.rgb[3 * (static_cast<std::size_t>(y) * f.width + x)];
      row[x] = (uint32_t{c[0]} << 16) | (uint32_t{c[1]} << 8) | c[2];
    }
  }
  cairo_surface_mark_dirty(surface);
  cairo_status_t status = cairo_surface_write_to_png(surface, path.c_str());
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(fmt::format("{}: cannot write the PNG file ({})", path, cairo_status_to_string(status)));
  }
}

}  // namespace rv::envs::render
