// The window, the panel and the frame loop. Everything that can be decided without GL (loading,
// reloading, compiling with the panel's values) lives in scene_state.cpp; this file only feeds it
// input and draws.
#include "viewer/viewer.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>
#include <vector>

#include <epoxy/gl.h>  // before GLFW, which then includes no GL header of its own
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <stb/stb_image_write.h>

#include "physics/shader_state.h"
#include "physics/world.h"
#include "viewer/camera.h"
#include "viewer/scene_state.h"
#include "viewer/screen_program.h"

namespace sdfc::viewer {

namespace {

constexpr int kExitNoWindow = 4;
constexpr std::size_t kGraphFrames = 120;
constexpr auto kPollInterval = std::chrono::milliseconds(250);

std::string glfw_error;  // the last message GLFW reported, for the "no window" diagnostic

void on_glfw_error(int, const char* description) { glfw_error = description ? description : "unknown GLFW error"; }

// Everything with a GL or GLFW lifetime, torn down in reverse order whichever way run() returns.
struct Window {
  GLFWwindow* handle = nullptr;
  bool glfw_ready = false, imgui_context = false, imgui_glfw = false, imgui_gl = false;
  std::unique_ptr<ScreenProgram> program;  // must go while the context is still current
  ~Window() {
    program.reset();
    if (imgui_gl) ImGui_ImplOpenGL3_Shutdown();
    if (imgui_glfw) ImGui_ImplGlfw_Shutdown();
    if (imgui_context) ImGui::DestroyContext();
    if (handle) glfwDestroyWindow(handle);
    if (glfw_ready) glfwTerminate();
  }
};

struct InputState {
  bool orbiting = false;  // a left drag that began over the scene, not over the panel
  bool reset_down = false;
  bool hide_down = false;
  bool panels_hidden = false;  // H: the panels out of the way (a clean screenshot); the errors stay
};

void handle_input(GLFWwindow* window, InputState& in, OrbitCamera& camera, const OrbitCamera& home, double dt) {
  const ImGuiIO& io = ImGui::GetIO();
  if (!io.WantCaptureMouse) {
    if (io.MouseClicked[0]) in.orbiting = true;
    if (io.MouseWheel != 0.0f) camera.zoom(io.MouseWheel);
  }
  if (!io.MouseDown[0]) in.orbiting = false;
  if (in.orbiting) camera.orbit(-0.006 * io.MouseDelta.x, 0.006 * io.MouseDelta.y);

  bool reset = false;
  if (!io.WantCaptureKeyboard) {
    auto down = [window](int key) { return glfwGetKey(window, key) == GLFW_PRESS ? 1.0 : 0.0; };
    // Speed in units of the orbit distance, so that a scene of any size crosses the view in seconds.
    double speed = std::max(camera.distance(), 0.5) * 0.8 * dt;
    if (down(GLFW_KEY_LEFT_SHIFT) > 0 || down(GLFW_KEY_RIGHT_SHIFT) > 0) speed *= 4;
    camera.fly((down(GLFW_KEY_D) - down(GLFW_KEY_A)) * speed, (down(GLFW_KEY_E) - down(GLFW_KEY_Q)) * speed,
               (down(GLFW_KEY_W) - down(GLFW_KEY_S)) * speed);
    reset = down(GLFW_KEY_R) > 0;
    if (reset && !in.reset_down) camera = home;
    const bool hide = down(GLFW_KEY_H) > 0;
    if (hide && !in.hide_down) in.panels_hidden = !in.panels_hidden;
    in.hide_down = hide;
    if (down(GLFW_KEY_ESCAPE) > 0) glfwSetWindowShouldClose(window, GLFW_TRUE);
  }
  in.reset_down = reset;
}

struct FrameTimes {
  std::array<float, kGraphFrames> ms{};
  std::size_t next = 0, count = 0;
  void add(float v) {
    ms[next] = v;
    next = (next + 1) % kGraphFrames;
    count = std::min(count + 1, kGraphFrames);
  }
};

// What --stats reports once per second.
struct StatsWindow {
  int frames = 0;
  double sum_ms = 0, max_ms = 0;
  bool reloaded = false, uniforms_changed = false;
  int recompiles = 0;
  double compile_ms = 0, link_ms = 0;  // of the last recompile
  int physics_steps = 0;               // fixed physics steps taken in the window
  const physics::World* world = nullptr;
  void print(double seconds) {
    if (frames == 0) return;
    // The per-frame work: physics only for scenes that declare bodies (a static scene has no world).
    if (world) {
      std::printf("stats: physics: %d bodies, %d steps, %d contacts, %d resets\n", world->ball_count() + world->body_count(), physics_steps,
                  world->contact_points(), world->reset_count());
      if (world->collides_with_scene())
        std::printf("stats: physics: %d scene queries in the last step, %d bodies touching the scene\n", world->scene_queries(),
                    world->scene_contacts());
    }
    else
      std::printf("stats: physics: none\n");
    std::printf("stats: %d frames in %.2f s, frame time %.2f ms avg, %.2f ms max; scene changed: ", frames, seconds,
                sum_ms / frames, max_ms);
    if (recompiles > 0)
      std::printf("%srecompiled %d time%s (last: compile %.1f ms, GL link %.1f ms)\n", reloaded ? "reloaded, " : "",
                  recompiles, recompiles == 1 ? "" : "s", compile_ms, link_ms);
    else
      std::printf("%s\n", uniforms_changed ? "uniforms only" : "no");
    std::fflush(stdout);
    const physics::World* keep = world;
    *this = StatsWindow{};
    world = keep;
  }
};

bool slider(const char* label, float* v, float lo, float hi) {
  float range = hi - lo;
  const char* format = range >= 100 ? "%.1f" : range >= 1 ? "%.3f" : "%.4f";
  return ImGui::SliderFloat(label, v, lo, hi, format);
}

// One param's sliders. Values typed in with ctrl+click may leave the slider's span, but never the
// param's bounds: those are what the compiler validated the scene's fields against.
bool param_slider(ParamControl& p) {
  std::string label = p.is_static ? p.name + " (static)" : p.name;
  bool changed = false;
  if (p.whole) {
    int v = static_cast<int>(std::lround(p.value[0]));
    changed = ImGui::SliderInt(label.c_str(), &v, static_cast<int>(std::ceil(p.slider_min[0])),
                               static_cast<int>(std::floor(p.slider_max[0])));
    p.value[0] = static_cast<float>(v);
  } else if (p.components == 1) {
    changed = slider(label.c_str(), &p.value[0], p.slider_min[0], p.slider_max[0]);
  } else if (p.colour) {
    changed = ImGui::ColorEdit3(label.c_str(), p.value.data(), ImGuiColorEditFlags_Float);
  } else if (p.slider_min[0] == p.slider_min[1] && p.slider_min[0] == p.slider_min[2] &&
             p.slider_max[0] == p.slider_max[1] && p.slider_max[0] == p.slider_max[2]) {
    changed = ImGui::SliderFloat3(label.c_str(), p.value.data(), p.slider_min[0], p.slider_max[0], "%.3f");
  } else {
    static const char* const axes[] = {".x", ".y", ".z"};
    for (int i = 0; i < 3; ++i)
      changed |= slider((p.name + axes[i]).c_str(), &p.value[i], p.slider_min[i], p.slider_max[i]);
  }
  if (ImGui::IsItemHovered() && p.is_static) ImGui::SetTooltip("compiled in: moving it recompiles the shader");
  for (int i = 0; i < p.components; ++i)
    p.value[i] = std::clamp(p.value[i], static_cast<float>(p.min[i]), static_cast<float>(p.max[i]));
  return changed;
}

struct PanelResult {
  bool recompile = false;
  bool uniforms_changed = false;
};

PanelResult draw_panel(SceneState& state, OrbitCamera& camera, const OrbitCamera& home, const FrameTimes& times,
                       const std::string& title) {
  PanelResult r;
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(std::min(360.0f, 0.4f * io.DisplaySize.x), std::min(600.0f, io.DisplaySize.y - 16)),
                           ImGuiCond_FirstUseEver);
  // Every frame, so that a window made smaller later still shows most of the scene: the panel at
  // most 40% of the width and the height less its margins (it scrolls).
  ImGui::SetNextWindowSizeConstraints(ImVec2(0, 0), ImVec2(std::max(1.0f, 0.4f * io.DisplaySize.x), std::max(1.0f, io.DisplaySize.y - 16)));
  ImGui::Begin(title.c_str());

