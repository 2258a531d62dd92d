#include "experiments/report/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "core/model/number_text.hpp"
#include "experiments/records/output_files.hpp"
#include "experiments/figures/svg.hpp"

namespace cti {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double pos = q * (sorted.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const double f = pos - i;
  return i + 1 < sorted.size() ? sorted[i] * (1 - f) + sorted[i + 1] * f : sorted[i];
}
}  // namespace

GroupStat group_stat(const std::vector<double>& values, Statistic s) {
  std::vector<double> v;
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  GroupStat g;
  g.n = v.size();
  if (v.empty()) {
    g.center = g.lo = g.hi = g.spread = g.min = g.max = kNaN;
    return g;
  }
  std::sort(v.begin(), v.end());
  g.min = v.front(), g.max = v.back();
  if (s == Statistic::MeanStd) {
    double sum = 0.0;
    for (double x : v) sum += x;
    g.center = sum / v.size();
    double ss = 0.0;
    for (double x : v) ss += (x - g.center) * (x - g.center);
    g.spread = v.size() > 1 ? std::sqrt(ss / (v.size() - 1)) : 0.0;
    g.lo = g.center - g.spread, g.hi = g.center + g.spread;
  } else {
    g.center = quantile(v, 0.5);
    g.lo = quantile(v, 0.25), g.hi = quantile(v, 0.75);
    g.spread = g.hi - g.lo;
  }
  return g;
}

double loglog_slope(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> lx, ly;
  for (size_t i = 0; i < std::min(x.size(), y.size()); ++i)
    if (x[i] > 0.0 && y[i] > 0.0 && std::isfinite(x[i]) && std::isfinite(y[i]))
      lx.push_back(std::log(x[i])), ly.push_back(std::log(y[i]));
  if (std::set<double>(lx.begin(), lx.end()).size() < 2) return kNaN;
  const double n = lx.size();
  double mx = 0, my = 0;
  for (size_t i = 0; i < lx.size(); ++i) mx += lx[i] / n, my += ly[i] / n;
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < lx.size(); ++i) sxy += (lx[i] - mx) * (ly[i] - my), sxx += (lx[i] - mx) * (lx[i] - mx);
  return sxy / sxx;
}

namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "–";
  const double a = std::abs(v);
  if (a == 0.0) return "0";
  if (a >= 1e7 || a < 1e-3) return fmt::format("{:.3e}", v);
  if (a >= 1000) return fmt::format("{:.0f}", v);
  return fmt::format("{:.4g}", v);
}

std::string stat_cell(const GroupStat& g, Statistic s, size_t of) {
  if (g.n == 0) return "–";
  std::string cell = s == Statistic::MeanStd ? (g.n > 1 ? fmt::format("{} ± {}", num(g.center), num(g.spread)) : num(g.center))
                                             : (g.n > 1 ? fmt::format("{} [{}, {}]", num(g.center), num(g.lo), num(g.hi))
                                                        : num(g.center));
  if (g.n < of) cell += fmt::format(" ({}/{})", g.n, of);
  return cell;
}

std::string md_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out;
}

std::string fmt_duration(double s) {
  if (!std::isfinite(s)) return "–";
  if (s < 60) return fmt::format("{:.1f} s", s);
  const long t = std::lround(s);
  if (t < 3600) return fmt::format("{}:{:02} min", t / 60, t % 60);
  return fmt::format("{}:{:02}:{:02} h", t / 3600, (t / 60) % 60, t % 60);
}

// Short column names: the last segment of a key path when that is unambiguous.
std::string column_name(const Experiment& e, const std::string& key) {
  const auto leaf = [](const std::string& k) {
    const size_t d = k.find_last_of('.');
    return d == std::string::npos ? k : k.substr(d + 1);
  };
  int same = 0;
  for (const std::string& k : e.group_by) same += leaf(k) == leaf(key);
  return same > 1 ? key : leaf(key);
}

struct Group {
  std::vector<std::string> values;  // of group_by keys
  std::vector<size_t> cases;        // case indices
  std::vector<const CaseRecord*> records;  // recorded ones
  std::vector<const CaseRecord*> ok;
  std::vector<const CaseRecord*> not_run;  // declined by the planner (CaseRecord::not_run)
};

