/* A host of sdfc's GLSL written as a user would write one: it knows the snippet
 * (`sdfc compile --target glsl410`, which defines `float sceneSDF(vec3 p)` and, where the uniforms
 * JSON says "has_color", `vec3 sceneColor(vec3 p)`) and the `--uniforms` JSON, and nothing of
 * sdfc's source. Its raymarcher, camera rays and shading are its own; the lighting, background, fog
 * and march limits come from the command line (tests/host/check_host.py takes them from the scene's
 * render block, with the defaults spec/scene-format.md states).
 *
 * It draws offscreen on EGL surfaceless (Mesa llvmpipe in CI), sets every uniform the JSON marks
 * "must_be_set" from its default, uploads the union tables' texture to the JSON's unit, computes
 * each groups uniform itself from the JSON's group size and padding rule (and, when the positions
 * are not moved, checks that this gives the JSON's default bit for bit), and writes a binary PPM,
 * top row first.
 *
 * Exit codes: 0 drawn; 1 bad input, a GL error or group boxes that differ from the JSON's; 2 bad
 * usage; 4 no OpenGL context. */
#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json.h"

#define MAX_LIGHTS 4

typedef struct {
  const char* uniforms_path;
  const char* snippet_path;
  const char* out_path;
  int width, height;
  double ambient;
  int light_count;
  double lights[MAX_LIGHTS][7]; /* direction x y z, colour r g b, intensity */
  double background_top[3], background_bottom[3];
  double fog_density, fog_color[3];
  int max_steps;
  double epsilon, max_distance;
  int epsilon_relative;
  const char* skip; /* a uniform left unset on purpose (the test's negative case) */
  double shift[3];  /* added to every instance position: the host moves the instances */
} options;

static int die(int code, const char* format, ...) {
  va_list args;
  va_start(args, format);
  fputs("sdfc-test-host: ", stderr);
  vfprintf(stderr, format, args);
  fputc('\n', stderr);
  va_end(args);
  exit(code);
}

static char* read_text(const char* path) {
  FILE* f = fopen(path, "rb");
  if (!f) die(1, "cannot open %s", path);
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char* text = malloc((size_t)n + 1);
  if (!text || fread(text, 1, (size_t)n, f) != (size_t)n) die(1, "cannot read %s", path);
  text[n] = '\0';
  fclose(f);
  return text;
}

static double number_arg(int argc, char** argv, int* i) {
  if (*i + 1 >= argc) die(2, "%s needs a number", argv[*i]);
  char* end = NULL;
  double v = strtod(argv[++*i], &end);
  if (*end != '\0' || !isfinite(v)) die(2, "%s: '%s' is not a number", argv[*i - 1], argv[*i]);
  return v;
}

