#pragma once
// The interactive viewer behind `sdfc view SCENE`: a window that raymarches the compiled full shader,
// a Dear ImGui panel over it (params, march settings, render mode, effects, frame times), an orbit
// and fly camera, and hot reload of the scene file. The CLI and sdfc_viewer_demo are thin fronts.
#include <string>

namespace sdfc::viewer {

struct ViewerOptions {
  std::string scene_path;
  int width = 900, height = 900;
  int frames = 0;               // > 0: exit after this many frames (for tests); 0: run until closed
  std::string screenshot_path;  // non-empty: save the last frame as PNG here
  bool stats = false;           // print frame times and scene changes to stdout once per second
  bool hide_panels = false;     // start with the panels hidden (the H key shows and hides them)
};

// Opens the window and runs until it is closed (or `frames` frames). Returns a process exit code:
// 0 ok; 1 the initial scene is invalid (diagnostics on stderr) or the screenshot cannot be written;
// 2 bad options (a size below 1, negative frames); 3 the compiler or the GL driver rejected the
// generated shader (an internal error, as in the CLI); 4 no window or no OpenGL 4.1 core context.
// Later edits of the scene file never end the run: an invalid one keeps the last good scene.
int run_viewer(const ViewerOptions& options);

}  // namespace sdfc::viewer