std::vector<Group> make_groups(const Experiment& e, const std::vector<ExperimentCase>& cases,
                               const std::vector<const CaseRecord*>& by_case) {
  std::map<std::vector<size_t>, Group> sorted;
  std::vector<std::vector<std::string>> key_vals;
  for (const std::string& k : e.group_by) key_vals.push_back(e.key_values(k));
  for (const ExperimentCase& c : cases) {
    const std::vector<std::string> v = group_values(e, c);
    std::vector<size_t> rank;
    for (size_t i = 0; i < v.size(); ++i)
      rank.push_back(std::find(key_vals[i].begin(), key_vals[i].end(), v[i]) - key_vals[i].begin());
    Group& g = sorted[rank];
    g.values = v;
    g.cases.push_back(c.index);
    if (const CaseRecord* r = by_case[c.index]) {
      g.records.push_back(r);
      if (r->ok) g.ok.push_back(r);
      if (r->not_run) g.not_run.push_back(r);
    }
  }
  std::vector<Group> out;
  for (auto& [rank, g] : sorted) out.push_back(std::move(g));
  return out;
}

double metric_of(const CaseRecord& r, const std::string& m) {
  const auto it = r.metrics.find(m);
  return it == r.metrics.end() ? kNaN : it->second;
}

GroupStat metric_stat(const Group& g, const std::string& m, Statistic s) {
  std::vector<double> v;
  for (const CaseRecord* r : g.ok) v.push_back(metric_of(*r, m));
  return group_stat(v, s);
}

// "5 (needs 1.2e+07 to 3.4e+09 combinations)": how many of the group's cases were not run and
// the size of the searches they would have needed (the metrics such a record keeps).
std::string not_run_cell(const Group& g) {
  if (g.not_run.empty()) return "0";
  std::map<std::string, std::pair<double, double>> range;
  for (const CaseRecord* r : g.not_run)
    for (const auto& [m, v] : r->metrics) {
      if (!std::isfinite(v)) continue;
      auto [it, fresh] = range.try_emplace(m, v, v);
      if (!fresh) it->second = {std::min(it->second.first, v), std::max(it->second.second, v)};
    }
  std::string needs;
  for (const auto& [m, lohi] : range)
    needs += (needs.empty() ? "" : ", ") +
             (lohi.first == lohi.second ? num(lohi.first) : num(lohi.first) + " to " + num(lohi.second)) + " " + m;
  return needs.empty() ? std::to_string(g.not_run.size()) : fmt::format("{} (needs {})", g.not_run.size(), needs);
}

std::string stat_name(Statistic s) {
  return s == Statistic::MeanStd ? "mean ± standard deviation" : "median [first quartile, third quartile]";
}

// ---- charts -----------------------------------------------------------------------------------

std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> t;
  const int a = static_cast<int>(std::floor(lo)), b = static_cast<int>(std::ceil(hi));
  const bool dense = b - a <= 2;
  for (int k = a; k <= b; ++k)
    for (double m : dense ? std::vector<double>{1, 2, 5} : std::vector<double>{1}) {
      const double x = std::log10(m) + k;
      if (x >= lo - 1e-9 && x <= hi + 1e-9) t.push_back(x);
    }
  return t;
}

std::string tick_label(double v, bool log) {
  const double x = log ? std::pow(10.0, v) : v;
  if (log) {
    if (x >= 1e7 || x < 1e-3) return fmt::format("{:.0e}", x);
    return fmt::format("{:g}", x);
  }
  return fmt::format("{:.4g}", x);
}

