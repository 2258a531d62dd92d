#include "fuzz/scenario_generator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

namespace cti::fuzz {

namespace {

constexpr double kPi = 3.14159265358979323846;

// splitmix64: a stream of 64-bit values from one seed, the same everywhere.
std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t index) : state_(mix(mix(seed) ^ (index * 0xd1b54a32d192ed03ULL))) {}
  std::uint64_t next() { return mix(state_ += 0x9e3779b97f4a7c15ULL); }
  double u() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double a, double b) { return a + (b - a) * u(); }
  double log_uniform(double a, double b) { return a * std::pow(b / a, u()); }
  int integer(int lo, int hi) { return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1)); }
  bool chance(double p) { return u() < p; }
  template <class T>
  const T& pick(const std::vector<T>& v) { return v[next() % v.size()]; }
  double sign() { return chance(0.5) ? 1.0 : -1.0; }

 private:
  std::uint64_t state_;
};

struct P {
  double x = 0.0, y = 0.0;
};
P operator+(P a, P b) { return {a.x + b.x, a.y + b.y}; }
P operator-(P a, P b) { return {a.x - b.x, a.y - b.y}; }
P operator*(double k, P a) { return {k * a.x, k * a.y}; }
double dist(P a, P b) { return std::hypot(a.x - b.x, a.y - b.y); }
P unit(double angle) { return {std::cos(angle), std::sin(angle)}; }
P lerp(P a, P b, double t) { return {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t}; }

struct ThreatG {
  P pos;
  double strength = 1.0;
  bool write_strength = false;
  double lethal = 0.0;
  int popup = 0;  // 0 known, 1 sensor, 2 scheduled
  double time = 0.0;
};

struct VehicleG {
  std::string id;
  P start, target;
  double heading = 0.0;  // rad
  bool heading_deg = false;
  double v_min = 1.0, v_max = 1.2;
  double psi = 1.0;  // rad/s
  bool psi_deg = false;
  double sensor = 0.0;
  double capture = 0.0;
};

// Overrides written as given (extreme values): key -> text.
struct Raw {
  std::vector<std::pair<std::string, std::string>> field, weights, planner, simulation;
  std::vector<std::pair<std::string, std::string>> vehicle, threat;  // applied to every entry
};

struct Spec {
  std::string family;
  std::vector<std::string> notes;  // what the family did, for the description
  double x0 = 0.0, y0 = 0.0, x1 = 100.0, y1 = 100.0;
  std::vector<ThreatG> threats;
  std::vector<VehicleG> vehicles;
  double w_L = 1.0, w_T = 1.0, w_F = 0.0;
  std::optional<double> v_ref;
  int k = 4, m = 3;
  std::string exposure = "three_point";
  bool extension = true, lethal_crossing = false, boundary_edges = true;
  double clearance_margin = 0.0;
  std::optional<double> tail_tol, distance_floor;
  double rate = 10.0, time_limit = 0.0, noise = 0.0;
  unsigned sim_seed = 1;
  std::string latency = "none";
  double latency_s = 0.0;
  std::string tot_method;  // decoupled.tot_method, "" = default
  Raw raw;
  double time_budget_s = 0.0;
  bool bound_simulation = true;
  P grid_origin, grid_step;  // the last lattice add_grid laid (cell centres are origin + (i + 1/2) step)

  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
  P centre() const { return {0.5 * (x0 + x1), 0.5 * (y0 + y1)}; }
  P at(double fx, double fy) const { return {x0 + fx * width(), y0 + fy * height()}; }
  int known() const {
    int n = 0;
    for (const ThreatG& t : threats) n += t.popup == 0;
    return n;
  }
  // Mean spacing of the known threats (a fifth of the field without any).
  double spacing() const {
    const int n = known();
    return n > 0 ? std::sqrt(width() * height() / n) : 0.2 * std::min(width(), height());
  }
  void note(std::string n) { notes.push_back(std::move(n)); }
};

// ---- building blocks ------------------------------------------------------------------

void make_field(Rng& g, Spec& s, double W, double H, P origin = {}) {
  s.x0 = origin.x, s.y0 = origin.y, s.x1 = origin.x + W, s.y1 = origin.y + H;
  (void)g;
}

void random_threats(Rng& g, Spec& s, int n, double margin = 0.1) {
  for (int i = 0; i < n; ++i) {
    ThreatG t;
    t.pos = s.at(g.uniform(margin, 1 - margin), g.uniform(margin, 1 - margin));
    s.threats.push_back(t);
  }
}

// Lethal radii of the threats that have none yet: a share of the spacing.
void lethal_radii(Rng& g, Spec& s, double lo, double hi) {
  const double a = s.spacing();
  const double share = g.uniform(lo, hi);
  const bool varied = g.chance(0.3);
  for (ThreatG& t : s.threats)
    if (t.lethal == 0.0) t.lethal = a * (varied ? g.uniform(lo, hi) : share);
  if (g.chance(0.15)) {
    for (ThreatG& t : s.threats) t.strength = g.log_uniform(0.1, 10.0), t.write_strength = true;
  }
}

std::string vehicle_id(int style, int i) {
  switch (style) {
    case 0: return std::string(1, static_cast<char>('A' + i));
    case 1: return fmt::format("uav-{}", i + 1);
    case 2: return fmt::format("{}", 10 + 3 * i);  // numeric ids that are not indices
    default: return fmt::format("V{}", i);
  }
}