static void parse_options(int argc, char** argv, options* o) {
  memset(o, 0, sizeof *o);
  o->width = 320, o->height = 240, o->ambient = 0.2, o->max_steps = 256, o->epsilon = 0.0005, o->max_distance = 200;
  o->epsilon_relative = 1;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (strcmp(a, "--uniforms") == 0 && i + 1 < argc) o->uniforms_path = argv[++i];
    else if (strcmp(a, "--snippet") == 0 && i + 1 < argc) o->snippet_path = argv[++i];
    else if (strcmp(a, "--out") == 0 && i + 1 < argc) o->out_path = argv[++i];
    else if (strcmp(a, "--skip") == 0 && i + 1 < argc) o->skip = argv[++i];
    else if (strcmp(a, "--width") == 0) o->width = (int)number_arg(argc, argv, &i);
    else if (strcmp(a, "--height") == 0) o->height = (int)number_arg(argc, argv, &i);
    else if (strcmp(a, "--ambient") == 0) o->ambient = number_arg(argc, argv, &i);
    else if (strcmp(a, "--max-steps") == 0) o->max_steps = (int)number_arg(argc, argv, &i);
    else if (strcmp(a, "--epsilon") == 0) o->epsilon = number_arg(argc, argv, &i);
    else if (strcmp(a, "--absolute-epsilon") == 0) o->epsilon_relative = 0;
    else if (strcmp(a, "--max-distance") == 0) o->max_distance = number_arg(argc, argv, &i);
    else if (strcmp(a, "--light") == 0) {
      if (o->light_count == MAX_LIGHTS) die(2, "at most %d lights", MAX_LIGHTS);
      for (int k = 0; k < 7; ++k) o->lights[o->light_count][k] = number_arg(argc, argv, &i);
      ++o->light_count;
    } else if (strcmp(a, "--background") == 0) {
      for (int k = 0; k < 3; ++k) o->background_top[k] = number_arg(argc, argv, &i);
      for (int k = 0; k < 3; ++k) o->background_bottom[k] = number_arg(argc, argv, &i);
    } else if (strcmp(a, "--fog") == 0) {
      o->fog_density = number_arg(argc, argv, &i);
      for (int k = 0; k < 3; ++k) o->fog_color[k] = number_arg(argc, argv, &i);
    } else if (strcmp(a, "--shift") == 0) {
      for (int k = 0; k < 3; ++k) o->shift[k] = number_arg(argc, argv, &i);
    } else {
      die(2, "unknown or incomplete option '%s' (usage: --uniforms JSON --snippet GLSL --out PPM [--width W] "
             "[--height H] [--ambient A] [--light DX DY DZ R G B I]... [--background TOP_RGB BOTTOM_RGB] "
             "[--fog DENSITY R G B] [--max-steps N] [--epsilon E] [--absolute-epsilon] [--max-distance D] "
             "[--shift DX DY DZ] [--skip UNIFORM])", a);
    }
  }
  if (!o->uniforms_path || !o->snippet_path || !o->out_path) die(2, "--uniforms, --snippet and --out are required");
  if (o->width < 1 || o->height < 1 || o->width > 4096 || o->height > 4096) die(2, "--width and --height: 1 to 4096");
}

/* ---- The GL context: EGL surfaceless, OpenGL 4.1 core, no window. ---- */

static void create_context(void) {
  if (!epoxy_has_egl()) die(4, "libEGL could not be loaded");
  EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
  if (display == EGL_NO_DISPLAY || !eglInitialize(display, NULL, NULL))
    die(4, "no surfaceless EGL display (EGL error 0x%04X)", (unsigned)eglGetError());
  if (!eglBindAPI(EGL_OPENGL_API)) die(4, "eglBindAPI(EGL_OPENGL_API) failed");
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 1,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
  if (context == EGL_NO_CONTEXT) die(4, "no OpenGL 4.1 core context (EGL error 0x%04X)", (unsigned)eglGetError());
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) die(4, "eglMakeCurrent failed");
}

static GLuint compile_stage(GLenum stage, const char* source) {
  GLuint s = glCreateShader(stage);
  glShaderSource(s, 1, &source, NULL);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(s, sizeof log, NULL, log);
    die(1, "the %s shader does not compile: %s", stage == GL_VERTEX_SHADER ? "vertex" : "fragment", log);
  }
  return s;
}

/* ---- The host's own shaders around the snippet. ---- */

static const char* kVertexShader =
    "#version 410 core\n"
    "void main() {\n"
    "  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));\n"
    "  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);  // (-1, -1), (3, -1), (-1, 3): the viewport and more\n"
    "}\n";

