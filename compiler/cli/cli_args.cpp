#include "cli/cli_args.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "support/float_format.h"

namespace sdfc::cli {

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "sdfc: error: %s\nRun 'sdfc --help' for usage.\n", msg.c_str());
  return kExitBadUsage;
}


std::string system_reason(int error) { return error ? std::strerror(error) : "write error"; }

std::string shown_path(const std::string& path) { return path == "-" ? "standard output" : path; }

void write_file(const std::string& path, const void* data, std::size_t size) {
  errno = 0;
  if (path == "-") {
    std::fwrite(data, 1, size, stdout);
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) throw WriteError{shown_path(path), system_reason(errno)};
    return;
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw WriteError{path, system_reason(errno)};
  const bool written = std::fwrite(data, 1, size, f) == size && std::fflush(f) == 0;
  const int error = errno;
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) throw WriteError{path, system_reason(written ? errno : error)};
}

void print_out(const std::string& text) { write_file("-", text.data(), text.size()); }


Args parse_args(int argc, char** argv, int first, const std::vector<std::string>& flags,
                const std::vector<std::string>& valued) {
  Args a;
  for (int i = first; i < argc; ++i) {
    std::string s = argv[i];
    if (s == "-o") s = "--output";
    // Anything strtod reads whole is a (negative) number, not an option: "-1", "-.5", "-inf", "-nan".
    char* end = nullptr;
    std::strtod(s.c_str(), &end);
    const bool number = end != s.c_str() && *end == '\0';
    if (s.size() > 1 && s[0] == '-' && !number) {
      if (std::find(flags.begin(), flags.end(), s) != flags.end()) {
        a.options.push_back({s, ""});
      } else if (std::find(valued.begin(), valued.end(), s) != valued.end()) {
        if (i + 1 >= argc) throw UsageError{s + " needs a value"};
        a.options.push_back({s, argv[++i]});
      } else {
        std::vector<std::string> all = flags;
        all.insert(all.end(), valued.begin(), valued.end());
        std::string hint = did_you_mean(s, all);
        throw UsageError{"unknown option " + s + (hint.empty() ? "" : "; did you mean " + hint + "?")};
      }
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

void refuse_shared_outputs(const Args& a, const std::vector<std::string>& options) {
  std::vector<std::pair<std::string, std::string>> seen;  // option, file (canonical where it can be)
  if (a.has("--dump-ir")) seen.push_back({"--dump-ir", "-"});  // the IR goes to standard output
  for (const auto& option : options) {
    // The main output goes to standard output by default, unless --dump-ir takes its place there.
    if (!a.has(option) && (option != options.front() || a.has("--dump-ir"))) continue;
    const std::string given = a.has(option) ? a.get(option) : "-";
    std::error_code ec;
    std::string file = given == "-" ? given : std::filesystem::weakly_canonical(given, ec).string();
    if (ec || file.empty()) file = given;
    for (const auto& [other, other_file] : seen)
      if (other_file == file)
        throw UsageError{(a.has(other) || other == "--dump-ir" ? other : other + " (standard output, when not given)") + " and " + option +
                         " both write to " + (given == "-" ? "standard output" : "'" + given + "'") +
                         ": give each output a file of its own"};
    seen.push_back({option, file});
  }
}

std::string describe_bounds(const Bounds& b) {
  if (b.empty) return "empty (the scene is nowhere)";
  if (!b.any_side()) return "unbounded";
  auto side = [](double v) { return std::isfinite(v) ? shortest_double(v) : std::string(v < 0 ? "-inf" : "inf"); };
  std::string s = "[" + side(b.lo[0]) + ", " + side(b.lo[1]) + ", " + side(b.lo[2]) + "] to [" + side(b.hi[0]) + ", " +
                  side(b.hi[1]) + ", " + side(b.hi[2]) + "]";
  if (b.growth != 1) s += " (growth " + shortest_double(b.growth) + ")";
  return s;
}

int report(const DiagnosticSink& sink) {
  std::fputs(sink.format_all().c_str(), stderr);
  return kExitBadInput;
}

std::size_t count_arg(const Args& a, const std::string& name, std::size_t fallback, std::size_t lo, std::size_t hi) {
  if (!a.has(name)) return fallback;
  const std::string v = a.get(name);
  char* end = nullptr;
  unsigned long long n = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || v[0] == '-' || n < lo || n > hi)
    throw UsageError{name + " takes a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got '" + v + "'"};
  return static_cast<std::size_t>(n);
}

std::unique_ptr<gl::HeadlessContext> open_gl() {
  std::string why;
  auto ctx = gl::HeadlessContext::create(&why);
  if (!ctx) std::fprintf(stderr, "sdfc: cannot create a headless OpenGL context: %s\n", why.c_str());
  return ctx;
}

}  // namespace sdfc::cli