// Vehicles from the west edge to the east edge (or anywhere, or converging on one target).
void crossing_vehicles(Rng& g, Spec& s, int n) {
  const int style = g.integer(0, 3);
  const int layout = g.integer(0, 9);
  for (int i = 0; i < n; ++i) {
    VehicleG v;
    v.id = vehicle_id(style, i);
    if (layout < 6) {
      v.start = s.at(0.03, (i + 0.5 + g.uniform(-0.3, 0.3)) / n);
      v.target = s.at(0.97, g.uniform(0.05, 0.95));
    } else if (layout < 8) {
      v.start = s.at(g.uniform(0.02, 0.98), g.uniform(0.02, 0.98));
      v.target = s.at(g.uniform(0.02, 0.98), g.uniform(0.02, 0.98));
    } else {
      // Converging on nearly one point from around the field.
      const P c = s.at(g.uniform(0.4, 0.6), g.uniform(0.4, 0.6));
      const P d = unit(2 * kPi * i / n + g.uniform(-0.2, 0.2));
      v.start = c + 0.45 * std::min(s.width(), s.height()) * d;
      v.target = c + (s.spacing() * 1e-3 * g.u()) * unit(g.uniform(0, 2 * kPi));
    }
    const double toward = std::atan2(v.target.y - v.start.y, v.target.x - v.start.x);
    v.heading = g.chance(0.6) ? toward + g.uniform(-0.5, 0.5) : g.uniform(-kPi, kPi);
    v.heading_deg = g.chance(0.5);
    v.psi_deg = g.chance(0.5);
    s.vehicles.push_back(v);
  }
}

// Speeds from the field size (a crossing takes 40-200 s at the slowest), v_max / v_min =
// `ratio`, turn radius at v_max = `rr` times the threat spacing.
void kinematics(Rng& g, Spec& s, double ratio, double rr) {
  const double T = g.uniform(40.0, 200.0);
  const double v = std::max(s.width(), s.height()) / T;
  const double spread = g.chance(0.5) ? 0.0 : 0.15;
  for (VehicleG& x : s.vehicles) {
    x.v_min = v * (1.0 + spread * g.uniform(-1, 1));
    x.v_max = x.v_min * ratio;
    x.psi = x.v_max / (rr * s.spacing());
  }
  s.note(fmt::format("v_max/v_min {:.15g}, R/spacing {:.3g}", ratio, rr));
}

double default_rr(Rng& g) { return g.log_uniform(0.02, 1.0); }
double default_ratio(Rng& g) { return g.pick(std::vector<double>{1.1, 1.3, 1.5, 2.0}); }

// Starts and targets inside the field, outside every lethal radius, the target outside the
// start's capture radius (1.5 times it: a vehicle that starts inside it has arrived).
void make_valid(Spec& s) {
  const double diagonal = std::hypot(s.width(), s.height());
  for (VehicleG& v : s.vehicles) {
    for (P* p : {&v.start, &v.target}) {
      p->x = std::clamp(p->x, s.x0, s.x1);
      p->y = std::clamp(p->y, s.y0, s.y1);
    }
    const double capture = v.capture > 0.0 ? v.capture : 0.01 * diagonal;
    if (!(dist(v.start, v.target) > 1.5 * capture)) {
      // The far corner of the field from the start, a third of the way there.
      const P corner = {v.start.x - s.x0 < s.x1 - v.start.x ? s.x1 : s.x0, v.start.y - s.y0 < s.y1 - v.start.y ? s.y1 : s.y0};
      v.target = lerp(v.start, corner, 0.34);
    }
    for (P* p : {&v.start, &v.target})
      for (ThreatG& t : s.threats) {
        const double d = dist(*p, t.pos);
        if (t.lethal >= d) t.lethal = d * 0.999;
      }
  }
}

// Options every family varies.
void common_options(Rng& g, Spec& s) {
  s.k = g.chance(0.1) ? 1 : g.integer(2, 8);
  s.m = g.integer(1, 4);
  if (g.chance(0.2)) s.exposure = "gauss_legendre";
  s.boundary_edges = g.chance(0.7);
  s.extension = g.chance(0.85);
  s.lethal_crossing = g.chance(0.1);
  if (g.chance(0.2)) s.w_F = g.log_uniform(0.01, 1.0);
  if (g.chance(0.3)) {
    const double r = g.u();
    s.tail_tol = r < 0.3 ? 0.0 : r < 0.6 ? 1e-3 : r < 0.9 ? 0.1 : 0.5;
  }
  if (g.chance(0.1)) s.tot_method = g.chance(0.6) ? "nlopt" : "exact";
}

// Exposure dominating (w_T from the spacing, as the random generator picks it) or not.
void weights(Rng& g, Spec& s) {
  s.w_L = g.chance(0.9) ? 1.0 : 0.0;
  const double a = s.spacing();
  s.w_T = std::pow(a, 4) / 32.0 * g.log_uniform(0.1, 10.0);
  // Weights stay within cti's limit (1e12, core/model/input_limits.hpp): in the largest fields
  // w_L shrinks instead (as magicc_full_scale.yaml's does), the balance of the two kept.
  if (s.w_T > 1e11) {
    s.w_L *= 1e11 / s.w_T;
    s.w_T = 1e11;
  }
  if (s.w_L == 0.0 && s.w_T == 0.0) s.w_L = 1.0;
  if (g.chance(0.1)) {
    double vmid = 0.0;
    for (const VehicleG& v : s.vehicles) vmid += 0.5 * (v.v_min + v.v_max) / s.vehicles.size();
    s.v_ref = vmid * g.uniform(0.5, 2.0);
  }
}

