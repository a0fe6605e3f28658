#pragma once
// What every command of the CLI shares: its errors (usage, write), argument parsing, output writing.
// The commands are in the other files of this folder (commands.h), the table and main() in main.cpp.
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "catalogue/bounds.h"
#include "gl/context.h"
#include "support/diagnostics.h"

namespace sdfc::cli {

// A malformed command line: exit 2, with "Run 'sdfc --help' for usage."
struct UsageError {
  std::string message;
};
int usage_error(const std::string& msg);

// A file (or standard output) that could not be written: exit 1 with the path and the system's
// reason, as for a scene that cannot be read (not exit 2: the command line was fine).
struct WriteError {
  std::string path, reason;
};
// strerror's text for `error`, or "write error" when the system gave none.
std::string system_reason(int error);
// "standard output" for "-", else the path.
std::string shown_path(const std::string& path);

// "-" is standard output. A write that fails, at once or when the buffer is flushed (a full disk,
// /dev/full), throws WriteError naming the path and the system's reason.
void write_file(const std::string& path, const void* data, std::size_t size);
// Standard output for what may pass stdio's buffer (the GLSL, the IR, a report): written and flushed
// at once, so that a failed write is caught with its own reason (main() flushes the rest at the end).
void print_out(const std::string& text);

struct Args {
  std::vector<std::string> positional;
  std::vector<std::pair<std::string, std::string>> options;  // name, value ("" for flags)
  bool has(const std::string& name) const {
    for (const auto& [n, v] : options)
      if (n == name) return true;
    return false;
  }
  std::string get(const std::string& name) const {
    for (const auto& [n, v] : options)
      if (n == name) return v;
    return "";
  }
};

// The arguments from argv[first]: `flags` take no value, `valued` take the next argument; "-o" is
// "--output"; anything strtod reads whole is a number, not an option. An unknown option is a
// UsageError with a did-you-mean.
Args parse_args(int argc, char** argv, int first, const std::vector<std::string>& flags, const std::vector<std::string>& valued);
// A whole-number option in [lo, hi] (UsageError otherwise), or `fallback` when not given.
std::size_t count_arg(const Args& a, const std::string& name, std::size_t fallback, std::size_t lo, std::size_t hi);

// Two outputs of one command to one file would leave only the one written last (and two to standard
// output would interleave): refused (UsageError) before anything is written. The main output (the
// first option) goes to standard output when not given, unless --dump-ir takes its place there.
void refuse_shared_outputs(const Args& a, const std::vector<std::string>& options);

// A box for --stats: "[x, y, z] to [x, y, z]" (inf where unbounded), "unbounded" or "empty".
std::string describe_bounds(const Bounds& b);
// Prints the sink's diagnostics to standard error and returns exit code 1.
int report(const DiagnosticSink& sink);
// The headless OpenGL context (EGL) of check, fuzz and render, or null after saying why (exit 4).
std::unique_ptr<gl::HeadlessContext> open_gl();

}  // namespace sdfc::cli
