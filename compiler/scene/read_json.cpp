// Bytes → JSON, with the checks nlohmann-json does not make on its own: a size limit, UTF-8 with a
// location, a nesting limit (deep input would overflow the stack when copied), and duplicate keys
// (nlohmann keeps the last one silently, which would silently change a scene).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include "scene/scene.h"

namespace sdfc {

namespace {

std::string line_col(const std::string& bytes, std::size_t offset) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < offset && i < bytes.size(); ++i) {
    if (bytes[i] == '\n') {
      ++line;
      col = 1;
    } else if ((static_cast<unsigned char>(bytes[i]) & 0xC0) != 0x80) {
      ++col;  // count characters, not continuation bytes
    }
  }
  return std::to_string(line) + ":" + std::to_string(col);
}

// Offset of the first byte that breaks UTF-8, or npos.
std::size_t first_invalid_utf8(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    unsigned char c = static_cast<unsigned char>(s[i]);
    std::size_t len;
    std::uint32_t cp;
    if (c < 0x80) { ++i; continue; }
    if ((c & 0xE0) == 0xC0) { len = 2; cp = c & 0x1F; }
    else if ((c & 0xF0) == 0xE0) { len = 3; cp = c & 0x0F; }
    else if ((c & 0xF8) == 0xF0) { len = 4; cp = c & 0x07; }
    else return i;
    if (i + len > s.size()) return i;
    for (std::size_t k = 1; k < len; ++k) {
      unsigned char cc = static_cast<unsigned char>(s[i + k]);
      if ((cc & 0xC0) != 0x80) return i;
      cp = (cp << 6) | (cc & 0x3F);
    }
    // Overlong forms, surrogates and code points past U+10FFFF are not UTF-8.
    if ((len == 2 && cp < 0x80) || (len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000) ||
        (cp >= 0xD800 && cp <= 0xDFFF) || cp > 0x10FFFF)
      return i;
    i += len;
  }
  return std::string::npos;
}

struct TooDeep {};

// Tracks where the parser is, as a JSON pointer, so duplicate keys can be reported by location.
struct Frame {
  bool is_object;
  std::set<std::string> keys;
  std::string key;
  std::size_t index = 0;
};

}  // namespace

bool read_file_bytes(const std::string& path, std::string& out, DiagnosticSink& sink) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    sink.error("", "is a directory", "give the path of a scene file");
    return false;
  }
  // "-" is standard input; pipes and /dev/stdin cannot seek, so read in chunks up to the limit.
  std::ifstream file;
  std::istream* in = &std::cin;
  if (path != "-") {
    file.open(path, std::ios::binary);
    if (!file) {
      sink.error("", "cannot open the file", "give the path of a readable scene file");
      return false;
    }
    in = &file;
  }
  out.clear();
  char buf[1 << 16];
  while (*in) {
    in->read(buf, sizeof buf);
    out.append(buf, static_cast<std::size_t>(in->gcount()));
    if (out.size() > kMaxFileBytes) {
      sink.error("", "the file is larger than " + std::to_string(kMaxFileBytes) + " bytes",
                 "scene files are limited to " + std::to_string(kMaxFileBytes) + " bytes");
      return false;
    }
  }
  if (in->bad()) {
    sink.error("", "cannot read the file", "give a readable regular file");
    return false;
  }
  return true;
}

bool read_scene_json(const std::string& bytes, DiagnosticSink& sink, nlohmann::json& out) {
  if (bytes.find_first_not_of(" \t\r\n") == std::string::npos) {
    sink.error("", "the file is empty", "a scene is a JSON object such as {\"version\": 1, \"root\": ...}");
    return false;
  }
  if (std::size_t bad = first_invalid_utf8(bytes); bad != std::string::npos) {
    sink.error(line_col(bytes, bad), "the file is not valid UTF-8 (byte offset " + std::to_string(bad) + ")",
               "scene files are UTF-8 text");
    return false;
  }
  std::vector<Frame> frames;
  std::string duplicate_at;
  auto here = [&frames]() {
    std::string ptr;
    for (const auto& f : frames) ptr = f.is_object ? pointer_join(ptr, f.key) : pointer_join(ptr, f.index);
    return ptr;
  };
  auto finish_value = [&frames]() {
    if (!frames.empty() && !frames.back().is_object) ++frames.back().index;
  };
  using E = nlohmann::json::parse_event_t;
  nlohmann::json::parser_callback_t cb = [&](int depth, E event, nlohmann::json& parsed) -> bool {
    if (static_cast<std::size_t>(depth) > kMaxJsonDepth) throw TooDeep{};
    switch (event) {
      case E::object_start: frames.push_back({true, {}, {}, 0}); break;
      case E::array_start: frames.push_back({false, {}, {}, 0}); break;
      case E::key: {
        std::string k = parsed.get<std::string>();
        frames.back().key = k;
        if (!frames.back().keys.insert(k).second && duplicate_at.empty()) duplicate_at = here();
        break;
      }
      case E::object_end:
      case E::array_end:
        frames.pop_back();
        finish_value();
        break;
      case E::value: finish_value(); break;
    }
    return true;
  };
  try {
    out = nlohmann::json::parse(bytes, cb, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const TooDeep&) {
    sink.error("", "the JSON nests deeper than " + std::to_string(kMaxJsonDepth) + " levels",
               "nesting is limited to " + std::to_string(kMaxJsonDepth) + " levels; use named nodes to share structure");
    return false;
  } catch (const nlohmann::json::parse_error& e) {
    std::string msg = e.what();
    // nlohmann writes "[json.exception.parse_error.101] parse error at line L, column C: WHAT".
    if (auto col = msg.find("column "); col != std::string::npos) {
      if (auto colon = msg.find(": ", col); colon != std::string::npos) msg = msg.substr(colon + 2);
    }
    std::size_t offset = e.byte > 0 ? e.byte - 1 : 0;
    sink.error(line_col(bytes, offset), "invalid JSON: " + msg, "a scene is one JSON object (RFC 8259)");
    return false;
  }
  if (!duplicate_at.empty()) {
    sink.error(duplicate_at, "duplicate key", "each key may appear once in an object");
    return false;
  }
  return true;
}

}  // namespace sdfc