// A control rate that keeps a tick's turn under 0.05 rad, a tick's travel under a tenth of the
// capture radius (coarser, the tracking error can exceed the capture radius and the vehicle
// fly past its target) and the mission at a few hundred ticks at least.
void simulation(Rng& g, Spec& s) {
  double T = 0.0, rate = 0.0;
  const double default_capture = 0.01 * std::hypot(s.width(), s.height());
  for (const VehicleG& v : s.vehicles) {
    T = std::max(T, (1.5 * dist(v.start, v.target) + kPi * v.v_max / v.psi) / v.v_min);
    rate = std::max({rate, 20.0 * v.psi, 10.0 * v.v_max / (v.capture > 0.0 ? v.capture : default_capture)});
  }
  rate = std::max(rate, 300.0 / T);
  s.rate = std::stod(fmt::format("{:.6g}", rate));
  s.sim_seed = static_cast<unsigned>(g.integer(0, 1000));
  if (g.chance(0.1)) s.noise = 1e-3 * s.spacing();
}

// ---- features ------------------------------------------------------------------------

double jitter_choice(Rng& g) { return g.pick(std::vector<double>{0.0, 0.0, 1e-15, 1e-12, 1e-12, 1e-9, 1e-6}); }

// n threats on one line through the field: axis-parallel or diagonal (exactly collinear in
// doubles), or at any angle (collinear up to rounding), plus a jitter across the line.
void add_line(Rng& g, Spec& s, int n) {
  const int kind = g.integer(0, 3);
  const double jitter = n == 20 ? 1e-12 : jitter_choice(g);
  const P c = s.at(g.uniform(0.35, 0.65), g.uniform(0.35, 0.65));
  const double angle = kind == 0 ? 0.0 : kind == 1 ? kPi / 2 : kind == 2 ? kPi / 4 : g.uniform(0, kPi);
  const P d = kind == 2 ? P{1, 1} : unit(angle);
  const double len = 0.8 * std::min(s.width(), s.height());
  const double step = len / std::max(1, n - 1) / (kind == 2 ? std::sqrt(2.0) : 1.0);
  const bool even = g.chance(0.7);
  for (int i = 0; i < n; ++i) {
    ThreatG t;
    const double f = even ? i - 0.5 * (n - 1) : g.uniform(-0.5, 0.5) * (n - 1);
    t.pos = c + (f * step) * d;
    if (kind == 0) t.pos.y = c.y;
    if (kind == 1) t.pos.x = c.x;
    if (jitter > 0.0) t.pos = t.pos + (jitter * s.width() * g.sign()) * unit(angle + kPi / 2);
    s.threats.push_back(t);
  }
  s.note(fmt::format("{} threats on a line at {:.4g} rad, {}, jitter {:g}", n, angle,
                     even ? "evenly spaced" : "unevenly", jitter));
}

// An nx x ny lattice; with `cells` the vehicles' starts and targets go to cell centres.
void add_grid(Rng& g, Spec& s, int nx, int ny, bool on_border) {
  const double jitter = g.chance(0.7) ? 0.0 : jitter_choice(g);
  const bool rotated = g.chance(0.2);
  const double dx = s.width() / (on_border ? nx - 1 : nx), dy = s.height() / (on_border ? ny - 1 : ny);
  const double off = on_border ? 0.0 : 0.5;
  const P c = s.centre();
  s.grid_origin = {s.x0 + off * dx, s.y0 + off * dy};
  s.grid_step = {dx, dy};
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      ThreatG t;
      t.pos = {s.x0 + (i + off) * dx, s.y0 + (j + off) * dy};
      if (rotated) {
        const P r = t.pos - c;
        t.pos = c + P{0.7071067811865476 * (r.x - r.y), 0.7071067811865476 * (r.x + r.y)};
      }
      if (jitter > 0.0) t.pos = t.pos + (jitter * s.width()) * unit(g.uniform(0, 2 * kPi));
      s.threats.push_back(t);
    }
  s.note(fmt::format("{} x {} grid{}{}, jitter {:g}", nx, ny, on_border ? " on the border" : "",
                     rotated ? " rotated 45 deg" : "", jitter));
}

// Several threats at one point: on a vehicle's start-target line (its middle, or anywhere
// on it), or the field's centre.
void add_coincident(Rng& g, Spec& s) {
  const int copies = g.integer(2, 6);
  P at = s.centre();
  if (!s.vehicles.empty() && g.chance(0.8)) {
    const VehicleG& v = s.vehicles[g.next() % s.vehicles.size()];
    at = lerp(v.start, v.target, g.chance(0.5) ? 0.5 : g.uniform(0.2, 0.8));
  }
  const double r = g.uniform(0.05, 0.3) * s.spacing();
  const bool same_radius = g.chance(0.6);
  for (int i = 0; i < copies; ++i) {
    ThreatG t;
    t.pos = at;
    t.lethal = same_radius ? r : r * g.uniform(0.2, 1.5);
    s.threats.push_back(t);
  }
  s.note(fmt::format("{} threats at ({:.17g}, {:.17g})", copies, at.x, at.y));
}

// Threats on the edges and corners, 1e-9 of the width inside and outside them.
void add_border(Rng& g, Spec& s) {
  const int n = g.integer(2, 12);
  for (int i = 0; i < n; ++i) {
    ThreatG t;
    const int where = g.integer(0, 5);
    const double eps = g.pick(std::vector<double>{0.0, 1e-9, -1e-9, 1e-15, -1e-3}) * s.width();
    const double f = g.u();
    switch (where) {
      case 0: t.pos = {s.x0 + eps, s.at(0, f).y}; break;
      case 1: t.pos = {s.x1 - eps, s.at(0, f).y}; break;
      case 2: t.pos = {s.at(f, 0).x, s.y0 + eps}; break;
      case 3: t.pos = {s.at(f, 0).x, s.y1 - eps}; break;
      case 4: t.pos = g.pick(std::vector<P>{{s.x0, s.y0}, {s.x1, s.y0}, {s.x0, s.y1}, {s.x1, s.y1}}); break;
      default: t.pos = {s.x0 - g.uniform(0.01, 0.5) * s.width(), s.at(0, f).y};  // outside
    }
    s.threats.push_back(t);
  }
  s.note(fmt::format("{} threats on or near the border", n));
}

