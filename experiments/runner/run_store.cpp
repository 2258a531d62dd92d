#include "experiments/runner/run_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "core/model/input_error.hpp"
#include "experiments/records/csv.hpp"
#include "experiments/records/output_files.hpp"
#include "experiments/records/run_record_json.hpp"
#include "experiments/runner/case_paths.hpp"
#include "experiments/runner/metrics.hpp"

namespace cti {

namespace fs = std::filesystem;

namespace {

std::string csv_number(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : ""; }

// A file's bytes; "" when it cannot be read.
std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::string results_csv_header(const Experiment& e) {
  std::string h = "case,status,formulation";
  for (const std::string& k : e.sweep_keys()) h += "," + csv_field(k);
  h += ",mc_seed,seed,wall_s";
  for (const MetricInfo& m : case_metrics(e.mode)) h += "," + m.name;
  return h + ",error\n";
}

std::string record_to_csv_line(const Experiment& e, const CaseRecord& r) {
  std::string line =
      fmt::format("{},{},{}", r.id, r.ok ? "ok" : r.not_run ? "not_run" : "failed", csv_field(r.formulation));
  for (const std::string& k : e.sweep_keys()) {
    std::string v;
    for (const auto& [pk, pv] : r.params)
      if (pk == k) v = pv;
    line += "," + csv_field(v);
  }
  line += fmt::format(",{},{},{:.3f}", r.mc_seed, r.seed, r.wall_s);
  for (const MetricInfo& m : case_metrics(e.mode)) {
    const auto it = r.metrics.find(m.name);
    line += "," + (it == r.metrics.end() ? std::string() : csv_number(it->second));
  }
  return line + "," + csv_field(r.error) + "\n";
}

RunsFile read_runs_file(const std::string& path) {
  RunsFile out;
  const std::string text = read_text(path);
  size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    ++line_no;
    const size_t nl = text.find('\n', pos);
    const bool last = nl == std::string::npos || nl + 1 == text.size();
    const std::string line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    if (nl == std::string::npos) {  // an interrupted write
      out.partial_tail = true;
      break;
    }
    if (!line.empty()) {
      try {
        out.records.push_back(record_from_json(line));
      } catch (const std::invalid_argument& ex) {
        if (last) {
          out.partial_tail = true;
          break;
        }
        throw InputError(path, line_no, "", fmt::format("not a case record ({}); the file is damaged", ex.what()));
      }
    }
    pos = nl + 1;
    out.valid_bytes = pos;
  }
  return out;
}

void write_case_files(const std::string& out_dir, const CaseOutput& output) {
  for (const auto& [path, content] : output.files) write_file_atomic(out_dir + "/" + path, content);
}

std::string runs_file_path(const std::string& out_dir) { return out_dir + "/runs.jsonl"; }
std::string results_csv_path(const std::string& out_dir) { return out_dir + "/results.csv"; }
std::string experiment_copy_path(const std::string& out_dir) { return out_dir + "/experiment.yaml"; }

void remove_run_temporaries(const std::string& out_dir) {
  remove_stale_temporaries(out_dir);
  remove_stale_temporaries(out_dir + "/figures");
  std::error_code ec;
  for (fs::directory_iterator it(out_dir + "/cases", ec), end; !ec && it != end; it.increment(ec))
    if (it->is_directory(ec)) remove_stale_temporaries(it->path().string());
}

bool holds_run(const std::string& out_dir) {
  const std::string runs_path = runs_file_path(out_dir);
  std::error_code ec;
  return fs::exists(runs_path) && fs::file_size(runs_path, ec) > 0;
}

void remove_run_results(const std::string& out_dir) {
  std::error_code ec;
  for (const char* name : {"runs.jsonl", "results.csv", "summary.md", "manifest.json", "experiment.yaml",
                           "experiment.previous.yaml"})
    fs::remove(out_dir + "/" + name, ec);
  if (fs::is_directory(out_dir + "/figures"))
    for (const auto& entry : fs::directory_iterator(out_dir + "/figures"))
      if (entry.path().extension() == ".svg" || entry.path().extension() == ".png" || entry.path().extension() == ".pdf")
        fs::remove(entry.path(), ec);
  if (fs::is_directory(out_dir + "/cases"))
    for (const auto& entry : fs::directory_iterator(out_dir + "/cases"))
      if (entry.is_directory())
        for (const std::string& name : case_flight_file_names()) fs::remove(entry.path() / name, ec);
}

EarlierRun read_earlier_run(const std::string& out_dir, const std::string& experiment_text) {
  EarlierRun out;
  const std::string runs_path = runs_file_path(out_dir);
  if (!fs::exists(runs_path)) return out;
  RunsFile rf = read_runs_file(runs_path);
  if (rf.partial_tail) {
    std::error_code ec;
    fs::resize_file(runs_path, rf.valid_bytes, ec);
    if (ec) throw std::runtime_error(fmt::format("cannot truncate {}: {}", runs_path, ec.message()));
    out.dropped_partial_line = true;
  }
  out.records = std::move(rf.records);
  const std::string old_copy = read_text(experiment_copy_path(out_dir));
  if (!old_copy.empty() && old_copy != experiment_text) {
    out.experiment_changed = true;
    write_file_atomic(out_dir + "/experiment.previous.yaml", old_copy);
  }
  return out;
}

void write_results_csv(const std::string& out_dir, const Experiment& e, const std::vector<std::optional<CaseRecord>>& done) {
  std::string csv = results_csv_header(e);
  for (const auto& r : done)
    if (r) csv += record_to_csv_line(e, *r);
  write_file_atomic(results_csv_path(out_dir), csv);
}

AppendFile::AppendFile(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(fmt::format("cannot open {} for appending: {}", path, std::strerror(errno)));
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

void AppendFile::append(const std::string& line) {
  size_t off = 0;
  while (off < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + off, line.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(fmt::format("cannot write {}: {}", path_, std::strerror(errno)));
    }
    off += static_cast<size_t>(n);
  }
}

}  // namespace cti
