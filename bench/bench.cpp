#include "bench.h"

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "sections.h"

namespace sdfc::bench {

namespace {

// A path as one word for /bin/sh: inside single quotes, each ' written as '\''.
std::string shell_quoted(const std::string& text) {
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

bool gnuplot_available() { return std::system("gnuplot --version >/dev/null 2>&1") == 0; }

std::string today() {
  std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  return buf;
}

}  // namespace

int run_bench(const BenchOptions& options, std::ostream& out, std::ostream& progress) {
  std::vector<std::string> sections = options.sections.empty() ? kSections : options.sections;
  for (const auto& s : sections)
    if (std::find(kSections.begin(), kSections.end(), s) == kSections.end())
      throw std::invalid_argument("unknown bench section '" + s + "'");  // the CLI lists kSections
  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec) throw BenchInputError("cannot create the output folder " + options.out_dir + ": " + ec.message());
  auto start = std::chrono::steady_clock::now();
  auto wants = [&](const char* s) { return std::find(sections.begin(), sections.end(), s) != sections.end(); };

  std::unique_ptr<gl::HeadlessContext> ctx;
  std::string renderer = "none (no GL section run)";
  if (wants("frames") || wants("accuracy") || wants("culling")) {
    std::string error;
    ctx = gl::HeadlessContext::create(&error);
    if (!ctx) {
      progress << "sdfc: error: the frames, accuracy and culling sections need OpenGL 4.1 through EGL: " << error << "\n";
      return 4;
    }
    renderer = ctx->renderer() + ", OpenGL " + ctx->version();
  }

  std::string md = "# sdfc bench" + std::string(options.quick ? " --quick" : "") + "\n\n" + "Run " + today() + " on " +
                   machine_description() + "; renderer " + renderer + ".\n\n" +
                   (options.command_line.empty() ? "" : "Command: `" + options.command_line + "`.\n\n");
  std::vector<std::string> scripts;
  auto add = [&](const char* title, const SectionReport& r) {
    md += std::string("## ") + title + "\n\n" + r.markdown;
    scripts.insert(scripts.end(), r.gnuplot_scripts.begin(), r.gnuplot_scripts.end());
  };
  if (wants("frames")) add("Frame time against scene size", run_frames(options, *ctx, progress));
  if (wants("accuracy")) add("Accuracy against time", run_accuracy(options, *ctx, progress));
  if (wants("interp")) add("Interpreter throughput", run_interp(options, progress));
  if (wants("compile")) add("Compile time against graph size", run_compile(options, progress));
  if (wants("culling")) add("Culling: the city and the balls, culled and unculled", run_culling(options, *ctx, progress));
  if (wants("physics")) add("Physics on the scene: step time against ball count", run_physics(options, progress));

  // The measurements are written before anything can go wrong with plotting: a missing or failing
  // gnuplot costs the plots (with a warning), never the run.
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  md += "Whole run: " + num(seconds, 3) + " s.\n";
  write_text_file(options.out_dir + "/summary.md", md);
  int plots = 0;
  if (options.plots && !scripts.empty()) {
    if (!gnuplot_available()) {
      progress << "bench: warning: gnuplot is not installed, so no plots were drawn (the .gp scripts are written; "
                  "scripts/install-deps.sh --with-bench installs it)\n";
    } else {
      for (const auto& gp : scripts) {
        std::filesystem::path path(gp);
        std::string cmd = "cd " + shell_quoted(path.parent_path().string()) + " && gnuplot " + shell_quoted(path.filename().string());
        if (std::system(cmd.c_str()) == 0)
          ++plots;
        else
          progress << "bench: warning: gnuplot failed on " << gp << "; its data is in the CSV files\n";
      }
    }
  }
  out << "bench: wrote " << options.out_dir << "/summary.md, the CSV files";
  if (plots) out << " and " << plots << " plots";
  out << " in " << num(seconds, 3) << " s\n";
  return 0;
}

}  // namespace sdfc::bench