  ImGui::Text("%.1f fps, %.2f ms/frame", static_cast<double>(io.Framerate), 1000.0 / static_cast<double>(io.Framerate));
  std::array<float, kGraphFrames> ordered{};
  float peak = 1;
  for (std::size_t i = 0; i < times.count; ++i) {
    ordered[i] = times.ms[(times.next + kGraphFrames - times.count + i) % kGraphFrames];
    peak = std::max(peak, ordered[i]);
  }
  ImGui::PlotLines("##frame_ms", ordered.data(), static_cast<int>(times.count), 0, "frame time (ms)", 0.0f,
                   peak * 1.2f, ImVec2(ImGui::GetContentRegionAvail().x, 60));

  if (ImGui::CollapsingHeader("Params", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (state.params().empty()) ImGui::TextDisabled("no float or vec3 params");
    for (auto& p : state.params()) {
      ImGui::PushID(p.name.c_str());
      if (param_slider(p)) (p.is_static ? r.recompile : r.uniforms_changed) = true;
      ImGui::PopID();
    }
  }

  RenderChoices& c = state.choices();
  if (ImGui::CollapsingHeader("Render", ImGuiTreeNodeFlags_DefaultOpen)) {
    int mode = c.mode == RenderMode::Heatmap ? 1 : 0;
    bool mode_changed = ImGui::RadioButton("shaded", &mode, 0);
    ImGui::SameLine();
    mode_changed |= ImGui::RadioButton("heat map (march steps)", &mode, 1);
    if (mode_changed) {
      c.mode = mode == 1 ? RenderMode::Heatmap : RenderMode::Shaded;
      r.recompile = true;
    }
    ImGui::BeginDisabled(c.mode == RenderMode::Heatmap);
    if (state.has_shadows()) r.recompile |= ImGui::Checkbox("shadows", &c.shadows);
    if (state.has_ambient_occlusion()) r.recompile |= ImGui::Checkbox("ambient occlusion", &c.ambient_occlusion);
    if (state.has_fog()) r.recompile |= ImGui::Checkbox("fog", &c.fog);
    if (!state.has_shadows() && !state.has_ambient_occlusion() && !state.has_fog())
      ImGui::TextDisabled("the scene's render block enables no effects");
    ImGui::EndDisabled();
  }

  if (ImGui::CollapsingHeader("March", ImGuiTreeNodeFlags_DefaultOpen)) {
    MarchSettings& m = c.march;
    // The bounds are those the render block accepts (scene/render_settings.cpp).
    if (ImGui::SliderInt("max steps", &m.max_steps, 1, 2048, "%d", ImGuiSliderFlags_Logarithmic)) {
      m.max_steps = std::clamp(m.max_steps, 1, 100000);
      r.recompile = true;
    }
    float eps = static_cast<float>(m.epsilon);
    if (ImGui::SliderFloat("epsilon", &eps, 1e-6f, 1e-1f, "%.6f", ImGuiSliderFlags_Logarithmic)) {
      m.epsilon = std::clamp(static_cast<double>(eps), 1e-9, 1.0);
      r.recompile = true;
    }
    int eps_mode = m.epsilon_mode == EpsilonMode::Relative ? 1 : 0;
    if (ImGui::Combo("epsilon mode", &eps_mode, "absolute\0relative (epsilon * max(t, 1))\0")) {
      m.epsilon_mode = eps_mode == 1 ? EpsilonMode::Relative : EpsilonMode::Absolute;
      r.recompile = true;
    }
    float dist = static_cast<float>(m.max_distance);
    if (ImGui::SliderFloat("max distance", &dist, 1.0f, 1e5f, "%.1f", ImGuiSliderFlags_Logarithmic)) {
      m.max_distance = std::clamp(static_cast<double>(dist), 1e-3, 1e5);
      r.recompile = true;
    }
    int normals = static_cast<int>(m.normals);
    if (ImGui::Combo("normals", &normals, "forward differences\0central differences\0tetrahedral\0")) {
      m.normals = static_cast<NormalMethod>(normals);
      r.recompile = true;
    }
    float scale = static_cast<float>(m.step_scale);
    if (ImGui::SliderFloat("step scale", &scale, 0.1f, 2.0f, "%.2f")) {
      m.step_scale = std::clamp(static_cast<double>(scale), 0.01, 2.0);
      r.recompile = true;
    }
    int method = m.method == MarchMethod::Relaxed ? 1 : 0;
    if (ImGui::Combo("method", &method, "sphere tracing\0relaxed (over-relaxed, with fallback)\0")) {
      m.method = method == 1 ? MarchMethod::Relaxed : MarchMethod::Sphere;
      r.recompile = true;
    }
    if (m.method == MarchMethod::Relaxed) {
      float omega = static_cast<float>(m.relaxation);
      if (ImGui::SliderFloat("relaxation", &omega, 1.05f, 2.0f, "%.2f")) {
        m.relaxation = std::clamp(static_cast<double>(omega), 1.01, 2.0);
        r.recompile = true;
      }
    }
    if (state.has_shadows() && ImGui::SliderInt("shadow steps", &m.shadow_steps, 1, 1024, "%d", ImGuiSliderFlags_Logarithmic)) {
      m.shadow_steps = std::clamp(m.shadow_steps, 1, 100000);
      r.recompile = true;
    }
    if (state.has_shadows() && !state.has_soft_shadows()) {
      float shadow_eps = static_cast<float>(m.hard_shadow_epsilon());
      if (ImGui::SliderFloat("shadow epsilon", &shadow_eps, 1e-6f, 0.1f, "%.1e", ImGuiSliderFlags_Logarithmic)) {
        m.shadow_epsilon = std::clamp(static_cast<double>(shadow_eps), 1e-7, 1.0);
        r.recompile = true;
      }
    }
    if (state.has_soft_shadows()) {
      float cap = static_cast<float>(m.shadow_max_step);
      if (ImGui::SliderFloat("shadow max step", &cap, 0.01f, 100.0f, "%.2f", ImGuiSliderFlags_Logarithmic)) {
        m.shadow_max_step = std::clamp(static_cast<double>(cap), 0.01, 1e5);
        r.recompile = true;
      }
    }
    if (ImGui::Checkbox("bounds culling", &state.choices().cull)) r.recompile = true;
  }

  if (ImGui::CollapsingHeader("Camera")) {
    glm::dvec3 eye = camera.position(), target = camera.target();
    ImGui::Text("position %.2f %.2f %.2f", eye.x, eye.y, eye.z);
    ImGui::Text("target   %.2f %.2f %.2f", target.x, target.y, target.z);
    float fov = static_cast<float>(camera.fov);
    if (ImGui::SliderFloat("fov", &fov, 5.0f, 150.0f, "%.0f deg")) camera.fov = fov;
    if (ImGui::Button("reset (R)")) camera = home;
    ImGui::TextDisabled("left drag: orbit   wheel: zoom\nWASD: fly   Q/E: down/up   shift: faster");
  }
  ImGui::End();
  return r;
}

void draw_errors(const std::string& file_error, const std::string& compile_error, const std::string& path) {
  if (file_error.empty() && compile_error.empty()) return;
  const ImGuiIO& io = ImGui::GetIO();
  // A fixed width (height 0: fit the text) so that long diagnostics wrap instead of running off.
  float width = std::min(std::max(240.0f, io.DisplaySize.x * 0.6f), 720.0f);
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 8, io.DisplaySize.y - 8), ImGuiCond_Always, ImVec2(1, 1));
  ImGui::SetNextWindowSize(ImVec2(width, 0), ImGuiCond_Always);
  ImGui::SetNextWindowSizeConstraints(ImVec2(width, 0), ImVec2(width, io.DisplaySize.y * 0.5f));
  ImGui::Begin("Scene errors");
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.35f, 0.3f, 1.0f));
  if (!file_error.empty()) {
    ImGui::TextWrapped("%s is invalid; showing the last good scene:", path.c_str());
    ImGui::TextWrapped("%s", file_error.c_str());
  }
  if (!compile_error.empty()) {
    ImGui::TextWrapped("the panel's settings do not compile; showing the last good shader:");
    ImGui::TextWrapped("%s", compile_error.c_str());
  }
  ImGui::PopStyleColor();
  ImGui::End();
}