// Copies of some threats 1e-15..1e-3 of the spacing away; sometimes a cluster.
void add_near_duplicates(Rng& g, Spec& s) {
  if (s.threats.empty()) return;
  const int n = g.integer(1, std::max(1, static_cast<int>(s.threats.size()) / 2));
  const double a = s.spacing();
  for (int i = 0; i < n; ++i) {
    const ThreatG base = s.threats[g.next() % s.threats.size()];
    const int cluster = g.chance(0.3) ? g.integer(2, 4) : 1;
    for (int c = 0; c < cluster; ++c) {
      ThreatG t = base;
      const double d = g.pick(std::vector<double>{1e-15, 1e-12, 1e-9, 1e-6, 1e-3});
      t.pos = t.pos + (d * a) * unit(g.chance(0.3) ? 0.0 : g.uniform(0, 2 * kPi));
      s.threats.push_back(t);
    }
  }
  s.note(fmt::format("{} near-duplicates", n));
}

// Starts and targets 1e-15..1e-3 of a lethal radius outside a threat's, headings at it.
void place_on_lethal_edges(Rng& g, Spec& s) {
  std::vector<int> lethal;
  for (size_t j = 0; j < s.threats.size(); ++j)
    if (s.threats[j].lethal > 0 && s.threats[j].popup == 0) lethal.push_back(static_cast<int>(j));
  if (lethal.empty()) return;
  int placed = 0;
  for (VehicleG& v : s.vehicles) {
    for (P* p : {&v.start, &v.target}) {
      if (!g.chance(0.7)) continue;
      for (int attempt = 0; attempt < 8; ++attempt) {
        const ThreatG& t = s.threats[lethal[g.next() % lethal.size()]];
        const double eps = g.pick(std::vector<double>{1e-15, 1e-12, 1e-9, 1e-6, 1e-3});
        const double angle = g.uniform(0, 2 * kPi);
        const P q = t.pos + (t.lethal * (1 + eps)) * unit(angle);
        bool ok = q.x >= s.x0 && q.x <= s.x1 && q.y >= s.y0 && q.y <= s.y1;
        for (const ThreatG& o : s.threats) ok = ok && dist(q, o.pos) > o.lethal;
        if (!ok) continue;
        *p = q;
        if (p == &v.start) {
          const int h = g.integer(0, 2);  // at the threat, tangent, away
          v.heading = angle + (h == 0 ? kPi : h == 1 ? kPi / 2 : 0.0);
        }
        ++placed;
        break;
      }
    }
  }
  if (g.chance(0.3)) s.clearance_margin = g.pick(std::vector<double>{1e-9, 1e-3, 0.1}) * s.spacing();
  s.note(fmt::format("{} starts/targets on lethal edges, clearance margin {:g}", placed, s.clearance_margin));
}

// v_min == v_max, or within 1e-15..1e-3; one vehicle's target near its start.
void tighten_speeds(Rng& g, Spec& s) {
  const double eps = g.pick(std::vector<double>{0.0, 0.0, 1e-15, 1e-12, 1e-9, 1e-6, 1e-3});
  const bool same = g.chance(0.5);
  for (VehicleG& v : s.vehicles) {
    if (same) v.v_min = s.vehicles.front().v_min, v.psi = s.vehicles.front().psi;
    v.v_max = v.v_min * (1 + eps);
  }
  if (s.vehicles.size() > 1 && g.chance(0.6)) {
    VehicleG& v = s.vehicles.back();
    v.target = lerp(v.start, v.target, g.uniform(0.05, 0.5));
  }
  s.note(fmt::format("speed ranges of relative width {:g}{}", eps, same ? ", one for all" : ""));
}

// Pop-ups on the vehicles' straight lines or anywhere: sensor or scheduled (at 0 too).
void add_popups(Rng& g, Spec& s) {
  const int n = g.integer(1, 5);
  const double a = s.spacing();
  for (VehicleG& v : s.vehicles) v.sensor = g.uniform(0.5, 4.0) * a;
  double T = 0.0;
  for (const VehicleG& v : s.vehicles) T = std::max(T, dist(v.start, v.target) / v.v_min);
  for (int i = 0; i < n; ++i) {
    ThreatG t;
    if (!s.vehicles.empty() && g.chance(0.7)) {
      const VehicleG& v = s.vehicles[g.next() % s.vehicles.size()];
      t.pos = lerp(v.start, v.target, g.uniform(0.15, 0.85));
    } else {
      t.pos = s.at(g.uniform(0.1, 0.9), g.uniform(0.1, 0.9));
    }
    t.lethal = g.uniform(0.05, 0.3) * a;
    t.popup = g.chance(0.5) ? 1 : 2;
    if (t.popup == 2) t.time = g.pick(std::vector<double>{0.0, 1e-9 * T, 0.1 * T, 0.5 * T, 2 * T}) * g.uniform(0.5, 1);
    s.threats.push_back(t);
  }
  if (g.chance(0.3)) s.latency = "fixed", s.latency_s = g.uniform(0.0, 0.1) * T;
  s.note(fmt::format("{} pop-ups, latency {}", n, s.latency));
}

// ---- extreme but finite values ----------------------------------------------------------

void scale_lengths(Spec& s, double k) {
  auto sc = [k](P& p) { p = k * p; };
  s.x0 *= k, s.x1 *= k, s.y0 *= k, s.y1 *= k;
  for (ThreatG& t : s.threats) sc(t.pos), t.lethal *= k;
  for (VehicleG& v : s.vehicles) {
    sc(v.start), sc(v.target);
    v.v_min *= k, v.v_max *= k, v.sensor *= k, v.capture *= k;
  }
  s.w_T *= std::pow(k, 4);
}

