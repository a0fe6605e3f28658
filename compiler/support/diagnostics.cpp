#include "support/diagnostics.h"

#include <algorithm>

namespace sdfc {

std::string Diagnostic::format() const {
  std::string out = file;
  if (!location.empty()) out += ":" + location;
  switch (severity) {
    case Severity::Error: out += ": error: "; break;
    case Severity::Warning: out += ": warning: "; break;
    case Severity::Note: out += ": note: "; break;
  }
  out += message;
  if (!allowed.empty()) out += " (" + allowed + ")";
  return out;
}

void DiagnosticSink::error(std::string location, std::string message, std::string allowed) {
  if (full()) {
    truncated_ = true;
    return;
  }
  diags_.push_back({Severity::Error, file_, std::move(location), std::move(message), std::move(allowed)});
  ++error_count_;
}

void DiagnosticSink::warning(std::string location, std::string message, std::string allowed) {
  diags_.push_back({Severity::Warning, file_, std::move(location), std::move(message), std::move(allowed)});
}

std::string DiagnosticSink::format_all() const {
  std::string out;
  for (const auto& d : diags_) out += d.format() + "\n";
  if (truncated_)
    out += file_ + ": note: stopped after " + std::to_string(kMaxErrors) + " errors\n";
  return out;
}

std::string pointer_join(std::string_view base, std::string_view token) {
  std::string out(base);
  out += '/';
  for (char c : token) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string pointer_join(std::string_view base, std::size_t index) {
  return std::string(base) + "/" + std::to_string(index);
}

static std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  // A word that begins a candidate is most likely that candidate cut short ("pos" for "position",
  // nearer "fov" by edits): the shortest such candidate wins, from two letters on.
  std::string prefix_of;
  if (word.size() >= 2)
    for (const auto& c : candidates)
      if (c.size() > word.size() && c.compare(0, word.size(), word) == 0 && (prefix_of.empty() || c.size() < prefix_of.size()))
        prefix_of = c;
  if (!prefix_of.empty()) return prefix_of;
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    if (c == word) continue;  // never the name itself: it is there, so something else is wrong
    std::size_t d = edit_distance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

}  // namespace sdfc
