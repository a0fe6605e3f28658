#pragma once
// The web outputs of `sdfc compile`: a self-contained HTML page that draws the scene with WebGL2
// (the glsl300es full shader, an orbit camera, a slider per param), and an ES module with the
// shader sources and a uniforms object in three.js's { name: { value } } form. Both carry the
// uniforms JSON (driver.h) as it is, so the page sets every uniform from it.
#include <string>

#include <nlohmann/json.hpp>

namespace sdfc {

struct WebShaders {
  std::string fragment;   // the glsl300es full shader, #version line included
  std::string vertex;     // its full-screen vertex shader (driver.h), #version line included
  nlohmann::json uniforms;  // uniforms_json for glsl300es
  std::string title;      // the scene's file name
};

// The page: a canvas that fills the window, the panel of sliders, and a script that compiles both
// shaders, sets every uniform from `uniforms`, uploads the union tables' texture when there is one,
// and draws on load, on resize and on every change (every frame while params animate, their
// sliders following); when drawn, document.title is "sdfc: drawn", and on any failure "sdfc: error"
// with the message in the page. "?bare" hides the panel; "?time=T" holds the clock at T seconds.
// Every string in its script is a literal with no line terminator and no "<" (js_string).
std::string html_page(const WebShaders& s);

// The module: `vertexShader` and `fragmentShader` without their #version line (three.js's
// RawShaderMaterial with glslVersion THREE.GLSL3 writes "#version 300 es" itself), `glslVersion`,
// `uniforms` ({ name: { value } }: numbers, [x, y, z], flat arrays of floats for vec3 arrays),
// `uniformList`, the uniforms JSON's entries, `animatedValue(entry, t)` and `tablesTexture(host)`
// (the union tables' texture for three.js's namespace or a WebGL2 context). It imports nothing; its
// header comment names the file as an escaped string literal, so no name can end the comment.
std::string es_module(const WebShaders& s);

}  // namespace sdfc