struct Extreme {
  const char* what;
  bool touches_simulation;
  std::function<void(Rng&, Spec&)> apply;
};

const std::vector<Extreme>& extremes() {
  using R = Rng;
  static const std::vector<Extreme> list = {
      {"every length times 1e300/width (field ~1e300)", false, [](R&, Spec& s) { scale_lengths(s, 1e300 / s.width()); }},
      {"every length times 1e150/width", false, [](R&, Spec& s) { scale_lengths(s, 1e150 / s.width()); }},
      {"every length times 1e-300/width", false, [](R&, Spec& s) { scale_lengths(s, 1e-300 / s.width()); }},
      {"field shifted by 1e300", false,
       [](R&, Spec& s) {
         const double d = 1e300;
         s.x0 += d, s.x1 += d;
         for (ThreatG& t : s.threats) t.pos.x += d;
         for (VehicleG& v : s.vehicles) v.start.x += d, v.target.x += d;
       }},
      {"field [-1e300, 1e300]^2", false,
       [](R&, Spec& s) { s.raw.field = {{"x_min", "-1e300"}, {"y_min", "-1e300"}, {"x_max", "1e300"}, {"y_max", "1e300"}}; }},
      {"field [-1.7e308, 1.7e308]^2", false,
       [](R&, Spec& s) { s.raw.field = {{"x_min", "-1.7e308"}, {"y_min", "-1.7e308"}, {"x_max", "1.7e308"}, {"y_max", "1.7e308"}}; }},
      {"v_max 1e300", false, [](R&, Spec& s) { s.raw.vehicle.push_back({"v_max", "1e300"}); }},
      {"v_min = v_max = 1e300", false,
       [](R&, Spec& s) { s.raw.vehicle.push_back({"v_min", "1e300"}), s.raw.vehicle.push_back({"v_max", "1e300"}); }},
      {"v_min 1e-300", false, [](R&, Spec& s) { s.raw.vehicle.push_back({"v_min", "1e-300"}); }},
      {"v_min = v_max = 1e-300", false,
       [](R&, Spec& s) { s.raw.vehicle.push_back({"v_min", "1e-300"}), s.raw.vehicle.push_back({"v_max", "1e-300"}); }},
      {"psi_dot_max_deg 1e-300", false, [](R&, Spec& s) { s.raw.vehicle.push_back({"psi_dot_max_deg", "1e-300"}); }},
      {"psi_dot_max 1e300", false, [](R&, Spec& s) { s.raw.vehicle.push_back({"psi_dot_max", "1e300"}); }},
      {"heading_deg 1e300", false, [](R&, Spec& s) { s.raw.vehicle.push_back({"heading_deg", "1e300"}); }},
      {"capture_radius 1e300", false, [](R&, Spec& s) { s.raw.vehicle.push_back({"capture_radius", "1e300"}); }},
      {"capture_radius 1e-300", false, [](R&, Spec& s) { s.raw.vehicle.push_back({"capture_radius", "1e-300"}); }},
      {"strength 1e300", false, [](R&, Spec& s) { s.raw.threat.push_back({"strength", "1e300"}); }},
      {"strength 1e-300", false, [](R&, Spec& s) { s.raw.threat.push_back({"strength", "1e-300"}); }},
      {"lethal_radius 1e-300", false, [](R&, Spec& s) { s.raw.threat.push_back({"lethal_radius", "1e-300"}); }},
      {"lethal_radius 1e200", false, [](R&, Spec& s) { s.raw.threat.push_back({"lethal_radius", "1e200"}); }},
      {"w_L and w_T 1e300", false,
       [](R&, Spec& s) { s.raw.weights = {{"w_L", "1e300"}, {"w_T", "1e300"}}; }},
      {"w_T 1e-300, w_L 0", false, [](R&, Spec& s) { s.raw.weights = {{"w_L", "0"}, {"w_T", "1e-300"}}; }},
      {"w_F 1e300", false, [](R&, Spec& s) { s.raw.weights = {{"w_F", "1e300"}}; }},
      {"v_ref 1e-300", false, [](R&, Spec& s) { s.raw.weights = {{"v_ref", "1e-300"}}; }},
      {"v_ref 1e300", false, [](R&, Spec& s) { s.raw.weights = {{"v_ref", "1e300"}}; }},
      {"k 2147483647", false, [](R&, Spec& s) { s.raw.planner.push_back({"k", "2147483647"}); }},
      {"m 2147483647", false, [](R&, Spec& s) { s.raw.planner.push_back({"m", "2147483647"}); }},
      {"k 99999999999 (not an int)", false, [](R&, Spec& s) { s.raw.planner.push_back({"k", "99999999999"}); }},
      {"distance_floor 1e300", false, [](R&, Spec& s) { s.raw.planner.push_back({"distance_floor", "1e300"}); }},
      {"distance_floor 1e-300", false, [](R&, Spec& s) { s.raw.planner.push_back({"distance_floor", "1e-300"}); }},
      {"gauss_legendre at gl_rel_tol 1e-300", false,
       [](R&, Spec& s) { s.exposure = "gauss_legendre", s.raw.planner.push_back({"gl_rel_tol", "1e-300"}); }},
      {"tail_tolerance 0.999999999999", false,
       [](R&, Spec& s) { s.raw.planner.push_back({"tail_tolerance", "0.999999999999"}); }},
      {"clearance_margin 1e300", false, [](R&, Spec& s) { s.raw.planner.push_back({"clearance_margin", "1e300"}); }},
      {"time_limit 1e300", true, [](R&, Spec& s) { s.raw.simulation.push_back({"time_limit", "1e300"}); }},
      {"time_limit 1e-300", true, [](R&, Spec& s) { s.raw.simulation.push_back({"time_limit", "1e-300"}); }},
      {"control_rate_hz 1e300", true, [](R&, Spec& s) { s.raw.simulation.push_back({"control_rate_hz", "1e300"}); }},
      {"control_rate_hz 1e12", true, [](R&, Spec& s) { s.raw.simulation.push_back({"control_rate_hz", "1e12"}); }},
      {"control_rate_hz 1e-300", true, [](R&, Spec& s) { s.raw.simulation.push_back({"control_rate_hz", "1e-300"}); }},
      {"position_noise_std 1e300", true,
       [](R&, Spec& s) { s.raw.simulation.push_back({"position_noise_std", "1e300"}); }},
      {"speed_scale 1e300", true, [](R&, Spec& s) { s.raw.simulation.push_back({"speed_scale", "1e300"}); }},
      {"speed_scale 1e-300", true, [](R&, Spec& s) { s.raw.simulation.push_back({"speed_scale", "1e-300"}); }},
      {"fixed latency 1e300 s with a pop-up", true,
       [](R& g, Spec& s) {
         add_popups(g, s);
         s.latency = "fixed";
         s.raw.simulation.push_back({"latency_s", "1e300"});
       }},
      {"sensor_range 1e300 with pop-ups", false,
       [](R& g, Spec& s) {
         add_popups(g, s);
         s.raw.vehicle.push_back({"sensor_range", "1e300"});
       }},
      {"scheduled pop-up at 1e300 s", false,
       [](R&, Spec& s) {
         ThreatG t;
         t.pos = s.centre();
         t.popup = 2;
         t.time = 1e300;
         s.threats.push_back(t);
       }},
      {"seed 2147483647", true, [](R&, Spec& s) { s.raw.simulation.push_back({"seed", "2147483647"}); }},
  };
  return list;
}

