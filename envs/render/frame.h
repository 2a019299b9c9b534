// A rendered picture (8-bit RGB, rows top to bottom), the pixel statistics
// the tests use to tell a drawn scene from a blank one, and PNG output.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rv::envs::render {

struct Frame {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3

  void resize(int w, int h) {
    width = w, height = h;
    rgb.assign(static_cast<std::size_t>(w) * h * 3, 0);
  }
};

struct FrameStats {
  double mean = 0;            // mean of all channel values, 0-255
  double stddev = 0;          // standard deviation of the grey level
  int distinct_colours = 0;   // colours quantised to 4 bits per channel
  double dominant_share = 0;  // share of pixels with the most common quantised colour
};

FrameStats frame_stats(const Frame& frame);

// Throws std::runtime_error when the file cannot be written.
void write_png(const Frame& frame, const std::string& path);

}  // namespace rv::envs::render
