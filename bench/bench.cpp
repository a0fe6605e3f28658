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
      throw std::invalid_argument("unknown bench section '" + s + "' (frames, accuracy, interp, compile)");
  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec) throw BenchInputError("cannot create the output folder " + options.out_dir + ": " + ec.message());
  auto start = std::chrono::steady_clock::now();
  auto wants = [&](const char* s) { return std::find(sections.begin(), sections.end(), s) != sections.end(); };

  std::unique_ptr<gl::HeadlessContext> ctx;
  std::string renderer = "none (no GL section run)";
  if (wants("frames") || wants("accuracy")) {
    std::string error;
    ctx = gl::HeadlessContext::create(&error);
    if (!ctx) {
      progress << "sdfc: error: the frames and accuracy sections need OpenGL 4.1 through EGL: " << error << "\n";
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

  std::vector<std::string> plots;
  if (options.plots && !scripts.empty()) {
    if (!gnuplot_available()) {
      progress << "bench: gnuplot is not installed, so no plots were drawn (the .gp scripts are written; "
                  "scripts/install-deps.sh --with-bench installs it)\n";
    } else {
      for (const auto& gp : scripts) {
        std::filesystem::path path(gp);
        std::string cmd = "cd '" + path.parent_path().string() + "' && gnuplot '" + path.filename().string() + "'";
        if (std::system(cmd.c_str()) != 0) throw std::runtime_error("internal error: gnuplot failed on " + gp);
        std::string png = path.replace_extension(".png").string();
        plots.push_back(png);
      }
    }
  }
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  md += "Whole run: " + num(seconds, 3) + " s.\n";
  std::ofstream(options.out_dir + "/summary.md") << md;
  out << "bench: wrote " << options.out_dir << "/summary.md, the CSV files";
  if (!plots.empty()) out << " and " << plots.size() << " plots";
  out << " in " << num(seconds, 3) << " s\n";
  return 0;
}

}  // namespace sdfc::bench