// ---- families --------------------------------------------------------------------------

using Family = std::function<void(Rng&, Spec&)>;

void standard_field(Rng& g, Spec& s) { make_field(g, s, 100.0 * g.uniform(0.8, 1.25), 100.0 * g.uniform(0.6, 1.25)); }
int n_vehicles(Rng& g) { return g.integer(1, 4); }

const std::vector<std::pair<std::string, Family>>& family_table() {
  static const std::vector<std::pair<std::string, Family>> table = {
      {"collinear",
       [](Rng& g, Spec& s) {
         standard_field(g, s);
         add_line(g, s, g.chance(0.3) ? 20 : g.integer(2, 25));
         if (g.chance(0.3)) random_threats(g, s, g.integer(1, 5));
         lethal_radii(g, s, 0.02, 0.2);
         crossing_vehicles(g, s, n_vehicles(g));
         kinematics(g, s, default_ratio(g), default_rr(g));
       }},
      {"grid",
       [](Rng& g, Spec& s) {
         standard_field(g, s);
         const int nx = g.integer(2, 10), ny = g.integer(2, 10);
         add_grid(g, s, nx, ny, g.chance(0.3));
         lethal_radii(g, s, 0.05, 0.45);
         crossing_vehicles(g, s, n_vehicles(g));
         if (g.chance(0.6)) {  // starts and targets at cell centres
           const P o = s.grid_origin, d = s.grid_step;
           auto cell = [&] { return P{o.x + d.x * (g.integer(0, nx - 2) + 0.5), o.y + d.y * (g.integer(0, ny - 2) + 0.5)}; };
           for (VehicleG& v : s.vehicles) v.start = cell(), v.target = cell();
           s.note("starts and targets at cell centres");
         }
         kinematics(g, s, default_ratio(g), default_rr(g));
       }},
      {"coincident",
       [](Rng& g, Spec& s) {
         standard_field(g, s);
         const bool all = g.chance(0.2);
         if (!all) random_threats(g, s, g.integer(0, 20));
         crossing_vehicles(g, s, n_vehicles(g));
         add_coincident(g, s);
         if (all) s.note("every threat at one point");
         if (g.chance(0.3)) add_coincident(g, s);
         lethal_radii(g, s, 0.02, 0.2);
         kinematics(g, s, default_ratio(g), default_rr(g));
       }},
      {"border",
       [](Rng& g, Spec& s) {
         const double W = 100.0, H = g.chance(0.2) ? W * g.uniform(0.01, 0.1) : 100.0 * g.uniform(0.5, 1.5);
         make_field(g, s, W, H);
         random_threats(g, s, g.integer(0, 15));
         add_border(g, s);
         lethal_radii(g, s, 0.02, 0.2);
         crossing_vehicles(g, s, n_vehicles(g));
         for (VehicleG& v : s.vehicles) {
           if (g.chance(0.5)) v.start.x = s.x0;
           if (g.chance(0.3)) v.target = g.pick(std::vector<P>{{s.x1, s.y1}, {s.x1, s.y0}, {s.x1, v.target.y}});
         }
         s.boundary_edges = g.chance(0.5);
         kinematics(g, s, default_ratio(g), default_rr(g));
       }},
      {"near_duplicate",
       [](Rng& g, Spec& s) {
         standard_field(g, s);
         random_threats(g, s, g.integer(2, 30));
         add_near_duplicates(g, s);
         lethal_radii(g, s, 0.02, 0.2);
         crossing_vehicles(g, s, n_vehicles(g));
         kinematics(g, s, default_ratio(g), default_rr(g));
       }},
      {"lethal_edge",
       [](Rng& g, Spec& s) {
         standard_field(g, s);
         random_threats(g, s, g.integer(3, 25));
         lethal_radii(g, s, 0.2, 0.7);
         crossing_vehicles(g, s, n_vehicles(g));
         place_on_lethal_edges(g, s);
         kinematics(g, s, default_ratio(g), default_rr(g));
       }},
      {"tight_speed",
       [](Rng& g, Spec& s) {
         standard_field(g, s);
         random_threats(g, s, g.integer(0, 25));
         lethal_radii(g, s, 0.02, 0.2);
         crossing_vehicles(g, s, g.integer(2, 4));
         kinematics(g, s, 1.5, default_rr(g));
         tighten_speeds(g, s);
       }},
      {"turn_radius",
       [](Rng& g, Spec& s) {
         standard_field(g, s);
         random_threats(g, s, g.integer(5, 40));
         lethal_radii(g, s, 0.02, 0.2);
         crossing_vehicles(g, s, n_vehicles(g));
         kinematics(g, s, default_ratio(g), g.log_uniform(0.02, 3.0));
         for (VehicleG& v : s.vehicles)
           if (g.chance(0.4)) v.heading = std::atan2(v.start.y - v.target.y, v.start.x - v.target.x);  // away
       }},
      {"popup",
       [](Rng& g, Spec& s) {
         standard_field(g, s);
         random_threats(g, s, g.integer(0, 20));
         lethal_radii(g, s, 0.02, 0.2);
         crossing_vehicles(g, s, n_vehicles(g));
         kinematics(g, s, default_ratio(g), default_rr(g));
         add_popups(g, s);
       }},
      {"scale",
       [](Rng& g, Spec& s) {
         const double W = std::pow(10.0, g.uniform(0.0, 5.0)), H = W * g.uniform(0.5, 2.0);
         P origin;
         if (g.chance(0.3)) origin = {W * std::pow(10.0, g.uniform(0, 6)) * g.sign(), W * std::pow(10.0, g.uniform(0, 6))};
         make_field(g, s, W, H, origin);
         random_threats(g, s, g.integer(0, 30));
         lethal_radii(g, s, 0.02, 0.2);
         crossing_vehicles(g, s, n_vehicles(g));
         kinematics(g, s, default_ratio(g), default_rr(g));
         if (g.chance(0.3)) add_popups(g, s);
         s.note(fmt::format("field {:.4g} x {:.4g} m at ({:.4g}, {:.4g})", W, H, origin.x, origin.y));
       }},
      {"extreme",
       [](Rng& g, Spec& s) {
         standard_field(g, s);
         random_threats(g, s, g.integer(0, 8));
         lethal_radii(g, s, 0.02, 0.2);
         crossing_vehicles(g, s, g.integer(1, 2));
         kinematics(g, s, default_ratio(g), default_rr(g));
       }},
      {"mixed",
       [](Rng& g, Spec& s) {
         if (g.chance(0.5)) standard_field(g, s);
         else make_field(g, s, std::pow(10.0, g.uniform(0.0, 5.0)), std::pow(10.0, g.uniform(0.0, 5.0)));
         random_threats(g, s, g.integer(0, 15));
         if (g.chance(0.4)) add_line(g, s, g.integer(2, 12));
         if (g.chance(0.3)) add_grid(g, s, g.integer(2, 5), g.integer(2, 5), g.chance(0.3));
         if (g.chance(0.3)) add_border(g, s);
         if (g.chance(0.4)) add_near_duplicates(g, s);
         lethal_radii(g, s, 0.05, 0.5);
         crossing_vehicles(g, s, n_vehicles(g));
         if (g.chance(0.3)) add_coincident(g, s), lethal_radii(g, s, 0.05, 0.3);
         kinematics(g, s, g.chance(0.3) ? 1.0 : default_ratio(g), g.log_uniform(0.02, 2.0));
         if (g.chance(0.3)) tighten_speeds(g, s);
         if (g.chance(0.4)) place_on_lethal_edges(g, s);
         if (g.chance(0.3)) add_popups(g, s);
       }},
  };
  return table;
}

