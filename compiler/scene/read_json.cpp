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

// Tracks where the parser is, as a JSON pointer, so duplicate keys can be reported by location.
struct Frame {
  bool is_object;
  std::set<std::string> keys;
  std::string key;
  std::size_t index = 0;
};

// Builds the DOM through nlohmann's SAX interface. (Its callback parser rescans a parent array at
// the end of every child object, which is quadratic in array length: 200,000 children took seconds.)
// On the way it enforces the nesting limit before anything deep is built, and rejects duplicate keys.
class SceneSax : public nlohmann::json_sax<nlohmann::json> {
 public:
  using json = nlohmann::json;
  explicit SceneSax(json& root) : root_(root) {}

  enum class Stop { None, TooDeep, Duplicate, Syntax, NumberOverflow, NumberUnderflow };
  Stop stop = Stop::None;
  std::string duplicate_at;
  std::size_t error_byte = 0;
  std::string syntax_message;
  std::string overflow_at, overflow_token;  // for NumberOverflow and NumberUnderflow: the value's pointer and its text

  bool null() override { return scalar(nullptr); }
  bool boolean(bool v) override { return scalar(v); }
  bool number_integer(number_integer_t v) override { return scalar(v); }
  bool number_unsigned(number_unsigned_t v) override { return scalar(v); }
  // A number whose digits are not all zero but that reads as 0 (1e-400 is below every double) would
  // silently become 0: it is reported as an underflow, as a float field reports 1e-40.
  bool number_float(number_float_t v, const string_t& text) override {
    if (v == 0.0 && has_nonzero_digit(text)) {
      stop = Stop::NumberUnderflow;
      overflow_at = here();
      overflow_token = text;
      return false;
    }
    return scalar(v);
  }
  bool string(string_t& v) override { return scalar(std::move(v)); }
  bool binary(binary_t& v) override { return scalar(json::binary(std::move(v))); }

  bool start_object(std::size_t) override { return open(json::object(), true); }
  bool start_array(std::size_t) override { return open(json::array(), false); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }

  bool key(string_t& k) override {
    Frame& f = frames_.back();
    f.key = k;
    if (!f.keys.insert(k).second) {
      duplicate_at = here();
      stop = Stop::Duplicate;
      return false;
    }
    slot_ = &(*stack_.back())[k];
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token, const nlohmann::detail::exception& ex) override {
    if (ex.id == 406) {  // out_of_range.406: a number beyond a double, such as 1e400
      stop = Stop::NumberOverflow;
      overflow_at = here();
      overflow_token = last_token;
      error_byte = position;
      return false;
    }
    stop = Stop::Syntax;
    error_byte = position;
    syntax_message = ex.what();
    return false;
  }

 private:
  json& root_;
  std::vector<json*> stack_;
  std::vector<Frame> frames_;
  json* slot_ = nullptr;

  // Whether the significand (the text before any exponent) has a digit other than 0.
  static bool has_nonzero_digit(const string_t& text) {
    for (char c : text) {
      if (c == 'e' || c == 'E') break;
      if (c >= '1' && c <= '9') return true;
    }
    return false;
  }

  std::string here() const {
    std::string ptr;
    for (const auto& f : frames_) ptr = f.is_object ? pointer_join(ptr, f.key) : pointer_join(ptr, f.index);
    return ptr;
  }

  json* place(json&& v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    if (stack_.back()->is_array()) {
      stack_.back()->push_back(std::move(v));
      return &stack_.back()->back();
    }
    *slot_ = std::move(v);
    return slot_;
  }

  void finished_value() {
    if (!frames_.empty() && !frames_.back().is_object) ++frames_.back().index;
  }

  bool scalar(json&& v) {
    place(std::move(v));
    finished_value();
    return true;
  }

  bool open(json&& v, bool is_object) {
    if (frames_.size() >= kMaxJsonDepth) {
      stop = Stop::TooDeep;
      return false;
    }
    stack_.push_back(place(std::move(v)));
    frames_.push_back({is_object, {}, {}, 0});
    return true;
  }

  bool close() {
    stack_.pop_back();
    frames_.pop_back();
    finished_value();
    return true;
  }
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
  SceneSax sax(out);
  nlohmann::json::sax_parse(bytes, &sax, nlohmann::json::input_format_t::json, /*strict=*/true,
                            /*ignore_comments=*/false);
  switch (sax.stop) {
    case SceneSax::Stop::None: return true;
    case SceneSax::Stop::NumberOverflow:
      sink.error(sax.overflow_at.empty() ? "" : sax.overflow_at, "number " + sax.overflow_token + " is not a finite float",
                 "magnitudes up to 3.4028235e38");
      return false;
    case SceneSax::Stop::NumberUnderflow:
      sink.error(sax.overflow_at.empty() ? "" : sax.overflow_at,
                 "number " + sax.overflow_token + " underflows a float (it is not 0, but below every double)",
                 "0, or a magnitude of at least 1.17549435e-38");
      return false;
    case SceneSax::Stop::TooDeep:
      sink.error("", "the JSON nests deeper than " + std::to_string(kMaxJsonDepth) + " levels",
                 "nesting is limited to " + std::to_string(kMaxJsonDepth) + " levels; use named nodes to share structure");
      return false;
    case SceneSax::Stop::Duplicate:
      sink.error(sax.duplicate_at, "duplicate key", "each key may appear once in an object");
      return false;
    case SceneSax::Stop::Syntax: {
      std::string msg = sax.syntax_message;
      // nlohmann writes "[json.exception.parse_error.101] parse error at line L, column C: WHAT".
      if (auto col = msg.find("column "); col != std::string::npos) {
        if (auto colon = msg.find(": ", col); colon != std::string::npos) msg = msg.substr(colon + 2);
      }
      std::size_t offset = sax.error_byte > 0 ? sax.error_byte - 1 : 0;
      sink.error(line_col(bytes, offset), "invalid JSON: " + msg, "a scene is one JSON object (RFC 8259)");
      return false;
    }
  }
  return true;
}

}  // namespace sdfc
