// Top-down pictures of the driving tasks, drawn with Cairo: the roads with
// their edges and centre lines, parked cars, moving cars, the ego car (red
// on a collision) and its sensor rays, in a heading-up view that follows the
// car, with a line of text (step, speed, steering).
#pragma once

#include <cairo.h>

#include "envs/driving/driving_env.h"
#include "envs/render/frame.h"

namespace rv::envs::render {

class DrivingRenderer {
 public:
  DrivingRenderer(int width, int height, double metres_across = 60.0);
  ~DrivingRenderer();
  DrivingRenderer(const DrivingRenderer&) = delete;
  DrivingRenderer& operator=(const DrivingRenderer&) = delete;

  void render(const driving::DrivingEnv& env, int step, Frame& out);

 private:
  void draw_roads(const driving::RoadMap& map);
  void draw_car(const driving::Box& box, double r, double g, double b);
  void draw_rays(const driving::DrivingEnv& env);
  void draw_text(const driving::DrivingEnv& env, int step);

  int width_, height_;
  double scale_;  // pixels per metre
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

}  // namespace rv::envs::render
