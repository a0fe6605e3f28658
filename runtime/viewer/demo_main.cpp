// sdfc_viewer_demo: the viewer on its own, for trying it (and testing it) before the CLI fronts it as
// `sdfc view`.
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "viewer/viewer.h"

namespace {

int usage(const char* why) {
  std::fprintf(stderr,
               "sdfc_viewer_demo: %s\n"
               "usage: sdfc_viewer_demo SCENE [--frames N] [--screenshot FILE] [--width W] [--height H] [--stats] [--no-panel]\n",
               why);
  return 2;
}

bool parse_int(const char* text, int lo, int hi, int& out) {
  char* end = nullptr;
  long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || v < lo || v > hi) return false;
  out = static_cast<int>(v);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  sdfc::viewer::ViewerOptions o;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    bool has_value = i + 1 < argc;
    if (a == "--stats") {
      o.stats = true;
    } else if (a == "--no-panel") {
      o.hide_panels = true;
    } else if (a == "--frames" || a == "--width" || a == "--height") {
      bool frames = a == "--frames";
      int lo = frames ? 0 : 1, hi = frames ? std::numeric_limits<int>::max() : 16384;
      int& slot = frames ? o.frames : a == "--width" ? o.width : o.height;
      if (!has_value || !parse_int(argv[++i], lo, hi, slot))
        return usage((a + " needs a whole number from " + std::to_string(lo) + " to " + std::to_string(hi)).c_str());
    } else if (a == "--screenshot") {
      if (!has_value) return usage("--screenshot needs a file name");
      o.screenshot_path = argv[++i];
    } else if (a.size() > 1 && a[0] == '-') {
      return usage(("unknown option " + a).c_str());
    } else if (o.scene_path.empty()) {
      o.scene_path = a;
    } else {
      return usage("more than one scene given");
    }
  }
  if (o.scene_path.empty()) return usage("no scene given");
  return sdfc::viewer::run_viewer(o);
}
