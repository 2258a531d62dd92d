#pragma once
// A small SVG writer for the figures cti produces: maps in world coordinates and x-y charts.
#include <string>
#include <vector>

#include "core/model/geometry.hpp"
#include "experiments/figures/palette.hpp"

namespace cti {

struct SvgStyle {
  SvgStyle(std::string stroke_ = "none", double stroke_width_ = 1.0, std::string fill_ = "none",
           double opacity_ = 1.0, std::string dash_ = "")
      : stroke(std::move(stroke_)), stroke_width(stroke_width_), fill(std::move(fill_)),
        opacity(opacity_), dash(std::move(dash_)) {}
  std::string stroke;
  double stroke_width;  // pixels
  std::string fill;
  double opacity;
  std::string dash;     // e.g. "4 3"
};

// A canvas that maps a world rectangle onto a pixel area (y up in the world, down in SVG).
class SvgCanvas {
 public:
  SvgCanvas(double width_px, double height_px, const Rect& world, double margin_px = 40.0);

  Vec2 to_px(const Vec2& world) const;
  double scale() const { return scale_; }

  void line(const Vec2& a, const Vec2& b, const SvgStyle& st);
  void polyline(const std::vector<Vec2>& pts, const SvgStyle& st);
  void circle(const Vec2& c, double radius_world, const SvgStyle& st);
  void dot(const Vec2& c, double radius_px, const SvgStyle& st);
  void star(const Vec2& c, double radius_px, const SvgStyle& st);
  void square(const Vec2& c, double half_side_px, const SvgStyle& st);
  void cross(const Vec2& c, double half_size_px, const SvgStyle& st);  // an x
  void rect(const Rect& r, const SvgStyle& st);
  void text(const Vec2& at_world, const std::string& s, double size_px = 12,
            const std::string& anchor = "start", const std::string& color = "#222");
  void text_px(const Vec2& at_px, const std::string& s, double size_px = 12,
               const std::string& anchor = "start", const std::string& color = "#222",
               double rotate_deg = 0.0);
  void raw(const std::string& element) { body_ += element + "\n"; }

  // Axes with ticks for a chart whose world rectangle is the data range.
  void axes(const std::string& x_label, const std::string& y_label, int ticks = 6);
  // A legend box at the top right (pixel coordinates).
  void legend(const std::vector<std::pair<std::string, SvgStyle>>& items);

  std::string str() const;

 private:
  double w_, h_, margin_, scale_x_, scale_y_, scale_;
  Rect world_;
  std::string body_;
};

// "Nice" tick positions covering [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target_count);

}  // namespace cti