static char* fragment_source(const options* o, const char* snippet, int has_color, double lipschitz) {
  char head[4096];
  int n = snprintf(head, sizeof head,
                   "#version 410 core\n"
                   "#define HOST_MAX_STEPS %d\n#define HOST_EPSILON %.9g\n#define HOST_RELATIVE %d\n"
                   "#define HOST_MAX_DISTANCE %.9g\n#define HOST_STEP %.9g\n#define HOST_HAS_COLOR %d\n"
                   "#define HOST_AMBIENT %.9g\n#define HOST_FOG %.9g\n#define HOST_FOG_COLOR vec3(%.9g, %.9g, %.9g)\n"
                   "#define HOST_TOP vec3(%.9g, %.9g, %.9g)\n#define HOST_BOTTOM vec3(%.9g, %.9g, %.9g)\n"
                   "#define HOST_LIGHTS %d\n",
                   o->max_steps, o->epsilon, o->epsilon_relative, o->max_distance, 1.0 / lipschitz, has_color,
                   o->ambient, o->fog_density, o->fog_color[0], o->fog_color[1], o->fog_color[2], o->background_top[0],
                   o->background_top[1], o->background_top[2], o->background_bottom[0], o->background_bottom[1],
                   o->background_bottom[2], o->light_count);
  for (int l = 0; l < o->light_count; ++l) {
    const double* L = o->lights[l];
    double len = sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
    n += snprintf(head + n, sizeof head - (size_t)n,
                  "const vec3 host_light_dir%d = vec3(%.9g, %.9g, %.9g);\n"
                  "const vec3 host_light_color%d = vec3(%.9g, %.9g, %.9g);\n",
                  l, L[0] / len, L[1] / len, L[2] / len, l, L[3] * L[6], L[4] * L[6], L[5] * L[6]);
  }
  static const char* kBody =
      "uniform vec2 host_resolution;\n"
      "uniform vec3 host_eye;\n"
      "uniform vec3 host_target;\n"
      "uniform vec3 host_up;\n"
      "uniform float host_fov;\n"
      "out vec4 host_color;\n"
      "float host_march(vec3 ro, vec3 rd) {\n"
      "  float t = 0.0;\n"
      "  for (int i = 0; i < HOST_MAX_STEPS; ++i) {\n"
      "    float d = sceneSDF(ro + rd * t);\n"
      "    if (d < HOST_EPSILON * (HOST_RELATIVE == 1 ? max(t, 1.0) : 1.0)) return t;\n"
      "    t += d * HOST_STEP;\n"
      "    if (t > HOST_MAX_DISTANCE) break;\n"
      "  }\n"
      "  return -1.0;\n"
      "}\n"
      "vec3 host_normal(vec3 p) {\n"
      "  const float h = 0.0005;\n"
      "  vec3 g = vec3(sceneSDF(p + vec3(h, 0, 0)) - sceneSDF(p - vec3(h, 0, 0)),\n"
      "                sceneSDF(p + vec3(0, h, 0)) - sceneSDF(p - vec3(0, h, 0)),\n"
      "                sceneSDF(p + vec3(0, 0, h)) - sceneSDF(p - vec3(0, 0, h)));\n"
      "  return length(g) > 0.0 ? normalize(g) : vec3(0, 1, 0);\n"
      "}\n"
      "void main() {\n"
      "  vec2 uv = (2.0 * gl_FragCoord.xy - host_resolution) / host_resolution.y;\n"
      "  vec3 forward = normalize(host_target - host_eye);\n"
      "  vec3 right = normalize(cross(forward, host_up));\n"
      "  vec3 up = cross(right, forward);\n"
      "  vec3 rd = normalize(uv.x * right + uv.y * up + forward / tan(radians(host_fov) * 0.5));\n"
      "  vec3 color = mix(HOST_BOTTOM, HOST_TOP, 0.5 + 0.5 * rd.y);\n"
      "  float t = host_march(host_eye, rd);\n"
      "  if (t >= 0.0) {\n"
      "    vec3 p = host_eye + rd * t;\n"
      "    vec3 n = host_normal(p);\n"
      "#if HOST_HAS_COLOR\n"
      "    vec3 albedo = sceneColor(p);\n"
      "#else\n"
      "    vec3 albedo = vec3(0.8);  // spec/nodes.md, \"Colour\": the grey of a scene without colour\n"
      "#endif\n"
      "    vec3 light = albedo * HOST_AMBIENT;\n"
      "#if HOST_LIGHTS > 0\n"
      "    light += albedo * host_light_color0 * max(dot(n, host_light_dir0), 0.0);\n"
      "#endif\n"
      "#if HOST_LIGHTS > 1\n"
      "    light += albedo * host_light_color1 * max(dot(n, host_light_dir1), 0.0);\n"
      "#endif\n"
      "#if HOST_LIGHTS > 2\n"
      "    light += albedo * host_light_color2 * max(dot(n, host_light_dir2), 0.0);\n"
      "#endif\n"
      "#if HOST_LIGHTS > 3\n"
      "    light += albedo * host_light_color3 * max(dot(n, host_light_dir3), 0.0);\n"
      "#endif\n"
      "    color = light;\n"
      "    if (HOST_FOG > 0.0) color = mix(color, HOST_FOG_COLOR, 1.0 - exp(-HOST_FOG * t));\n"
      "  }\n"
      "  host_color = vec4(pow(clamp(color, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);\n"
      "}\n";
  size_t size = strlen(head) + strlen(snippet) + strlen(kBody) + 2;
  char* text = malloc(size);
  if (!text) die(1, "out of memory");
  snprintf(text, size, "%s%s\n%s", head, snippet, kBody);
  return text;
}

