#include "envs/driving/driving_renderer.h"

#include "envs/render/scene_renderer.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace rv::envs::render {

using driving::Box;
using driving::RoadPiece;
using driving::Vec2;

DrivingRenderer::DrivingRenderer(int width, int height, double metres_across)
    : width_(width), height_(height), scale_(width / metres_across),
      surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height)),
      cr_(cairo_create(surface_)) {}

DrivingRenderer::~DrivingRenderer() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

namespace {

void trace_piece(cairo_t* cr, const RoadPiece& p) {
  cairo_new_sub_path(cr);
  if (p.kind == RoadPiece::Kind::Line) {
    cairo_move_to(cr, p.start.x, p.start.y);
    cairo_line_to(cr, p.end.x, p.end.y);
  } else if (p.sweep > 0) {
    cairo_arc(cr, p.centre.x, p.centre.y, p.radius, p.angle0, p.angle0 + p.sweep);
  } else {
    cairo_arc_negative(cr, p.centre.x, p.centre.y, p.radius, p.angle0, p.angle0 + p.sweep);
  }
}

}  // namespace

void DrivingRenderer::draw_roads(const driving::RoadMap& map) {
  double w = 2 * map.half_width();
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_BUTT);
  for (double width : {w + 0.5, w}) {  // white edge lines, then the asphalt over them
    cairo_new_path(cr_);
    for (const RoadPiece& p : map.pieces()) trace_piece(cr_, p);
    cairo_set_line_width(cr_, width);
    if (width > w) cairo_set_source_rgb(cr_, 0.92, 0.92, 0.92);
    else cairo_set_source_rgb(cr_, 0.33, 0.33, 0.35);
    cairo_stroke(cr_);
  }
  cairo_new_path(cr_);
  for (const RoadPiece& p : map.pieces()) trace_piece(cr_, p);
  double dash[] = {2.0, 3.0};
  cairo_set_dash(cr_, dash, 2, 0);
  cairo_set_line_width(cr_, 0.15);
  cairo_set_source_rgb(cr_, 0.95, 0.8, 0.2);
  cairo_stroke(cr_);
  cairo_set_dash(cr_, nullptr, 0, 0);
}

void DrivingRenderer::draw_car(const Box& b, double r, double g, double bl) {
  Vec2 a = b.axis * b.half_length, s = b.side() * b.half_width;
  Vec2 corners[4] = {b.centre + a + s, b.centre - a + s, b.centre - a - s, b.centre + a - s};
  cairo_new_path(cr_);
  cairo_move_to(cr_, corners[0].x, corners[0].y);
  for (int i = 1; i < 4; ++i) cairo_line_to(cr_, corners[i].x, corners[i].y);
  cairo_close_path(cr_);
  cairo_set_source_rgb(cr_, r, g, bl);
  cairo_fill_preserve(cr_);
  cairo_set_line_width(cr_, 0.12);
  cairo_set_source_rgb(cr_, 0.1, 0.1, 0.1);
  cairo_stroke(cr_);
  Vec2 windscreen = b.centre + a * 0.45;  // a dark band marks the front
  cairo_move_to(cr_, (windscreen + s * 0.8).x, (windscreen + s * 0.8).y);
  cairo_line_to(cr_, (windscreen - s * 0.8).x, (windscreen - s * 0.8).y);
  cairo_set_line_width(cr_, 0.5);
  cairo_stroke(cr_);
}

void DrivingRenderer::draw_rays(const driving::DrivingEnv& env) {
  Box ego = env.ego_box();
  Vec2 origin = ego.centre + ego.axis * ego.half_length;
  cairo_set_line_width(cr_, 0.08);
  for (int k = 0; k < driving::kRays; ++k) {
    double range = env.rays()[k];
    Vec2 end = origin + driving::direction(env.heading() + (-80.0 + 20.0 * k) * std::numbers::pi / 180) * range;
    bool hit = range < driving::kRayRange;
    cairo_set_source_rgba(cr_, 1.0, hit ? 0.3 : 0.9, 0.2, hit ? 0.9 : 0.35);
    cairo_move_to(cr_, origin.x, origin.y);
    cairo_line_to(cr_, end.x, end.y);
    cairo_stroke(cr_);
  }
}

void DrivingRenderer::draw_text(const driving::DrivingEnv& env, int step) {
  std::string text = fmt::format("step {:4}  {:5.2f} m/s  steer {:+.2f}  {}", step, env.speed(),
                                 env.steer(), env.collided() ? "COLLISION" : "");
  cairo_identity_matrix(cr_);
  cairo_set_source_rgba(cr_, 0, 0, 0, 0.55);
  cairo_rectangle(cr_, 0, 0, width_, 16);
  cairo_fill(cr_);
  cairo_select_font_face(cr_, "monospace", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, 11);
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_move_to(cr_, 4, 12);
  cairo_show_text(cr_, text.c_str());
}

void DrivingRenderer::render(const driving::DrivingEnv& env, int step, Frame& out) {
  cairo_identity_matrix(cr_);
  cairo_set_source_rgb(cr_, 0.32, 0.47, 0.28);  // grass
  cairo_paint(cr_);
  Box ego = env.ego_box();
  // heading up: the car sits low in the picture and looks ahead
  cairo_translate(cr_, width_ / 2.0, height_ * 0.68);
  cairo_scale(cr_, scale_, -scale_);
  cairo_rotate(cr_, std::numbers::pi / 2 - env.heading());
  cairo_translate(cr_, -ego.centre.x, -ego.centre.y);
  draw_roads(env.map());
  for (const Box& b : env.traffic().parked()) draw_car(b, 0.45, 0.55, 0.7);
  for (const driving::MovingCar& c : env.traffic().moving()) draw_car(c.box, 0.95, 0.6, 0.15);
  draw_rays(env);
  bool crashed = env.collided();
  draw_car(ego, crashed ? 0.9 : 0.95, crashed ? 0.1 : 0.95, crashed ? 0.1 : 0.95);
  draw_text(env, step);
  cairo_surface_flush(surface_);
  const unsigned char* data = cairo_image_surface_get_data(surface_);
  int stride = cairo_image_surface_get_stride(surface_);
  out.resize(width_, height_);
  for (int y = 0; y < height_; ++y) {
    const auto* row = reinterpret_cast<const uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < width_; ++x) {
      uint8_t* c = &out.rgb[3 * (static_cast<std::size_t>(y) * width_ + x)];
      c[0] = static_cast<uint8_t>(row[x] >> 16), c[1] = static_cast<uint8_t>(row[x] >> 8), c[2] = static_cast<uint8_t>(row[x]);
    }
  }
}

}  // namespace rv::envs::render

// The driving task folder's renderer, reached through the registry's list
// (render.kind = "driving" in its task.toml, and its variants').
namespace rv::envs {

namespace {

class DrivingScene final : public render::SceneRenderer {
 public:
  DrivingScene(int w, int h) : renderer_(w, h) {}
  void draw(const Env& env, int step, render::Frame& out) override {
    renderer_.render(static_cast<const driving::DrivingEnv&>(env), step, out);
  }

 private:
  render::DrivingRenderer renderer_;
};

}  // namespace

RendererCode driving_renderer_code() {
  return {"driving", [](const Env&, int width, int height) -> std::unique_ptr<render::SceneRenderer> {
            return std::make_unique<DrivingScene>(width, height);
          }};
}

}  // namespace rv::envs