std::string chart_svg(const Experiment& e, const ChartSpec& spec, const std::vector<Group>& groups) {
  const size_t xi = std::find(e.group_by.begin(), e.group_by.end(), spec.x) - e.group_by.begin();
  const std::vector<std::string> x_values = e.key_values(spec.x);
  bool numeric = true;
  for (const std::string& v : x_values) numeric &= parse_number(v).has_value();
  struct Point {
    double x, y, lo, hi;
  };
  std::vector<std::string> series_names;
  std::map<std::string, std::vector<Point>> series;
  // With two or more series keys the first sets a line's dash pattern and the others its
  // colour, so that e.g. method x k lines stay apart with a palette of ten colours.
  const bool dashed = spec.series.size() >= 2;
  std::map<std::string, std::pair<size_t, size_t>> look;  // series -> (dash, colour)
  std::vector<std::vector<std::string>> colour_keys;
  for (const Group& g : groups) {
    const GroupStat st = metric_stat(g, spec.y, e.statistic);
    if (st.n == 0) continue;
    std::string name;
    std::vector<std::string> rest;
    size_t dash = 0;
    for (size_t si = 0; si < spec.series.size(); ++si) {
      const std::string& k = spec.series[si];
      const size_t ki = std::find(e.group_by.begin(), e.group_by.end(), k) - e.group_by.begin();
      name += (name.empty() ? "" : ", ") + (k == "formulation" ? g.values[ki] : column_name(e, k) + " " + g.values[ki]);
      if (si == 0) {
        const std::vector<std::string> vs = e.key_values(k);
        dash = std::find(vs.begin(), vs.end(), g.values[ki]) - vs.begin();
      } else {
        rest.push_back(g.values[ki]);
      }
    }
    if (dashed && !look.count(name)) {
      auto it = std::find(colour_keys.begin(), colour_keys.end(), rest);
      if (it == colour_keys.end()) it = colour_keys.insert(colour_keys.end(), rest);
      look[name] = {dash, static_cast<size_t>(it - colour_keys.begin())};
    }
    if (name.empty()) name = spec.y;
    const std::string& xv = g.values[xi];
    double x = numeric ? *parse_number(xv)
                       : static_cast<double>(std::find(x_values.begin(), x_values.end(), xv) - x_values.begin());
    if (spec.log_x) x = std::log10(x);
    double y = st.center, lo = st.lo, hi = st.hi;
    if (spec.log_y) {
      if (!(y > 0)) continue;
      y = std::log10(y);
      lo = lo > 0 ? std::log10(lo) : y;
      hi = hi > 0 ? std::log10(hi) : y;
    }
    if (!series.count(name)) series_names.push_back(name);
    series[name].push_back({x, y, lo, hi});
  }

  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& [name, pts] : series)
    for (const Point& p : pts) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.lo), y1 = std::max(y1, p.hi);
  if (!numeric) x0 = 0, x1 = std::max<double>(0, x_values.size() - 1);
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (!spec.log_y && y0 > 0 && y0 < 0.5 * y1) y0 = 0;  // start bars at zero when that costs little room
  if (x1 - x0 < 1e-12) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 < 1e-12) y0 -= std::max(0.5, std::abs(y0) * 0.1), y1 += std::max(0.5, std::abs(y1) * 0.1);
  const double xpad = numeric ? 0.05 * (x1 - x0) : 0.5, ypad = 0.06 * (y1 - y0);
  const double px0 = x0 - xpad, px1 = x1 + xpad, py0 = y0 - ypad, py1 = y1 + ypad;
  // The world is widened on the right to leave room for the legend.
  const double legend_w = 0.42 * (px1 - px0);
  SvgCanvas c(900, 520, {px0, py0, px1 + legend_w, py1}, 64.0);

  const SvgStyle grid{"#ddd", 0.6}, axis{"#444", 1.0};
  const std::vector<double> yt = spec.log_y ? log_ticks(py0, py1) : nice_ticks(py0, py1, 7);
  for (double y : yt) {
    c.line({px0, y}, {px1, y}, grid);
    const Vec2 q = c.to_px({px0, y});
    c.text_px({q.x() - 5, q.y() + 3}, tick_label(y, spec.log_y), 10, "end");
  }
  std::vector<std::pair<double, std::string>> xt;
  if (!numeric) {
    for (size_t i = 0; i < x_values.size(); ++i) xt.emplace_back(static_cast<double>(i), x_values[i]);
  } else {
    for (double x : spec.log_x ? log_ticks(px0, px1) : nice_ticks(px0, px1, 7)) xt.emplace_back(x, tick_label(x, spec.log_x));
  }
  for (const auto& [x, label] : xt) {
    c.line({x, py0}, {x, py1}, grid);
    const Vec2 q = c.to_px({x, py0});
    c.text_px({q.x(), q.y() + 15}, label, 10, "middle");
  }
  c.rect({px0, py0, px1, py1}, axis);
  const Vec2 bl = c.to_px({px0, py0}), tr = c.to_px({px1, py1});
  c.text_px({0.5 * (bl.x() + tr.x()), bl.y() + 36}, spec.x + (spec.log_x ? " (log)" : ""), 12, "middle");
  c.text_px({16, 0.5 * (bl.y() + tr.y())}, spec.y + (spec.log_y ? " (log)" : ""), 12, "middle", "#222", -90);
  const std::string title = spec.title.empty() ? fmt::format("{}: {} against {}", e.name, spec.y, spec.x) : spec.title;
  c.text_px({0.5 * (bl.x() + tr.x()), 22}, title, 14, "middle");
  c.text_px({0.5 * (bl.x() + tr.x()), 38},
            e.statistic == Statistic::MeanStd ? "points: mean; bars: ± one standard deviation; no point: no case has the value"
                                              : "points: median; bars: interquartile range; no point: no case has the value",
            10, "middle", "#666");

  const double dodge = numeric ? 0.0 : std::min(0.08, 0.5 / std::max<size_t>(1, series_names.size()));
  static const char* dashes[] = {"", "7 4", "2 3", "9 3 2 3", "4 4 1 4 1 4"};
  for (size_t si = 0; si < series_names.size(); ++si) {
    std::vector<Point> pts = series[series_names[si]];
    std::sort(pts.begin(), pts.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
    const auto [dash_i, colour_i] = dashed ? look[series_names[si]] : std::pair<size_t, size_t>{0, si};
    const std::string color = vehicle_color(colour_i);
    const std::string dash = dashes[dash_i % (sizeof dashes / sizeof dashes[0])];
    const double off = dodge * (si - 0.5 * (series_names.size() - 1));
    std::vector<Vec2> line;
    for (const Point& p : pts) line.emplace_back(p.x + off, p.y);
    c.polyline(line, {color, 1.6, "none", 0.9, dash});
    for (const Point& p : pts) {
      if (p.hi > p.lo) {
        c.line({p.x + off, p.lo}, {p.x + off, p.hi}, {color, 1.2});
        for (double y : {p.lo, p.hi}) {  // caps, 8 px wide
          const Vec2 q = c.to_px({p.x + off, y});
          c.raw(fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"1.2\"/>",
                            q.x() - 4, q.y(), q.x() + 4, q.y(), color));
        }
      }
      c.dot({p.x + off, p.y}, 3.5, {color, 1.0, color});
    }
    const Vec2 lp = c.to_px({px1, py1});
    const double ly = lp.y() + 14 + 18 * si;
    c.raw(fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"2\"{}/>",
                      lp.x() + 14, ly - 4, lp.x() + 36, ly - 4, color,
                      dash.empty() ? std::string() : fmt::format(" stroke-dasharray=\"{}\"", dash)));
    c.text_px({lp.x() + 42, ly}, series_names[si], 11);
  }
  return c.str();
}

}  // namespace