// The default framebuffer's back buffer, top row first, as PNG.
bool save_screenshot(const std::string& path, int width, int height) {
  std::size_t row = static_cast<std::size_t>(width) * 3;
  std::vector<unsigned char> pixels(row * static_cast<std::size_t>(height)), flipped(pixels.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, pixels.data());
  for (std::size_t y = 0; y < static_cast<std::size_t>(height); ++y)
    std::copy_n(pixels.begin() + static_cast<std::ptrdiff_t>((static_cast<std::size_t>(height) - 1 - y) * row), row,
                flipped.begin() + static_cast<std::ptrdiff_t>(y * row));
  return stbi_write_png(path.c_str(), width, height, 3, flipped.data(), static_cast<int>(row)) != 0;
}

void print_block(std::ostream& out, const std::string& text) {
  out << text;
  if (!text.empty() && text.back() != '\n') out << '\n';
  out.flush();
}

bool same_camera(const RenderSettings& a, const RenderSettings& b) {
  return a.camera_position == b.camera_position && a.camera_target == b.camera_target && a.fov == b.fov;
}

// Live physics controls (scenes with a physics block only), and space for random impulses on
// every ball, as in the seed report.
void physics_panel(physics::World& world, GLFWwindow* window) {
  // Top right, clear of the main panel on the left.
  ImGui::SetNextWindowPos(ImVec2(ImGui::GetIO().DisplaySize.x - 330.0f, 10.0f), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(320.0f, 0.0f), ImGuiCond_FirstUseEver);
  ImGui::Begin("Physics");
  int count = world.ball_count();
  if (ImGui::SliderInt("ball count", &count, 0, world.max_ball_count())) world.set_ball_count(count);
  float radius = static_cast<float>(world.collision_radius());
  if (ImGui::SliderFloat("collision size", &radius, 0.05f, 2.0f)) world.set_collision_radius(radius);
  if (ImGui::Button("impulse") || (!ImGui::GetIO().WantCaptureKeyboard && glfwGetKey(window, GLFW_KEY_SPACE) == GLFW_PRESS))
    world.apply_random_impulses();
  ImGui::Text("hold space for random impulses");
  ImGui::Text("%d balls, %d contacts, %lld steps, %d resets", world.ball_count(), world.contact_points(), world.steps_taken(),
              world.reset_count());
  if (world.collides_with_scene())
    ImGui::Text("colliding with the scene: %d queries a step, %d touching", world.scene_queries(), world.scene_contacts());
  ImGui::Text("visible size and blend radius: the params above");
  ImGui::End();
}

