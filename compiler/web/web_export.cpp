#include "web/web_export.h"

namespace sdfc {

namespace {

// A JavaScript string literal of any text: JSON's escaping, and every "<" written "\u003c", so
// that nothing inside can end the page's <script> element or open a comment in it.
std::string js_string(const std::string& text) {
  std::string s = nlohmann::json(text).dump(), out;
  for (char c : s) out += c == '<' ? std::string("\\u003c") : std::string(1, c);
  return out;
}

std::string js_json(const nlohmann::json& j) { return "JSON.parse(" + js_string(j.dump()) + ")"; }

std::string without_version(const std::string& glsl) {
  return glsl.rfind("#version", 0) == 0 ? glsl.substr(glsl.find('\n') + 1) : glsl;
}

std::string html_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

// The page's script: plain WebGL2, no library.
const char* const kPageScript = R"JS(
const status = document.getElementById("sdfc-status");
const panel = document.getElementById("sdfc-panel");
function fail(message) {
  status.textContent = message;
  document.title = "sdfc: error";
  console.error(message);
  throw new Error(message);
}
const canvas = document.getElementById("sdfc-canvas");
const gl = canvas.getContext("webgl2", { preserveDrawingBuffer: true, antialias: false });
if (!gl) fail("WebGL2 is not available in this browser");
function compile(type, source) {
  const s = gl.createShader(type);
  gl.shaderSource(s, source);
  gl.compileShader(s);
  if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) fail("shader did not compile: " + gl.getShaderInfoLog(s));
  return s;
}
const program = gl.createProgram();
gl.attachShader(program, compile(gl.VERTEX_SHADER, vertexShader));
gl.attachShader(program, compile(gl.FRAGMENT_SHADER, fragmentShader));
gl.linkProgram(program);
if (!gl.getProgramParameter(program, gl.LINK_STATUS)) fail("program did not link: " + gl.getProgramInfoLog(program));
gl.useProgram(program);
gl.bindVertexArray(gl.createVertexArray());  // the vertex shader needs no attributes

// Every uniform from the list, by type; the union tables as an RGBA32F texture on unit 0.
const values = {};
function flat(v) { return Array.isArray(v) ? v.flat(2) : [v]; }
function upload(u) {
  const v = values[u.name];
  const loc = gl.getUniformLocation(program, u.array_size ? u.name + "[0]" : u.name);
  if (loc === null) return;  // declared but unused: the driver removed it
  if (u.type === "float") gl.uniform1fv(loc, v);
  else if (u.type === "int") gl.uniform1i(loc, v[0]);
  else if (u.type === "vec2") gl.uniform2fv(loc, v);
  else if (u.type === "vec3") gl.uniform3fv(loc, v);
}
for (const u of uniformList) {
  if (u.role === "tables") {
    const texture = gl.createTexture();
    gl.activeTexture(gl.TEXTURE0);
    gl.bindTexture(gl.TEXTURE_2D, texture);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, u.width, u.height, 0, gl.RGBA, gl.FLOAT, new Float32Array(u.texels));
    gl.uniform1i(gl.getUniformLocation(program, u.name), 0);
    continue;
  }
  let v = flat(u.default);
  if (u.array_size) while (v.length < 3 * u.array_size) v.push(0);
  values[u.name] = v;
}
// The canvas fills the window (its pixels, at devicePixelRatio); "?bare" in the address hides the
// panel and the status line (for screenshots).
if (new URLSearchParams(location.search).has("bare")) panel.style.display = status.style.display = "none";
function fit() {
  canvas.width = Math.max(1, Math.round(innerWidth * devicePixelRatio));
  canvas.height = Math.max(1, Math.round(innerHeight * devicePixelRatio));
  canvas.style.width = innerWidth + "px";
  canvas.style.height = innerHeight + "px";
  values["sdfc_resolution"] = [canvas.width, canvas.height];
}
fit();
addEventListener("resize", () => { fit(); draw(); });

// The orbit camera: drag to turn about the target, wheel to zoom.
const position = values["sdfc_camera_position"], target = values["sdfc_camera_target"];
const offset = [0, 1, 2].map(i => position[i] - target[i]);
let radius = Math.hypot(...offset), yaw = Math.atan2(offset[0], offset[2]), pitch = Math.asin(offset[1] / radius);
function place() {
  values["sdfc_camera_position"] = [target[0] + radius * Math.cos(pitch) * Math.sin(yaw), target[1] + radius * Math.sin(pitch),
                                    target[2] + radius * Math.cos(pitch) * Math.cos(yaw)];
}
let dragging = null;
canvas.addEventListener("pointerdown", e => { dragging = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); });
canvas.addEventListener("pointerup", () => { dragging = null; });
canvas.addEventListener("pointermove", e => {
  if (!dragging) return;
  yaw -= 0.01 * (e.clientX - dragging[0]);
  pitch = Math.max(-1.5, Math.min(1.5, pitch + 0.01 * (e.clientY - dragging[1])));
  dragging = [e.clientX, e.clientY];
  place();
  draw();
});
canvas.addEventListener("wheel", e => { e.preventDefault(); radius *= Math.exp(0.001 * e.deltaY); place(); draw(); }, { passive: false });