/* ---- Uniforms from the JSON. ---- */

static const json_value* entry_of(const json_value* list, const char* param, const char* role) {
  for (size_t i = 0; i < list->count; ++i)
    if (strcmp(json_string(&list->items[i], "param"), param) == 0 && strcmp(json_string(&list->items[i], "role"), role) == 0)
      return &list->items[i];
  return NULL;
}

/* The vec3 list of an array entry's default ([[x, y, z], ...]), plus `shift`; returns the count. */
static size_t vec3_list(const json_value* e, const double shift[3], double** out) {
  const json_value* d = json_get(e, "default");
  if (!d || d->type != JSON_ARRAY) die(1, "%s: no default list", json_string(e, "name"));
  *out = calloc(3 * d->count + 3, sizeof **out);
  for (size_t i = 0; i < d->count; ++i) {
    const json_value* v = &d->items[i];
    if (v->type != JSON_ARRAY || v->count != 3) die(1, "%s: default %zu is no [x, y, z]", json_string(e, "name"), i);
    for (int a = 0; a < 3; ++a) (*out)[3 * i + a] = v->items[a].number + shift[a];
  }
  return d->count;
}

static float* to_floats(const double* v, size_t n) {
  float* f = malloc((n ? n : 1) * sizeof *f);
  for (size_t i = 0; i < n; ++i) f[i] = (float)v[i];
  return f;
}

/* Rounded outward to float: the largest float not above x (down) or the smallest not below it. */
static float float_down(double x) {
  float f = (float)x;
  return (double)f > x ? nextafterf(f, -INFINITY) : f;
}
static float float_up(double x) {
  float f = (float)x;
  return (double)f < x ? nextafterf(f, INFINITY) : f;
}

/* The groups uniform recomputed by the rule the entry states ("group_size", "group_padding"). */
static float* group_boxes(const json_value* groups, const double* positions, size_t active) {
  const json_value* pad = json_get(groups, "group_padding");
  size_t size = (size_t)json_number(groups, "group_size", 0);
  size_t count = (size_t)json_number(groups, "array_size", 0) / 2;
  double scale = json_number(pad, "scale", -1), empty = json_number(pad, "empty", -1);
  if (size == 0 || count == 0 || scale < 0 || empty < 0) die(1, "%s: no group_size or group_padding", json_string(groups, "name"));
  float* out = malloc(6 * count * sizeof *out);
  for (size_t g = 0; g < count; ++g) {
    size_t first = g * size, last = first + size < active ? first + size : active;
    for (int a = 0; a < 3; ++a) {
      if (first >= last) {
        out[6 * g + a] = out[6 * g + 3 + a] = (float)empty;
        continue;
      }
      double lo = INFINITY, hi = -INFINITY;
      for (size_t i = first; i < last; ++i) lo = fmin(lo, positions[3 * i + a]), hi = fmax(hi, positions[3 * i + a]);
      double p = scale * fmax(1.0, fmax(fabs(lo), fabs(hi)));
      out[6 * g + a] = float_down(lo - p);
      out[6 * g + 3 + a] = float_up(hi + p);
    }
  }
  return out;
}

static GLint location(GLuint program, const char* name) { return glGetUniformLocation(program, name); }