Report build_report(const ReportInput& in) {
  const Experiment& e = *in.experiment;
  const std::vector<ExperimentCase>& cases = *in.cases;
  const RunOutcome& out = *in.outcome;
  std::vector<const CaseRecord*> by_case(cases.size(), nullptr);
  {
    std::map<std::string, size_t> index;
    for (const ExperimentCase& c : cases) index[c.id] = c.index;
    for (const CaseRecord& r : out.records) {
      const auto it = index.find(r.id);
      if (it != index.end()) by_case[it->second] = &r;
    }
  }
  const std::vector<Group> groups = make_groups(e, cases, by_case);
  Report rep;
  std::string md;
  auto add = [&](const std::string& s) { md += s; };

  // ---- provenance
  add(fmt::format("# {}\n\n", e.name));
  if (!e.description.empty()) add(e.description + (e.description.back() == '\n' ? "\n" : "\n\n"));
  if (!out.complete())
    add(fmt::format("**Incomplete:** {} of {} cases are recorded. Finish with `cti run {} --out {} --resume`.\n\n",
                    out.records.size(), out.total, e.file, in.out_dir.empty() ? "DIR" : in.out_dir));
  size_t failed = 0, not_run = 0;
  for (const CaseRecord& r : out.records) failed += failed_case(r), not_run += r.not_run;
  double wall_total = 0.0;
  for (const RunSession& s : in.sessions) wall_total += s.wall_s;
  const RunSession last = in.sessions.empty() ? RunSession{} : in.sessions.back();
  add("| | |\n|---|---|\n");
  add(fmt::format("| experiment | `{}` (copy: [experiment.yaml](experiment.yaml)) |\n", e.file));
  add(fmt::format("| scenario | {} |\n", e.has_generator ? "random, from `generator:` (see the experiment file)"
                                                          : "`" + e.scenario_file + "`"));
  add(fmt::format("| mode | {} |\n", to_string(e.mode)));
  add(fmt::format("| cases | {} ({} recorded: {} ok, {} failed{}) |\n", out.total, out.records.size(),
                  out.records.size() - failed - not_run, failed,
                  not_run ? fmt::format(", {} not run", not_run) : std::string()));
  std::string seeds;
  if (e.seeds.size() > 6 && e.seeds.back() - e.seeds.front() + 1 == static_cast<int>(e.seeds.size()))
    seeds = fmt::format("{} to {}", e.seeds.front(), e.seeds.back());
  else
    for (int s : e.seeds) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  add(fmt::format("| Monte Carlo seeds | {} ({}); each case's seed is a hash of the experiment name, its seed and its generator values |\n",
                  seeds, e.seeds.size()));
  add(fmt::format("| cti | {} (commit {}) |\n", last.version, last.commit));
  add(fmt::format("| host | {} |\n", last.host));
  add(fmt::format("| date | {} (UTC){} |\n", last.finished,
                  in.sessions.size() > 1 ? fmt::format("; first session {}", in.sessions.front().started) : ""));
  add(fmt::format("| command | `{}` |\n", last.command));
  if (last.ranks > 1) {
    std::string per_rank;
    for (size_t r = 0; r < last.processes.size(); ++r)
      per_rank += fmt::format("{}{} ({} job{}{})", r ? ", " : "", last.processes[r].cases, last.processes[r].jobs,
                              last.processes[r].jobs == 1 ? "" : "s", last.processes[r].lost ? ", lost" : "");
    add(fmt::format("| jobs | {} per rank, {} MPI ranks{} |\n", last.jobs, last.ranks,
                    per_rank.empty() ? "" : "; cases run by rank 0, 1, ...: " + per_rank));
  }
  else
    add(fmt::format("| jobs | {} |\n", last.jobs));
  add(fmt::format("| wall time | {}{} |\n", fmt_duration(last.wall_s),
                  in.sessions.size() > 1 ? fmt::format(" (all {} sessions: {})", in.sessions.size(), fmt_duration(wall_total)) : ""));
  for (const RunSession& s : in.sessions)
    for (const std::string& n : s.notes) add(fmt::format("\nSession of {}: {}.\n", s.started, md_escape(n)));
  add("\nPer-case records: [runs.jsonl](runs.jsonl) (one JSON object per case) and [results.csv](results.csv).\n");
  if (out.orphans > 0)
    add(fmt::format("\n{} records in runs.jsonl belong to no case of the current experiment file (an earlier version of it); "
                    "they are kept but not tabulated.\n",
                    out.orphans));
  bool measured = false;
  for (const SweepAxis& a : e.sweep)
    for (size_t j = 0; j < a.keys.size(); ++j)
      for (const auto& p : a.points) measured |= a.keys[j] == "simulation.latency" && p[j].text.rfind("measured", 0) == 0;
  for (const FixedValue& f : e.fixed) measured |= f.key == "simulation.latency" && f.value.text.rfind("measured", 0) == 0;
  std::vector<std::string> wall_metrics;
  for (const std::string& m : e.metrics)
    if (const MetricInfo* info = find_metric(e.mode, m); info && info->wall_time) wall_metrics.push_back(m);
  if (!wall_metrics.empty() || measured) {
    std::string list;
    for (const std::string& m : wall_metrics) list += (list.empty() ? "" : ", ") + m;
    add(fmt::format("\nReproducibility: the same file gives the same numbers{}{}.\n",
                    list.empty() ? "" : " except the measured metrics (" + list + "), wall time and memory, which depend on the machine and its load",
                    measured ? "; with `simulation.latency: measured` the latency is the planner's wall time, so those cases' "
                               "metrics depend on it too"
                             : ""));
  }

  // ---- group table
  // Key columns (and the first `text_extra` extra ones) left-aligned, numbers right-aligned.
  auto group_header = [&](const std::vector<std::string>& extra, size_t text_extra = 0) {
    std::string h = "|", sep = "|";
    for (const std::string& k : e.group_by) h += " " + column_name(e, k) + " |", sep += "---|";
    for (size_t i = 0; i < extra.size(); ++i) h += " " + extra[i] + " |", sep += i < text_extra ? "---|" : "---:|";
    return h + "\n" + sep + "\n";
  };
  auto group_cells = [&](const Group& g) {
    std::string row = "|";
    for (const std::string& v : g.values) row += " " + md_escape(v) + " |";
    return row;
  };
  if (e.table_groups) {
    add(fmt::format("\n## Results by group\n\nEach cell: {} over the group's successful cases; (k/n) when only k of them "
                    "have the value.{}\n\n",
                    stat_name(e.statistic),
                    not_run ? " Not run: cases the planner declined because their search exceeds the limit it was given, "
                              "with the size of the searches they would have needed; they are not failures, and the "
                              "cells leave them out."
                            : ""));
    std::vector<std::string> cols{"cases", "failed"};
    if (not_run) cols.push_back("not run");
    for (const std::string& m : e.metrics) cols.push_back(m);
    add(group_header(cols));
    for (const Group& g : groups) {
      std::string row = group_cells(g);
      const size_t nfail = g.records.size() - g.ok.size() - g.not_run.size();
      row += fmt::format(" {} | {} |", g.records.size() == g.cases.size() ? std::to_string(g.cases.size())
                                                                             : fmt::format("{}/{}", g.records.size(), g.cases.size()),
                         nfail);
      if (not_run) row += " " + not_run_cell(g) + " |";
      for (const std::string& m : e.metrics) row += " " + stat_cell(metric_stat(g, m, e.statistic), e.statistic, g.ok.size()) + " |";
      add(row + "\n");
    }
  }

  // ---- vehicle table
  if (e.table_vehicles) {
    add(fmt::format("\n## Per vehicle\n\nEach cell: {} over the group's successful cases.\n\n", stat_name(e.statistic)));
    std::vector<std::string> cols{"vehicle"};
    for (const std::string& m : e.vehicle_metrics) cols.push_back(m);
    add(group_header(cols, 1));
    for (const Group& g : groups) {
      std::vector<std::string> ids;
      for (const CaseRecord* r : g.ok)
        for (const auto& [id, m] : r->vehicles)
          if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
      for (const std::string& id : ids) {
        std::string row = group_cells(g) + " " + md_escape(id) + " |";
        for (const std::string& m : e.vehicle_metrics) {
          std::vector<double> v;
          size_t of = 0;
          for (const CaseRecord* r : g.ok)
            for (const auto& [vid, vm] : r->vehicles)
              if (vid == id) {
                ++of;
                const auto it = vm.find(m);
                v.push_back(it == vm.end() ? kNaN : it->second);
              }
          row += " " + stat_cell(group_stat(v, e.statistic), e.statistic, of) + " |";
        }
        add(row + "\n");
      }
    }
  }

  // ---- versus the baseline
  if (e.versus) {
    const VersusSpec& vs = *e.versus;
    auto pair_key = [](const ExperimentCase& c) {
      std::string k;
      for (const auto& [pk, pv] : c.params) k += pk + "=" + pv.text + "\x1f";
      return k + std::to_string(c.mc_seed);
    };
    std::map<std::string, const CaseRecord*> base;
    for (const ExperimentCase& c : cases)
      if (c.formulation == vs.baseline && by_case[c.index]) base[pair_key(c)] = by_case[c.index];
    add(fmt::format("\n## Versus {}\n\nPer paired case (same parameters and seed): ratio = metric / {}'s; relative "
                    "difference = (metric - {}'s) / |{}'s|, in percent. Cells: {}; max |.| is the largest relative "
                    "difference in absolute value.\n\n",
                    vs.baseline, vs.baseline, vs.baseline, vs.baseline, stat_name(e.statistic)));
    std::vector<std::string> cols{"pairs"};
    for (const std::string& m : vs.ratio) cols.push_back(m + " ratio");
    for (const std::string& m : vs.relative_difference) cols.push_back(m + " rel. diff. %"), cols.push_back("max \\|.\\| %");
    add(group_header(cols));
    for (const Group& g : groups) {
      std::vector<std::pair<const CaseRecord*, const CaseRecord*>> pairs;
      size_t considered = 0;
      for (size_t ci : g.cases) {
        const ExperimentCase& c = cases[ci];
        if (c.formulation == vs.baseline) break;
        ++considered;
        const CaseRecord* r = by_case[ci];
        const auto it = base.find(pair_key(c));
        if (r && r->ok && it != base.end() && it->second->ok) pairs.emplace_back(r, it->second);
      }
      if (considered == 0) continue;
      std::string row = group_cells(g) + fmt::format(" {}/{} |", pairs.size(), considered);
      for (const std::string& m : vs.ratio) {
        std::vector<double> v;
        for (const auto& [r, b] : pairs) {
          const double x = metric_of(*r, m), y = metric_of(*b, m);
          v.push_back(y != 0.0 ? x / y : kNaN);
        }
        row += " " + stat_cell(group_stat(v, e.statistic), e.statistic, pairs.size()) + " |";
      }
      for (const std::string& m : vs.relative_difference) {
        std::vector<double> v;
        for (const auto& [r, b] : pairs) {
          const double x = metric_of(*r, m), y = metric_of(*b, m);
          v.push_back(y != 0.0 ? 100.0 * (x - y) / std::abs(y) : (x == y ? 0.0 : kNaN));
        }
        const GroupStat st = group_stat(v, e.statistic);
        row += " " + stat_cell(st, e.statistic, pairs.size()) + " |";
        row += " " + (st.n ? num(std::max(std::abs(st.min), std::abs(st.max))) : std::string("–")) + " |";
      }
      add(row + "\n");
    }
  }

  // ---- growth rates
  for (const GrowthSpec& gs : e.growth) {
    const size_t xi = std::find(e.group_by.begin(), e.group_by.end(), gs.x) - e.group_by.begin();
    add(fmt::format("\n## Growth with {}\n\nSlope b of log(metric) = a + b log({}), fitted by least squares over the groups' "
                    "{}s (b = 1: linear growth, 2: quadratic); in brackets the number of points.\n\n",
                    gs.x, gs.x, e.statistic == Statistic::MeanStd ? "mean" : "median"));
    std::vector<std::string> others;
    for (size_t i = 0; i < e.group_by.size(); ++i)
      if (i != xi) others.push_back(e.group_by[i]);
    std::string h = "|", sep = "|";
    for (const std::string& k : others) h += " " + column_name(e, k) + " |", sep += "---|";
    for (const std::string& m : gs.metrics) h += " " + m + " |", sep += "---:|";
    add(h + "\n" + sep + "\n");
    std::vector<std::vector<std::string>> rows;
    std::map<std::vector<std::string>, std::vector<const Group*>> by_row;
    for (const Group& g : groups) {
      std::vector<std::string> key;
      for (size_t i = 0; i < g.values.size(); ++i)
        if (i != xi) key.push_back(g.values[i]);
      if (!by_row.count(key)) rows.push_back(key);
      by_row[key].push_back(&g);
    }
    for (const auto& key : rows) {
      std::string row = "|";
      for (const std::string& v : key) row += " " + md_escape(v) + " |";
      for (const std::string& m : gs.metrics) {
        std::vector<double> xs, ys;
        for (const Group* g : by_row[key]) {
          xs.push_back(parse_number(g->values[xi]).value_or(0.0));  // growth keys are checked numeric
          ys.push_back(metric_stat(*g, m, e.statistic).center);
        }
        size_t points = 0;
        for (size_t i = 0; i < xs.size(); ++i) points += xs[i] > 0 && ys[i] > 0;
        const double b = loglog_slope(xs, ys);
        row += std::isfinite(b) ? fmt::format(" {:.2f} ({}) |", b, points) : std::string(" – |");
      }
      add(row + "\n");
    }
  }

  // ---- figures
  if (!e.figures.empty() || !e.case_figures.kinds.empty()) add("\n## Figures\n\n");
  for (const ChartSpec& spec : e.figures) {
    const std::string path = "figures/" + spec.name + ".svg";
    rep.charts.emplace_back(path, chart_svg(e, spec, groups));
    add(fmt::format("![{}]({})\n\n", spec.title.empty() ? spec.name : md_escape(spec.title), path));
  }
  if (!e.case_figures.kinds.empty()) {
    const std::vector<size_t> reps = representative_cases(e, cases);
    add(e.mode == ExperimentMode::Simulate
            ? "Case figures and mission replays (the first seed of each group; a replay is one HTML file that plays the flight in any browser):\n\n"
            : "Case figures (the first seed of each group):\n\n");
    const bool embed = reps.size() * e.case_figures.kinds.size() <= 12;
    for (size_t ci : reps) {
      const ExperimentCase& c = cases[ci];
      const CaseRecord* r = by_case[ci];
      std::string line = fmt::format("- {}:", md_escape(c.label()));
      if (!r) line += " not run yet";
      else if (!r->ok) line += " failed: " + md_escape(r->error);
      else {
        for (const std::string& kind : e.case_figures.kinds) line += fmt::format(" [{}]({})", kind, case_figure_path(e, c, kind));
        if (e.mode == ExperimentMode::Simulate) line += fmt::format(" [replay]({})", case_replay_path(e, c));
      }
      add(line + "\n");
      if (embed && r && r->ok) {
        add("\n");
        for (const std::string& kind : e.case_figures.kinds) add(fmt::format("  ![{} {}]({})\n", md_escape(c.label()), kind, case_figure_path(e, c, kind)));
        add("\n");
      }
    }
  }

  // ---- failures
  if (failed > 0) {
    add(fmt::format("\n## Failures ({} of {} recorded cases)\n\n| error | cases | first case |\n|---|---:|---|\n", failed,
                    out.records.size()));
    std::vector<std::string> order;
    std::map<std::string, std::pair<size_t, const CaseRecord*>> by_error;
    for (const CaseRecord& r : out.records) {
      if (!failed_case(r)) continue;
      if (!by_error.count(r.error)) order.push_back(r.error);
      auto& slot = by_error[r.error];
      if (slot.first++ == 0) slot.second = &r;
    }
    for (const std::string& err : order) {
      const auto& [count, first] = by_error[err];
      std::string label = first->formulation;
      for (const auto& [k, v] : first->params) label += fmt::format(", {}={}", k, v);
      label += fmt::format(", seed {}", first->mc_seed);
      std::string shown = err.size() > 300 ? err.substr(0, 300) + "..." : err;
      add(fmt::format("| {} | {} | `{}` {} |\n", md_escape(shown), count, first->id, md_escape(label)));
    }
  }

  // ---- not run
  if (not_run > 0) {
    const auto first = std::find_if(out.records.begin(), out.records.end(), [](const CaseRecord& r) { return r.not_run; });
    std::string label = first->formulation;
    for (const auto& [k, v] : first->params) label += fmt::format(", {}={}", k, v);
    add(fmt::format("\n## Not run ({} of {} recorded cases)\n\nTheir planner declined them before searching: the search "
                    "they need is larger than the limit the experiment gave it. The group table's `not run` column gives "
                    "how large. The first, `{}` {}, seed {}: {}\n",
                    not_run, out.records.size(), first->id, md_escape(label), first->mc_seed, md_escape(first->error)));
  }

  // ---- glossary
  add("\n## Metrics\n\n");
  std::set<std::string> listed;
  auto gloss = [&](const std::string& m, const std::vector<MetricInfo>& infos) {
    if (!listed.insert(m).second) return;
    for (const MetricInfo& info : infos)
      if (info.name == m) add(fmt::format("- `{}`: {}{}\n", m, info.gloss(), info.wall_time ? " (wall time)" : ""));
  };
  for (const std::string& m : e.metrics) gloss(m, case_metrics(e.mode));
  if (e.versus) {
    for (const std::string& m : e.versus->ratio) gloss(m, case_metrics(e.mode));
    for (const std::string& m : e.versus->relative_difference) gloss(m, case_metrics(e.mode));
  }
  for (const GrowthSpec& g : e.growth)
    for (const std::string& m : g.metrics) gloss(m, case_metrics(e.mode));
  for (const ChartSpec& c : e.figures) gloss(c.y, case_metrics(e.mode));
  if (e.table_vehicles) {
    add("\nPer vehicle:\n\n");
    listed.clear();
    for (const std::string& m : e.vehicle_metrics) gloss(m, vehicle_metrics(e.mode));
  }
  rep.summary_md = md;
  return rep;
}

void write_report(const ReportInput& in, const std::string& out_dir) {
  const Report rep = build_report(in);
  for (const auto& [path, svg] : rep.charts) write_file_atomic(out_dir + "/" + path, svg);
  write_file_atomic(out_dir + "/summary.md", rep.summary_md);
}

}  // namespace cti