// ---- YAML ------------------------------------------------------------------------------

std::string num(double x) { return fmt::format("{}", x); }

std::string entries(std::vector<std::pair<std::string, std::string>> base,
                    const std::vector<std::pair<std::string, std::string>>& raw) {
  for (const auto& [k, v] : raw) {
    // A raw value replaces the key's generated one (and its _deg twin).
    const std::string twin = k.size() > 4 && k.substr(k.size() - 4) == "_deg" ? k.substr(0, k.size() - 4) : k + "_deg";
    base.erase(std::remove_if(base.begin(), base.end(), [&](const auto& e) { return e.first == k || e.first == twin; }),
               base.end());
    base.emplace_back(k, v);
  }
  std::string out;
  for (const auto& [k, v] : base) out += (out.empty() ? "" : ", ") + k + ": " + v;
  return "{" + out + "}";
}

std::string point(P p) { return "[" + num(p.x) + ", " + num(p.y) + "]"; }

std::string to_yaml(const Spec& s, const std::string& name, double time_budget_s) {
  if (s.time_budget_s > 0.0) time_budget_s = s.time_budget_s;
  std::string description = s.family;
  for (const std::string& n : s.notes) description += "; " + n;
  std::string y;
  y += "name: " + name + "\n";
  y += "description: \"" + description + "\"\n";
  y += "field: " + entries({{"x_min", num(s.x0)}, {"y_min", num(s.y0)}, {"x_max", num(s.x1)}, {"y_max", num(s.y1)}},
                           s.raw.field) + "\n";
  std::vector<std::pair<std::string, std::string>> w = {{"w_L", num(s.w_L)}, {"w_T", num(s.w_T)}};
  if (s.w_F > 0.0) w.emplace_back("w_F", num(s.w_F));
  if (s.v_ref) w.emplace_back("v_ref", num(*s.v_ref));
  y += "weights: " + entries(w, s.raw.weights) + "\n";
  std::vector<std::pair<std::string, std::string>> p = {
      {"k", std::to_string(s.k)}, {"m", std::to_string(s.m)}, {"exposure", s.exposure},
      {"allow_extension", s.extension ? "true" : "false"}, {"allow_lethal_crossing", s.lethal_crossing ? "true" : "false"},
      {"boundary_edges", s.boundary_edges ? "true" : "false"}};
  if (s.clearance_margin > 0.0) p.emplace_back("clearance_margin", num(s.clearance_margin));
  if (s.tail_tol) p.emplace_back("tail_tolerance", num(*s.tail_tol));
  if (s.distance_floor) p.emplace_back("distance_floor", num(*s.distance_floor));
  if (time_budget_s > 0.0) p.emplace_back("time_budget_s", num(time_budget_s));
  y += "planner: " + entries(p, s.raw.planner) + "\n";
  std::vector<std::pair<std::string, std::string>> sim = {{"control_rate_hz", num(s.rate)},
                                                          {"seed", std::to_string(s.sim_seed)},
                                                          {"latency", s.latency}};
  if (s.time_limit > 0.0) sim.emplace_back("time_limit", num(s.time_limit));
  if (s.noise > 0.0) sim.emplace_back("position_noise_std", num(s.noise));
  if (s.latency == "fixed") sim.emplace_back("latency_s", num(s.latency_s));
  y += "simulation: " + entries(sim, s.raw.simulation) + "\n";
  if (!s.tot_method.empty()) y += "formulation_options: {decoupled: {tot_method: " + s.tot_method + "}}\n";
  y += "threats:";
  if (s.threats.empty()) y += " []";
  y += "\n";
  for (size_t j = 0; j < s.threats.size(); ++j) {
    const ThreatG& t = s.threats[j];
    std::vector<std::pair<std::string, std::string>> e = {{"id", fmt::format("T{}", j + 1)}, {"position", point(t.pos)}};
    if (t.write_strength) e.emplace_back("strength", num(t.strength));
    e.emplace_back("lethal_radius", num(t.lethal));
    if (t.popup == 1) e.emplace_back("popup", "{detect: sensor}");
    if (t.popup == 2) e.emplace_back("popup", "{detect: scheduled, time: " + num(t.time) + "}");
    y += "  - " + entries(e, s.raw.threat) + "\n";
  }
  y += "vehicles:\n";
  for (const VehicleG& v : s.vehicles) {
    std::vector<std::pair<std::string, std::string>> e = {{"id", "\"" + v.id + "\""}, {"start", point(v.start)}};
    if (v.heading_deg) e.emplace_back("heading_deg", num(v.heading * 180.0 / kPi));
    else e.emplace_back("heading", num(v.heading));
    e.emplace_back("v_min", num(v.v_min));
    e.emplace_back("v_max", num(v.v_max));
    if (v.psi_deg) e.emplace_back("psi_dot_max_deg", num(v.psi * 180.0 / kPi));
    else e.emplace_back("psi_dot_max", num(v.psi));
    if (v.sensor > 0.0) e.emplace_back("sensor_range", num(v.sensor));
    e.emplace_back("target", point(v.target));
    if (v.capture > 0.0) e.emplace_back("capture_radius", num(v.capture));
    y += "  - " + entries(e, s.raw.vehicle) + "\n";
  }
  return y;
}

}  // namespace