/* Sets every entry marked must_be_set (but `skip`); returns the tables' texture (0: none). */
static GLuint set_uniforms(GLuint program, const json_value* doc, const options* o) {
  const json_value* list = json_get(doc, "uniforms");
  GLuint texture = 0;
  int moved = o->shift[0] != 0 || o->shift[1] != 0 || o->shift[2] != 0;
  for (size_t i = 0; i < list->count; ++i) {
    const json_value* e = &list->items[i];
    const char* name = json_string(e, "name");
    const char* type = json_string(e, "type");
    const char* role = json_string(e, "role");
    const json_value* must = json_get(e, "must_be_set");
    if (!must || must->type != JSON_BOOL) die(1, "%s: no must_be_set in the uniforms JSON", name);
    if (!must->number) continue; /* its declaration holds its default */
    if (o->skip && strcmp(o->skip, name) == 0) {
      fprintf(stderr, "sdfc-test-host: leaving %s unset (--skip)\n", name);
      continue;
    }
    const json_value* d = json_get(e, "default");
    GLint at = location(program, name);
    if (strcmp(role, "tables") == 0) {
      /* RGBA32F, nearest, one level, on the unit the JSON names (the sampler's value). */
      int unit = (int)json_number(e, "unit", -1);
      const json_value* texels = json_get(e, "texels");
      int w = (int)json_number(e, "width", 0), h = (int)json_number(e, "height", 0);
      if (unit < 0 || !texels || texels->count != (size_t)w * (size_t)h * 4) die(1, "%s: bad unit or texels", name);
      float* data = malloc(texels->count * sizeof *data);
      for (size_t k = 0; k < texels->count; ++k) data[k] = (float)texels->items[k].number;
      glActiveTexture(GL_TEXTURE0 + (GLenum)unit);
      glGenTextures(1, &texture);
      glBindTexture(GL_TEXTURE_2D, texture);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT, data);
      glActiveTexture(GL_TEXTURE0);
      glUniform1i(at, unit);
      free(data);
    } else if (strcmp(role, "groups") == 0) {
      const json_value* of = NULL;
      for (size_t k = 0; k < list->count; ++k)
        if (strcmp(json_string(&list->items[k], "name"), json_string(e, "of")) == 0) of = &list->items[k];
      const json_value* count = entry_of(list, json_string(e, "param"), "count");
      if (!of || !count) die(1, "%s: no positions entry (\"of\") or count entry", name);
      double* positions = NULL;
      size_t n = vec3_list(of, o->shift, &positions);
      size_t active = (size_t)json_number(count, "default", 0);
      if (active > n) die(1, "%s: count %zu above the %zu default positions", name, active, n);
      float* boxes = group_boxes(e, positions, active);
      double* given = NULL;
      const double no_shift[3] = {0, 0, 0};
      size_t given_n = vec3_list(e, no_shift, &given);
      if (!moved) {
        int same = given_n == (size_t)json_number(e, "array_size", 0);
        for (size_t k = 0; same && k < 3 * given_n; ++k) same = boxes[k] == (float)given[k];
        if (!same) die(1, "%s: the group boxes computed by the JSON's rule differ from its default", name);
        fprintf(stderr, "sdfc-test-host: %s by the JSON's rule is its default, bit for bit\n", name);
      }
      glUniform3fv(at, (GLsizei)(json_number(e, "array_size", 0)), boxes);
      free(positions), free(boxes), free(given);
    } else if (json_get(e, "array_size")) {
      double* values = NULL;
      const double no_shift[3] = {0, 0, 0};
      size_t n = vec3_list(e, strcmp(role, "param") == 0 ? o->shift : no_shift, &values);
      float* f = to_floats(values, 3 * n);
      if (n) glUniform3fv(at, (GLsizei)n, f);
      free(values), free(f);
    } else if (strcmp(type, "float") == 0 && d && d->type == JSON_NUMBER) {
      glUniform1f(at, (float)d->number);
    } else if (strcmp(type, "int") == 0 && d && d->type == JSON_NUMBER) {
      glUniform1i(at, (int)d->number);
    } else if (strcmp(type, "vec3") == 0 && d && d->type == JSON_ARRAY && d->count == 3) {
      glUniform3f(at, (float)d->items[0].number, (float)d->items[1].number, (float)d->items[2].number);
    } else if (strcmp(type, "vec2") == 0 && d && d->type == JSON_ARRAY && d->count == 2) {
      glUniform2f(at, (float)d->items[0].number, (float)d->items[1].number);
    } else {
      die(1, "%s: a %s the host cannot set from its default", name, type);
    }
    fprintf(stderr, "sdfc-test-host: set %s (%s)\n", name, role);
  }
  return texture;
}