int run(const ViewerOptions& options) {
  const std::string& path = options.scene_path;
  if (options.width < 1 || options.height < 1 || options.frames < 0) {
    std::cerr << "sdfc view: width and height must be at least 1 and frames at least 0\n";
    return kExitBadUsage;
  }
  FileWatcher watcher(path, kPollInterval);
  SceneState state;
  std::string diagnostics;
  if (!state.load(path, nullptr, &diagnostics)) {
    print_block(std::cerr, diagnostics);
    return kExitBadInput;
  }
  print_block(std::cerr, state.warnings);
  CompiledScene compiled;
  if (!state.compile(compiled, &diagnostics)) {
    print_block(std::cerr, diagnostics);
    return kExitInternal;
  }

  Window w;
  glfwSetErrorCallback(on_glfw_error);
  if (!(w.glfw_ready = glfwInit() == GLFW_TRUE)) {
    std::cerr << "sdfc view: cannot open a window (is DISPLAY set?): " << glfw_error << "\n";
    return kExitNoWindow;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  std::string title = "sdfc view " + base_name(path);
  w.handle = glfwCreateWindow(options.width, options.height, title.c_str(), nullptr, nullptr);
  if (!w.handle) {
    std::cerr << "sdfc view: cannot create a window with an OpenGL 4.1 core context: " << glfw_error << "\n";
    return kExitNoWindow;
  }
  glfwMakeContextCurrent(w.handle);
  glfwSwapInterval(1);
  if (epoxy_gl_version() < 41) {
    std::cerr << "sdfc view: OpenGL " << epoxy_gl_version() / 10 << "." << epoxy_gl_version() % 10
              << " is too old; the viewer needs 4.1 core\n";
    return kExitNoWindow;
  }

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  w.imgui_context = true;
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in whatever directory the viewer runs from
  ImGui::StyleColorsDark();
  w.imgui_glfw = ImGui_ImplGlfw_InitForOpenGL(w.handle, true);
  w.imgui_gl = ImGui_ImplOpenGL3_Init("#version 410 core");
  if (!w.imgui_glfw || !w.imgui_gl) {
    std::cerr << "sdfc view: cannot set up the Dear ImGui backends\n";
    return kExitNoWindow;
  }

  w.program = ScreenProgram::build(compiled, &diagnostics);
  if (!w.program) {
    std::cerr << "sdfc view: internal error: " << base_name(path) << "'s shader was accepted by glslang but not by the GL driver:\n";
    print_block(std::cerr, diagnostics);
    return kExitInternal;
  }

  // A Bullet world only when the scene declares bodies: a static scene steps and uploads nothing.
  std::unique_ptr<physics::World> world = physics::World::create(state.scene(), 1);
  OrbitCamera home(state.file_render()), camera = home;
  InputState input;
  input.panels_hidden = options.hide_panels;
  FrameTimes times;
  StatsWindow stats;
  std::string file_error, compile_error;
  // Fallback when the driver ignores the swap interval (Xvfb, some software rasterisers): cap the
  // frame rate at the monitor's instead of spinning a core.
  const GLFWvidmode* mode = glfwGetVideoMode(glfwGetPrimaryMonitor());
  const double period = 1.0 / std::clamp(mode && mode->refreshRate > 0 ? mode->refreshRate : 60, 30, 240);
  double last_frame = glfwGetTime(), stats_since = last_frame;
  const double started = last_frame;  // t = 0 for params animated by time
  int frame = 0;
  std::size_t reported = 0;  // physics reset reports printed so far

  for (;;) {
    glfwPollEvents();
    double now = glfwGetTime(), dt = now - last_frame;
    if (frame > 0) {
      times.add(static_cast<float>(dt * 1000));
      stats.frames++;
      stats.sum_ms += dt * 1000;
      stats.max_ms = std::max(stats.max_ms, dt * 1000);
    }
    last_frame = now;

    if (watcher.poll(std::chrono::steady_clock::now())) {
      SceneState next;
      CompiledScene c;
      std::unique_ptr<ScreenProgram> p;
      bool ok = next.load(path, &state, &diagnostics) && next.compile(c, &diagnostics) &&
                (p = ScreenProgram::build(c, &diagnostics)) != nullptr;
      if (ok) {
        if (!same_camera(next.file_render(), state.file_render())) camera = home = OrbitCamera(next.file_render());
        state = std::move(next);
        w.program = std::move(p);
        world = physics::World::create(state.scene(), 1);
        file_error.clear();
        compile_error.clear();
        print_block(std::cerr, state.warnings);
        std::cout << "reloaded " << path << std::endl;
        stats.reloaded = true;
        stats.recompiles++;
        stats.compile_ms = c.compile_ms;
        stats.link_ms = w.program->link_ms;
      } else {
        file_error = diagnostics;
        print_block(std::cerr, diagnostics);
        std::cout << path << " is invalid: kept the last good scene" << std::endl;
      }
    }

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    handle_input(w.handle, input, camera, home, dt);
    // Text shrinks with a small window (down to 60% below 800 x 600), so the panel stays legible
    // inside its 40% of the width rather than cut off.
    ImGui::GetIO().FontGlobalScale =
        std::clamp(std::min(ImGui::GetIO().DisplaySize.x / 800.0f, ImGui::GetIO().DisplaySize.y / 600.0f), 0.6f, 1.0f);
    PanelResult panel = input.panels_hidden ? PanelResult{} : draw_panel(state, camera, home, times, title);
    if (world && !input.panels_hidden) physics_panel(*world, w.handle);
    draw_errors(file_error, compile_error, path);
    stats.uniforms_changed |= panel.uniforms_changed;
    // However many widgets changed this frame, the shader is rebuilt once.
    if (panel.recompile) {
      CompiledScene c;
      std::unique_ptr<ScreenProgram> p;
      if (state.compile(c, &diagnostics) && (p = ScreenProgram::build(c, &diagnostics))) {
        w.program = std::move(p);
        compile_error.clear();
        stats.recompiles++;
        stats.compile_ms = c.compile_ms;
        stats.link_ms = w.program->link_ms;
      } else if (diagnostics != compile_error) {
        compile_error = diagnostics;
        print_block(std::cerr, compile_error);
      }
    }
    ImGui::Render();

    int fb_width = 0, fb_height = 0;
    glfwGetFramebufferSize(w.handle, &fb_width, &fb_height);
    stats.world = world.get();
    if (world) {
      // Fixed steps with an accumulator; at most max_steps_per_advance a frame, so a slow frame
      // drops time instead of spiralling.
      if (world->collides_with_scene()) {
        // The geometry the bodies collide with follows the sliders (the driven params' own shapes
        // are left out of it anyway).
        const auto& params = state.scene().params;
        std::vector<std::vector<double>> values(params.size());
        for (std::size_t i = 0; i < params.size(); ++i)
          for (const auto& c : state.params())
            if (c.name == params[i].name && params[i].type != ParamType::Vec3Array)
              values[i].assign(c.value.begin(), c.value.begin() + static_cast<long>(params[i].components()));
        world->set_param_values(values);
        // And its animated params at the viewer's clock, where this frame's steps start (the last
        // frame's time): the drawn scene's, though physics drops time and a reload restarts it.
        world->set_time(now - dt - started);
      }
      stats.physics_steps += world->advance(frame > 0 ? dt : 0.0).steps;
      for (const auto& u : physics::shader_uniforms(*world, w.program->uniforms())) w.program->set_uniform_values(u.name, u.values);
      // A bound body moves its param's slider, which feeds the uniform like a user's drag would.
      for (const auto& [param, p] : world->driven_params())
        for (auto& c : state.params())
          if (c.name == state.scene().params[static_cast<std::size_t>(param)].name)
            for (int a = 0; a < 3; ++a) c.value[static_cast<std::size_t>(a)] = static_cast<float>(p[static_cast<std::size_t>(a)]);
      for (; reported < world->reports().size(); ++reported) std::cerr << "sdfc view: physics: " << world->reports()[reported] << "\n";
    }
    // Params animated by time ("animate") move their sliders as a drag would, t seconds from the start.
    for (const auto& p : state.scene().params)
      if (p.animated())
        for (auto& c : state.params())
          if (c.name == p.name) c.value[0] = static_cast<float>(p.value_at(now - started));
    if (fb_width > 0 && fb_height > 0) w.program->draw(state, camera, fb_width, fb_height);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

    ++frame;
    // Closing is known before the frame is drawn (the close request comes with the events polled
    // above), so a closed window still leaves its screenshot.
    bool last = (options.frames > 0 && frame >= options.frames) || glfwWindowShouldClose(w.handle);
    errno = 0;
    if (last && !options.screenshot_path.empty() && !save_screenshot(options.screenshot_path, fb_width, fb_height)) {
      // The path and the system's reason, as the CLI's other outputs say it.
      std::cerr << "sdfc view: error: cannot write " << options.screenshot_path << ": "
                << (errno ? std::strerror(errno) : "write error") << "\n";
      return kExitBadInput;
    }
    glfwSwapBuffers(w.handle);
    if (options.stats && now - stats_since >= 1.0) {
      stats.print(now - stats_since);
      stats_since = now;
    }
    if (last) break;
    double spent = glfwGetTime() - now;
    if (spent < 0.5 * period) std::this_thread::sleep_for(std::chrono::duration<double>(period - spent));
  }
  if (options.stats) stats.print(glfwGetTime() - stats_since);
  return kExitOk;
}

}  // namespace

int run_viewer(const ViewerOptions& options) {
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::cerr << "sdfc view: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

}  // namespace sdfc::viewer