const std::vector<std::string>& families() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& f : family_table()) n.push_back(f.first);
    return n;
  }();
  return names;
}

bool is_family(const std::string& name) {
  return std::find(families().begin(), families().end(), name) != families().end();
}

GeneratedScenario generate_scenario(std::uint64_t seed, std::uint64_t index, const GeneratorOptions& o) {
  Rng g(seed, index);
  const std::vector<std::string>& pool = o.families.empty() ? families() : o.families;
  const std::string family = pool[g.next() % pool.size()];
  Spec s;
  s.family = family;
  for (const auto& [name, build] : family_table())
    if (name == family) build(g, s);
  common_options(g, s);
  if (family == "tight_speed" && g.chance(0.2)) s.extension = !s.extension;
  weights(g, s);
  make_valid(s);
  simulation(g, s);
  if (family == "extreme") {
    const std::vector<Extreme>& list = extremes();
    const int n = g.chance(0.8) ? 1 : 2;
    for (int i = 0; i < n; ++i) {
      const Extreme& e = list[g.next() % list.size()];
      e.apply(g, s);
      s.note(e.what);
      if (e.touches_simulation) s.bound_simulation = false;
    }
    make_valid(s);
  }
  // Its own stream, so that the budget leaves the rest of the scenario as it was.
  Rng budget(seed ^ 0x5bd1e995ULL, index);
  if (o.time_budget_s <= 0.0 && budget.chance(o.random_budget_share)) {
    s.time_budget_s = budget.log_uniform(1e-5, 0.1);
    s.note(fmt::format("time budget {:.3g} s", s.time_budget_s));
  }
  GeneratedScenario out;
  out.seed = seed;
  out.index = index;
  out.family = family;
  out.file = fmt::format("fuzz-{}-{}.yaml", seed, index);
  out.yaml = to_yaml(s, fmt::format("fuzz-{}-{}-{}", seed, index, family), o.time_budget_s);
  if (!s.bound_simulation) out.yaml = std::string(kSimulationAsGiven) + "\n" + out.yaml;
  out.bound_simulation = s.bound_simulation;
  return out;
}

}  // namespace cti::fuzz
