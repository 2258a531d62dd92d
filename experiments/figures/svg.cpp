#include "experiments/figures/svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace cti {

namespace {
std::string attrs(const SvgStyle& st) {
  std::string s = fmt::format("stroke=\"{}\" stroke-width=\"{:.3g}\" fill=\"{}\"", st.stroke,
                              st.stroke_width, st.fill);
  if (st.opacity < 1.0) s += fmt::format(" opacity=\"{:.3g}\"", st.opacity);
  if (!st.dash.empty()) s += fmt::format(" stroke-dasharray=\"{}\"", st.dash);
  return s;
}
std::string escape(const std::string& in) {
  std::string out;
  for (char c : in) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}
}  // namespace

SvgCanvas::SvgCanvas(double width_px, double height_px, const Rect& world, double margin_px)
    : w_(width_px), h_(height_px), margin_(margin_px), world_(world) {
  scale_x_ = (w_ - 2 * margin_) / std::max(world.width(), 1e-300);
  scale_y_ = (h_ - 2 * margin_) / std::max(world.height(), 1e-300);
  scale_ = std::min(scale_x_, scale_y_);
}

Vec2 SvgCanvas::to_px(const Vec2& p) const {
  return {margin_ + (p.x() - world_.x_min) * scale_x_, h_ - margin_ - (p.y() - world_.y_min) * scale_y_};
}

void SvgCanvas::line(const Vec2& a, const Vec2& b, const SvgStyle& st) {
  const Vec2 pa = to_px(a), pb = to_px(b);
  body_ += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" {}/>\n", pa.x(),
                       pa.y(), pb.x(), pb.y(), attrs(st));
}

void SvgCanvas::polyline(const std::vector<Vec2>& pts, const SvgStyle& st) {
  if (pts.size() < 2) return;
  std::string d;
  d.reserve(pts.size() * 16);
  for (const Vec2& p : pts) {
    const Vec2 q = to_px(p);
    d += fmt::format("{:.2f},{:.2f} ", q.x(), q.y());
  }
  body_ += fmt::format("<polyline points=\"{}\" {} stroke-linejoin=\"round\"/>\n", d, attrs(st));
}

void SvgCanvas::circle(const Vec2& c, double r, const SvgStyle& st) {
  const Vec2 q = to_px(c);
  body_ += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\" {}/>\n", q.x(), q.y(),
                       std::max(r * scale_, 0.5), attrs(st));
}

void SvgCanvas::dot(const Vec2& c, double r_px, const SvgStyle& st) {
  const Vec2 q = to_px(c);
  body_ += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\" {}/>\n", q.x(), q.y(), r_px, attrs(st));
}

void SvgCanvas::star(const Vec2& c, double r_px, const SvgStyle& st) {
  const Vec2 q = to_px(c);
  std::string d;
  for (int i = 0; i < 10; ++i) {
    const double a = -M_PI / 2 + i * M_PI / 5;
    const double r = (i % 2 == 0) ? r_px : 0.45 * r_px;
    d += fmt::format("{:.2f},{:.2f} ", q.x() + r * std::cos(a), q.y() + r * std::sin(a));
  }
  body_ += fmt::format("<polygon points=\"{}\" {}/>\n", d, attrs(st));
}

void SvgCanvas::square(const Vec2& c, double h, const SvgStyle& st) {
  const Vec2 q = to_px(c);
  body_ += fmt::format("<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" {}/>\n", q.x() - h,
                       q.y() - h, 2 * h, 2 * h, attrs(st));
}

void SvgCanvas::cross(const Vec2& c, double h, const SvgStyle& st) {
  const Vec2 q = to_px(c);
  body_ += fmt::format("<path d=\"M{:.2f},{:.2f}L{:.2f},{:.2f}M{:.2f},{:.2f}L{:.2f},{:.2f}\" {}/>\n", q.x() - h,
                       q.y() - h, q.x() + h, q.y() + h, q.x() - h, q.y() + h, q.x() + h, q.y() - h, attrs(st));
}

void SvgCanvas::rect(const Rect& r, const SvgStyle& st) {
  const Vec2 a = to_px({r.x_min, r.y_max}), b = to_px({r.x_max, r.y_min});
  body_ += fmt::format("<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" {}/>\n", a.x(),
                       a.y(), b.x() - a.x(), b.y() - a.y(), attrs(st));
}

void SvgCanvas::text(const Vec2& at, const std::string& s, double size, const std::string& anchor,
                     const std::string& color) {
  text_px(to_px(at), s, size, anchor, color);
}

void SvgCanvas::text_px(const Vec2& q, const std::string& s, double size, const std::string& anchor,
                        const std::string& color, double rotate_deg) {
  const std::string rot =
      rotate_deg != 0.0 ? fmt::format(" transform=\"rotate({:.1f} {:.2f} {:.2f})\"", rotate_deg, q.x(), q.y()) : "";
  body_ += fmt::format(
      "<text x=\"{:.2f}\" y=\"{:.2f}\" font-family=\"sans-serif\" font-size=\"{:.3g}\" "
      "text-anchor=\"{}\" fill=\"{}\"{}>{}</text>\n",
      q.x(), q.y(), size, anchor, color, rot, escape(s));
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
  const double raw = (hi - lo) / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> t;
  for (double x = std::ceil(lo / step) * step; x <= hi + 1e-9 * step; x += step)
    t.push_back(std::abs(x) < 1e-12 * step ? 0.0 : x);
  return t;
}

void SvgCanvas::axes(const std::string& x_label, const std::string& y_label, int ticks) {
  const SvgStyle axis{"#444", 1.0};
  const SvgStyle grid{"#ddd", 0.6};
  for (double x : nice_ticks(world_.x_min, world_.x_max, ticks)) {
    line({x, world_.y_min}, {x, world_.y_max}, grid);
    const Vec2 q = to_px({x, world_.y_min});
    text_px({q.x(), q.y() + 14}, fmt::format("{:g}", x), 10, "middle");
  }
  for (double y : nice_ticks(world_.y_min, world_.y_max, ticks)) {
    line({world_.x_min, y}, {world_.x_max, y}, grid);
    const Vec2 q = to_px({world_.x_min, y});
    text_px({q.x() - 4, q.y() + 3}, fmt::format("{:.4g}", y), 10, "end");
  }
  rect(world_, axis);
  const Vec2 bl = to_px({world_.x_min, world_.y_min}), tr = to_px({world_.x_max, world_.y_max});
  text_px({0.5 * (bl.x() + tr.x()), h_ - 6}, x_label, 12, "middle");
  text_px({12, 0.5 * (bl.y() + tr.y())}, y_label, 12, "middle", "#222", -90);
}

void SvgCanvas::legend(const std::vector<std::pair<std::string, SvgStyle>>& items) {
  double y = margin_ + 8;
  const double x = w_ - margin_ - 170;
  body_ += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"165\" height=\"{:.1f}\" fill=\"white\" "
                       "opacity=\"0.85\" stroke=\"#999\"/>\n",
                       x - 6, y - 12, 16.0 * items.size() + 8);
  for (const auto& [label, st] : items) {
    SvgStyle s = st;
    if (s.stroke == "none") s.stroke = s.fill;
    body_ += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" {}/>\n", x, y - 4,
                         x + 22, y - 4, attrs(s));
    text_px({x + 28, y}, label, 11);
    y += 16;
  }
}

std::string SvgCanvas::str() const {
  return fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" viewBox=\"0 0 {:.0f} "
      "{:.0f}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n{}</svg>\n",
      w_, h_, w_, h_, body_);
}

}  // namespace cti