// A slider per component of every float and vec3 param with a finite range.
for (const u of uniformList) {
  if (u.role !== "param" || u.array_size || u.min === undefined || u.max === undefined) continue;
  const lo = flat(u.min), hi = flat(u.max);
  values[u.name].forEach((value, i) => {
    if (lo[i] === null || hi[i] === null) return;
    const label = document.createElement("label");
    label.textContent = u.param + (values[u.name].length > 1 ? "." + "xyz"[i] : "") + " ";
    const input = document.createElement("input");
    Object.assign(input, { type: "range", min: lo[i], max: hi[i], step: (hi[i] - lo[i]) / 1000, value });
    input.addEventListener("input", () => { values[u.name][i] = Number(input.value); draw(); });
    label.appendChild(input);
    panel.appendChild(label);
  });
}

let frames = 0;
function draw() {
  gl.viewport(0, 0, canvas.width, canvas.height);
  for (const u of uniformList) if (u.role !== "tables") upload(u);
  gl.drawArrays(gl.TRIANGLES, 0, 3);
  const error = gl.getError();
  if (error !== gl.NO_ERROR) fail("WebGL error " + error);
  frames += 1;
  document.title = "sdfc: drawn";
  status.textContent = "drawn " + frames + (frames === 1 ? " frame" : " frames");
}
draw();

// Params animated by time (spec/scene-format.md, "animate"): Param::value_at, every frame.
const animated = uniformList.filter(u => u.animate);
if (animated.length) {
  const start = performance.now();
  const tick = () => {
    const t = (performance.now() - start) / 1000;
    for (const u of animated) values[u.name] = [animatedValue(u, t)];
    draw();
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}
)JS";

// The value of an animated param's entry at t seconds (Param::value_at), for both outputs.
const char* const kAnimatedValue = R"JS(function animatedValue(u, t) {
  const lo = u.min, span = u.max - u.min, x = u.default - lo + u.animate.rate * t;
  const mod = (a, b) => a - b * Math.floor(a / b);  // GLSL's mod
  return u.animate.mode === "bounce" ? lo + span - Math.abs(mod(x, 2 * span) - span) : lo + mod(x, span);
}
)JS";

}  // namespace

std::string html_page(const WebShaders& s) {
  std::string page;
  page += "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  page += "<title>" + html_escape(s.title) + " (sdfc)</title>\n";
  page += "<!-- Generated by sdfc " SDFC_VERSION " from " + html_escape(s.title) + ". Self-contained: open it in a browser with WebGL2. -->\n";
  page += "<style>\nbody { margin: 0; background: #1e1e1e; color: #ddd; font: 13px sans-serif; }\n"
          "canvas { display: block; touch-action: none; }\n"
          "#sdfc-panel { position: absolute; top: 8px; left: 8px; display: flex; flex-direction: column; gap: 4px;"
          " background: rgba(0, 0, 0, 0.45); padding: 6px 8px; }\n"
          "#sdfc-status { position: absolute; bottom: 6px; left: 8px; }\n</style>\n</head>\n<body>\n";
  page += "<canvas id=\"sdfc-canvas\"></canvas>\n";
  page += "<div id=\"sdfc-panel\"></div>\n<div id=\"sdfc-status\">loading</div>\n<script type=\"module\">\n";
  page += "const vertexShader = " + js_string(s.vertex) + ";\n";
  page += "const fragmentShader = " + js_string(s.fragment) + ";\n";
  page += "const uniformList = " + js_json(s.uniforms["uniforms"]) + ";\n";
  page += kAnimatedValue;
  page += kPageScript;
  page += "</script>\n</body>\n</html>\n";
  return page;
}

std::string es_module(const WebShaders& s) {
  std::string m = "// Generated by sdfc " SDFC_VERSION " from " + s.title +
                  ": the scene's WebGL2 full shader as an ES module.\n"
                  "// three.js: new THREE.RawShaderMaterial({ vertexShader, fragmentShader, uniforms, glslVersion: THREE.GLSL3 })\n"
                  "// on a mesh of 3 vertices (the vertex shader makes a full-screen triangle from gl_VertexID), with\n"
                  "// uniforms.sdfc_resolution.value set to the drawing buffer's size. Other hosts: compile the two\n"
                  "// sources after a \"#version 300 es\" line and set each entry of uniformList.\n";
  m += "export const glslVersion = \"300 es\";\n";
  m += "export const vertexShader = " + js_string(without_version(s.vertex)) + ";\n";
  m += "export const fragmentShader = " + js_string(without_version(s.fragment)) + ";\n";
  m += "export const uniformList = " + js_json(s.uniforms["uniforms"]) + ";\n";
  m += "export const lipschitz = " + nlohmann::json(s.uniforms["lipschitz"]).dump() + ";\n";
  m += "export const bounds = " + js_json(s.uniforms["bounds"]) + ";\n";
  m += "// An animated param's value (its uniformList entry has \"animate\") at t seconds; set it every frame.\n"
       "export ";
  m += kAnimatedValue;
  m += "// { name: { value } }: numbers, [x, y, z], and flat arrays for vec3 arrays (three.js takes all three).\n"
       "export const uniforms = Object.fromEntries(uniformList.filter(u => u.role !== \"tables\").map(u => {\n"
       "  let v = Array.isArray(u.default) ? u.default.flat(2) : u.default;\n"
       "  if (u.array_size) while (v.length < 3 * u.array_size) v.push(0);\n"
       "  return [u.name, { value: v }];\n"
       "}));\n";
  return m;
}

}  // namespace sdfc
