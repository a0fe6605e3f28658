#include "web/web_export.h"

namespace sdfc {

namespace {

// Text as valid UTF-8: a file name may hold any bytes, and nlohmann's strict dump would throw on
// them; each byte that is not part of a UTF-8 sequence becomes U+FFFD.
std::string valid_utf8(const std::string& text) {
  return nlohmann::json::parse(nlohmann::json(text).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace))
      .get<std::string>();
}

// A JavaScript string literal of any text: JSON's escaping (every control character escaped, LF
// and CR as \n and \r), U+2028 and U+2029 written \u2028 and \u2029 (JavaScript line terminators:
// raw, they end a `//` comment, and a string literal before ES2019), and every "<" written "\u003c",
// so that nothing inside can end the page's <script> element or open a comment in it. Such a
// literal holds no character JavaScript treats as a line end, so it may stand in a `//` comment.
std::string js_string(const std::string& text) {
  const std::string s = nlohmann::json(valid_utf8(text)).dump();
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<') {
      out += "\\u003c";
    } else if (s.compare(i, 3, "\xE2\x80\xA8") == 0 || s.compare(i, 3, "\xE2\x80\xA9") == 0) {
      out += s[i + 2] == '\xA8' ? "\\u2028" : "\\u2029";
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

std::string js_json(const nlohmann::json& j) {
  return "JSON.parse(" + js_string(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)) + ")";
}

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
const query = new URLSearchParams(location.search);
if (query.has("bare")) panel.style.display = status.style.display = "none";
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

// A slider per component of every float and vec3 param with a finite range, with the value beside it.
const sliders = {};  // uniform name -> [{ input, output }] by component
function show(name, i, value) {
  const s = sliders[name] && sliders[name][i];
  if (!s) return;
  s.input.value = value;
  s.output.textContent = Number(value.toPrecision(4));
}
for (const u of uniformList) {
  if (u.role !== "param" || u.array_size || u.min === undefined || u.max === undefined) continue;
  const lo = flat(u.min), hi = flat(u.max);
  sliders[u.name] = [];
  values[u.name].forEach((value, i) => {
    if (lo[i] === null || hi[i] === null) return;
    const label = document.createElement("label");
    label.textContent = u.param + (values[u.name].length > 1 ? "." + "xyz"[i] : "") + " ";
    const input = document.createElement("input"), output = document.createElement("output");
    Object.assign(input, { type: "range", min: lo[i], max: hi[i], step: (hi[i] - lo[i]) / 1000 });
    input.addEventListener("input", () => {
      values[u.name][i] = Number(input.value);
      const a = animated.find(a => a.u === u);
      if (a) Object.assign(a, { from: values[u.name][i], at: clock() });  // go on from the value chosen
      show(u.name, i, values[u.name][i]);
      draw();
    });
    label.append(input, " ", output);
    panel.appendChild(label);
    sliders[u.name][i] = { input, output };
    show(u.name, i, value);
  });
}

// Params animated by time (spec/scene-format.md, "animate"): Param::value_at, every frame, their
// sliders following. The clock starts when the page does; "?time=T" holds it at T seconds (one
// still frame, as `sdfc render --time T` draws). Moving an animated param's slider makes the
// animation go on from the value chosen, as from a default.
const animated = uniformList.filter(u => u.animate).map(u => ({ u, from: u.default, at: 0 }));
const held = query.has("time") ? Number(query.get("time")) : null;
if (held !== null && !(held >= 0 && held < Infinity)) fail("?time= takes seconds (a number from 0), not '" + query.get("time") + "'");
const start = performance.now();
function clock() { return held !== null ? held : (performance.now() - start) / 1000; }
function animate() {
  const t = clock();
  for (const a of animated) {
    values[a.u.name] = [animatedValue({ ...a.u, default: a.from }, t - a.at)];
    show(a.u.name, 0, values[a.u.name][0]);
  }
}

let frames = 0;
function draw() {
  animate();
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
if (animated.length && held === null) {
  const tick = () => { draw(); requestAnimationFrame(tick); };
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

// The module's builder of the union tables' texture from uniformList's "tables" entry, as the
// shader reads it (spec/nodes.md, "Union tables"): RGBA32F, width x height texels row by row from
// (0, 0), nearest filtering and no mipmaps (with the default mipmap filter and one level the texture
// is incomplete and texelFetch reads zeros: without its filter calls, the Chromium test drew city.json
// 13% of pixels off, 2026-12-20).
const char* const kTablesTexture = R"JS(// The union tables' texture (uniformList's "tables" entry) as the shader reads it: RGBA32F,
// width x height texels row by row, nearest filtering, one level; null when the scene has none.
// three.js: pass the namespace (this module imports nothing): it uses DataTexture, RGBAFormat,
//   FloatType and NearestFilter, and returns a DataTexture for uniforms.sdfc_tables = { value }.
// WebGL2: pass the context: it returns a new WebGLTexture, left bound to TEXTURE_2D of the active
//   texture unit; point the sampler uniform (sdfc_tables) at that unit.
export function tablesTexture(host) {
  const entry = uniformList.find(u => u.role === "tables");
  if (!entry) return null;
  const data = new Float32Array(entry.texels);
  if (typeof host.texImage2D === "function") {
    const gl = host, texture = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, texture);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    const flip = gl.getParameter(gl.UNPACK_FLIP_Y_WEBGL);  // rows from (0, 0) up, whatever the host set
    gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, entry.width, entry.height, 0, gl.RGBA, gl.FLOAT, data);
    gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, flip);
    return texture;
  }
  const texture = new host.DataTexture(data, entry.width, entry.height, host.RGBAFormat, host.FloatType);
  texture.minFilter = texture.magFilter = host.NearestFilter;
  texture.generateMipmaps = false;
  texture.flipY = false;
  texture.internalFormat = "RGBA32F";
  texture.needsUpdate = true;
  return texture;
}
)JS";

}  // namespace

std::string html_page(const WebShaders& s) {
  std::string page;
  page += "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  // html_escape leaves no "<" or ">", so the name can neither open an element nor end the comment.
  const std::string title = html_escape(valid_utf8(s.title));
  page += "<title>" + title + " (sdfc)</title>\n";
  page += "<!-- Generated by sdfc " SDFC_VERSION " from " + title + ". Self-contained: open it in a browser with WebGL2. -->\n";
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
  // The name as a string literal: raw, a CR, LF, U+2028 or U+2029 in it would end the comment.
  std::string m = "// Generated by sdfc " SDFC_VERSION " from " + js_string(s.title) +
                  ": the scene's WebGL2 full shader as an ES module.\n"
                  "// three.js: new THREE.RawShaderMaterial({ vertexShader, fragmentShader, uniforms, glslVersion: THREE.GLSL3 })\n"
                  "// on a mesh of 3 vertices (the vertex shader makes a full-screen triangle from gl_VertexID), with\n"
                  "// uniforms.sdfc_resolution.value set to the drawing buffer's size (and, for a scene with union\n"
                  "// tables, uniforms.sdfc_tables = { value: tablesTexture(THREE) }). Other hosts: compile the two\n"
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
  m += kTablesTexture;
  return m;
}

}  // namespace sdfc
