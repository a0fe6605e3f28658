#include "bench_support.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <thread>

namespace sdfc::bench {

Sample summarize(std::vector<double> values) {
  Sample s;
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  std::size_t n = values.size();
  s.median = n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  s.min = values.front();
  s.max = values.back();
  s.runs = static_cast<int>(n);
  return s;
}

Sample time_repeated(const std::function<void()>& once, int warmup, int min_runs, int max_runs, double budget_seconds) {
  using Clock = std::chrono::steady_clock;
  for (int i = 0; i < warmup; ++i) once();
  std::vector<double> t;
  double total = 0;
  while (static_cast<int>(t.size()) < max_runs && (static_cast<int>(t.size()) < min_runs || total < budget_seconds)) {
    auto a = Clock::now();
    once();
    double s = std::chrono::duration<double>(Clock::now() - a).count();
    t.push_back(s);
    total += s;
  }
  return summarize(std::move(t));
}

std::pair<Sample, Sample> time_interleaved(const std::function<void()>& a, const std::function<void()>& b, int warmup,
                                           int min_runs, int max_runs, double budget_seconds) {
  using Clock = std::chrono::steady_clock;
  for (int i = 0; i < warmup; ++i) {
    a();
    b();
  }
  std::vector<double> ta, tb;
  double total = 0;
  auto timed = [](const std::function<void()>& f) {
    auto start = Clock::now();
    f();
    return std::chrono::duration<double>(Clock::now() - start).count();
  };
  while (static_cast<int>(ta.size()) < max_runs && (static_cast<int>(ta.size()) < min_runs || total < budget_seconds)) {
    ta.push_back(timed(a));
    tb.push_back(timed(b));
    total += ta.back() + tb.back();
  }
  return {summarize(std::move(ta)), summarize(std::move(tb))};
}

std::vector<Sample> time_interleaved_all(const std::vector<std::function<void()>>& alternatives, int warmup, int min_runs,
                                         int max_runs, double budget_seconds) {
  using Clock = std::chrono::steady_clock;
  for (int i = 0; i < warmup; ++i)
    for (const auto& f : alternatives) f();
  std::vector<std::vector<double>> t(alternatives.size());
  double total = 0;
  int runs = 0;
  while (runs < max_runs && (runs < min_runs || total < budget_seconds)) {
    for (std::size_t k = 0; k < alternatives.size(); ++k) {
      auto start = Clock::now();
      alternatives[k]();
      t[k].push_back(std::chrono::duration<double>(Clock::now() - start).count());
      total += t[k].back();
    }
    ++runs;
  }
  std::vector<Sample> out;
  for (auto& v : t) out.push_back(summarize(std::move(v)));
  return out;
}

namespace {
// The system's reason for a failed write (a full disk, a missing folder), as the CLI says it.
std::string write_reason() { return errno ? std::strerror(errno) : "write error"; }
}  // namespace

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& header) : path_(path), columns_(header.size()) {
  std::ofstream f(path_, std::ios::trunc);
  if (!f) throw BenchInputError("cannot write " + path_ + ": " + write_reason());
  for (std::size_t i = 0; i < header.size(); ++i) f << (i ? "," : "") << header[i];
  f << "\n";
}

void CsvWriter::row(const std::vector<std::string>& cells) {
  if (cells.size() != columns_)
    throw std::logic_error("internal error: CSV row of " + std::to_string(cells.size()) + " cells for " +
                           std::to_string(columns_) + " columns in " + path_);
  for (const auto& c : cells)
    if (c.find_first_of(",\n\"") != std::string::npos)
      throw std::logic_error("internal error: CSV cell '" + c + "' for " + path_ + " holds a comma, quote or newline");
  std::ofstream f(path_, std::ios::app);
  for (std::size_t i = 0; i < cells.size(); ++i) f << (i ? "," : "") << cells[i];
  f << "\n";
  if (!f) throw BenchInputError("cannot write " + path_ + ": " + write_reason());
}

std::string num(double v, int significant) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::trunc);
  f << text;
  f.close();
  if (!f) throw BenchInputError("cannot write " + path + ": " + write_reason());
}

void Progress::step(const std::string& what) {
  ++index_;
  out_ << "[" << section_ << " " << index_ << "/" << total_ << "] " << what << " ... " << std::flush;
}

void Progress::done(const std::string& result) {
  double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  out_ << result << "  (" << num(elapsed, 3) << " s so far)\n" << std::flush;
}

Scene load_example(const BenchOptions& o, const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
  std::string path = o.examples_dir + "/" + name + ".json";
  DiagnosticSink sink(path);
  std::string bytes;
  nlohmann::json doc;
  Scene scene;
  if (!read_file_bytes(path, bytes, sink) || !read_scene_json(bytes, sink, doc))
    throw BenchInputError("cannot read the example " + path + ":\n" + sink.format_all());
  if (edit) edit(doc);
  if (!validate_scene(doc, sink, scene)) throw BenchInputError("the example " + path + " does not validate:\n" + sink.format_all());
  scene.file = path;
  return scene;
}

std::string machine_description() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(cpuinfo, line))
    if (line.rfind("model name", 0) == 0) {
      auto colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(colon + 2);
      break;
    }
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads";
}

const Param& balls_param(const Scene& balls, const char* name) {
  int i = balls.find_param(name);
  if (i < 0) throw BenchInputError(balls.file + " has no param \"" + name + "\" (the bench needs the bouncy balls example)");
  return balls.params[static_cast<std::size_t>(i)];
}

}  // namespace sdfc::bench
