#pragma once
// Diagnostics: every user-facing error carries a file, a location (JSON pointer, or line:column for
// syntax errors), one lower-case sentence saying what is wrong, and what is allowed.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sdfc {

// Process exit codes, documented in --help and spec/diagnostics.md.
enum ExitCode : int { kExitOk = 0, kExitBadInput = 1, kExitBadUsage = 2, kExitInternal = 3 };

enum class Severity { Error, Warning, Note };

struct Diagnostic {
  Severity severity = Severity::Error;
  std::string file;
  std::string location;  // a JSON pointer ("/nodes/ball/radius"), or "LINE:COL"
  std::string message;   // what is wrong
  std::string allowed;   // what is allowed; may be empty
  std::string format() const;
};

// Collects diagnostics up to a limit, so one run reports every error in a file.
class DiagnosticSink {
 public:
  static constexpr std::size_t kMaxErrors = 50;
  explicit DiagnosticSink(std::string file) : file_(std::move(file)) {}

  void error(std::string location, std::string message, std::string allowed = {});
  void warning(std::string location, std::string message, std::string allowed = {});
  bool has_errors() const { return error_count_ > 0; }
  bool full() const { return error_count_ >= kMaxErrors; }
  std::size_t error_count() const { return error_count_; }
  const std::vector<Diagnostic>& all() const { return diags_; }
  const std::string& file() const { return file_; }
  std::string format_all() const;

 private:
  std::string file_;
  std::vector<Diagnostic> diags_;
  std::size_t error_count_ = 0;
  bool truncated_ = false;
};

// Thrown when the compiler itself is wrong (a bug, never the user's input): exit code 3.
class InternalError : public std::runtime_error {
 public:
  explicit InternalError(const std::string& what) : std::runtime_error("internal error: " + what) {}
};

// Thrown to stop work once a sink holds errors; the sink has the details.
struct InputRejected {};

// Appends a JSON-pointer reference token, escaping '~' and '/' as RFC 6901 requires.
std::string pointer_join(std::string_view base, std::string_view token);
std::string pointer_join(std::string_view base, std::size_t index);

// The shortest candidate that `word` begins (from two letters on: "pos" for "position"), else the
// candidate closest to `word` by edit distance, or "" when none is close enough to suggest.
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace sdfc