static void camera_vec3(const json_value* camera, const char* key, float out[3]) {
  const json_value* v = json_get(camera, key);
  if (!v || v->type != JSON_ARRAY || v->count != 3) die(1, "the uniforms JSON's camera has no %s [x, y, z]", key);
  for (int a = 0; a < 3; ++a) out[a] = (float)v->items[a].number;
}

int main(int argc, char** argv) {
  options o;
  parse_options(argc, argv, &o);
  char* json_text = read_text(o.uniforms_path);
  char* snippet = read_text(o.snippet_path);
  json_value doc;
  char error[256];
  if (!json_parse(json_text, &doc, error, sizeof error)) die(1, "%s: %s", o.uniforms_path, error);
  if (strcmp(json_string(&doc, "target"), "glsl410") != 0) die(1, "%s: target is not glsl410", o.uniforms_path);
  const json_value* has_color = json_get(&doc, "has_color");
  const json_value* camera = json_get(&doc, "camera");
  if (!has_color || has_color->type != JSON_BOOL || !camera || !json_get(&doc, "uniforms"))
    die(1, "%s: no has_color, camera or uniforms", o.uniforms_path);
  double lipschitz = json_number(&doc, "lipschitz", 0);
  if (!(lipschitz >= 1)) die(1, "%s: no lipschitz bound", o.uniforms_path);

  create_context();
  char* fragment = fragment_source(&o, snippet, (int)has_color->number, lipschitz);
  GLuint program = glCreateProgram();
  glAttachShader(program, compile_stage(GL_VERTEX_SHADER, kVertexShader));
  glAttachShader(program, compile_stage(GL_FRAGMENT_SHADER, fragment));
  glLinkProgram(program);
  GLint linked = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &linked);
  if (!linked) die(1, "the program does not link");
  glUseProgram(program);
  GLuint texture = set_uniforms(program, &doc, &o);
  float eye[3], target[3], up[3];
  camera_vec3(camera, "position", eye);
  camera_vec3(camera, "target", target);
  camera_vec3(camera, "up", up);
  glUniform3fv(location(program, "host_eye"), 1, eye);
  glUniform3fv(location(program, "host_target"), 1, target);
  glUniform3fv(location(program, "host_up"), 1, up);
  glUniform1f(location(program, "host_fov"), (float)json_number(camera, "fov", 45));
  glUniform2f(location(program, "host_resolution"), (float)o.width, (float)o.height);

  GLuint fbo, colour, vao;
  glGenRenderbuffers(1, &colour);
  glBindRenderbuffer(GL_RENDERBUFFER, colour);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, o.width, o.height);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) die(1, "framebuffer incomplete");
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glViewport(0, 0, o.width, o.height);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  unsigned char* pixels = malloc((size_t)o.width * (size_t)o.height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, o.width, o.height, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
  GLenum gl_error = glGetError();
  if (gl_error != GL_NO_ERROR) die(1, "GL error 0x%04X", (unsigned)gl_error);

  FILE* out = fopen(o.out_path, "wb");
  if (!out) die(1, "cannot write %s", o.out_path);
  fprintf(out, "P6\n%d %d\n255\n", o.width, o.height);
  for (int y = o.height - 1; y >= 0; --y) /* GL's rows run bottom up; PPM's top down */
    for (int x = 0; x < o.width; ++x) fwrite(pixels + 4 * ((size_t)y * (size_t)o.width + (size_t)x), 1, 3, out);
  if (fclose(out) != 0) die(1, "cannot write %s", o.out_path);
  if (texture) glDeleteTextures(1, &texture);
  free(pixels), free(fragment), free(snippet), free(json_text);
  json_free(&doc);
  return 0;
}
