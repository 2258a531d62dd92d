#include "experiments/report/markdown_cells.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include <fmt/format.h>

namespace cti::report {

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

std::string stat_name(Statistic s) {
  return s == Statistic::MeanStd ? "mean ± standard deviation" : "median [first quartile, third quartile]";
}

std::string column_name(const Experiment& e, const std::string& key) {
  const auto leaf = [](const std::string& k) {
    const size_t d = k.find_last_of('.');
    return d == std::string::npos ? k : k.substr(d + 1);
  };
  int same = 0;
  for (const std::string& k : e.group_by) same += leaf(k) == leaf(key);
  return same > 1 ? key : leaf(key);
}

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

std::string group_header(const Experiment& e, const std::vector<std::string>& extra, size_t text_extra) {
  std::string h = "|", sep = "|";
  for (const std::string& k : e.group_by) h += " " + column_name(e, k) + " |", sep += "---|";
  for (size_t i = 0; i < extra.size(); ++i) h += " " + extra[i] + " |", sep += i < text_extra ? "---|" : "---:|";
  return h + "\n" + sep + "\n";
}

std::string group_cells(const Group& g) {
  std::string row = "|";
  for (const std::string& v : g.values) row += " " + md_escape(v) + " |";
  return row;
}

}  // namespace cti::report
