#!/usr/bin/env python3
"""The web outputs in headless Chromium (Debian's chromium; WebGL2 through SwiftShader on the CPU).

For each scene: `sdfc compile --html --module`, then
  - the page (with ?bare, the panel hidden) is screenshotted at W x H and must match `sdfc render`
    at the same size;
  - a harness page imports the ES module (from a data: URL), compiles its two sources after a
    "#version 300 es" line, sets every uniform from the module's `uniforms` object as three.js
    would (animated params from its animatedValue at the scene's time), uploads the union tables
    through its tablesTexture, draws, and must match too.
A scene written here animates two params (a bounce and a wrap): the page draws it with ?time=T and
is held to `sdfc render --time T`, and its sliders' readouts must show the values at T (the spec's
formula, spec/scene-format.md "animate", computed here in Python).
Both pages set document.title to "sdfc: drawn" once drawn ("sdfc: error" and a message otherwise).
Match: at most 2% of pixels have a channel more than 16 levels apart. SwiftShader and llvmpipe
round differently only where a ray grazes an edge (measured 2026-12-17: 0.00% of primitives.json's
pixels, 0.01% of the city's, 0.26% of the balls'), so 2% passes them and fails a wrong uniform,
camera or texture, which changes much of the image (the page's slider panel left showing over the
balls: 17%).
Exit 77 (ctest: skipped) when Chromium is not installed or cannot start, saying why; 1 on a failure."""
import base64
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from images import far_off_fraction, read_png  # noqa: E402  (the suite's PNG reader and comparison)

if sys.argv[1:2] == ["--list-test-names-only"]:  # tests/check_ctest_entries.py asks what this checks
    print("pages_draw_what_render_draws")
    sys.exit(0)

# ctest runs it with no arguments: sdfc from SDFC_BINARY, the source tree this file is in.
source_dir = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sdfc = sys.argv[1] if len(sys.argv) > 1 else os.environ.get("SDFC_BINARY", os.path.join(source_dir, "build", "sdfc"))
W, H = 320, 240
# (name, time in seconds): plain, vec3 arrays with instance groups, a tables texture, animated params.
SCENES = [("primitives", None), ("bouncy_balls", None), ("city", None), ("animated", 3.7)]
# Two spheres whose radii follow time; at 3.7 s the bounce is on its way back (r 1.02) and the wrap
# has restarted (s 1.11): a formula that does not bounce or wrap draws 0.78 or 2.31 instead.
ANIMATED = {"version": 1, "render": {"camera": {"position": [0, 2, 7], "target": [0, 0, 0], "fov": 45}},
            "params": {"r": {"type": "float", "default": 0.5, "min": 0.3, "max": 1.5, "animate": {"rate": 0.4, "mode": "bounce"}},
                       "s": {"type": "float", "default": 1.2, "min": 0.2, "max": 1.4, "animate": {"rate": 0.3}}},
            "root": {"op": "union", "children": [
                {"op": "translate", "offset": [-1.6, 0, 0], "child": {"op": "sphere", "radius": {"param": "r"}}},
                {"op": "translate", "offset": [1.6, 0, 0], "child": {"op": "sphere", "radius": {"param": "s"}}}]}}


def animated_value(p, t):
    """Param::value_at as spec/scene-format.md states it ("animate"), independently of the page's."""
    lo, span, x = p["min"], p["max"] - p["min"], p["default"] - p["min"] + p["animate"]["rate"] * t
    mod = lambda a, b: a - b * math.floor(a / b)
    return lo + span - abs(mod(x, 2 * span) - span) if p["animate"].get("mode") == "bounce" else lo + mod(x, span)


chromium = shutil.which("chromium") or shutil.which("chromium-browser")
if not chromium:
    print("skipped: chromium is not installed (bash scripts/install-deps.sh --with-tests installs it)")
    sys.exit(77)
work = tempfile.mkdtemp(prefix="sdfc-web-")


def browse(url, png):
    """Screenshots `url` at W x H; returns the page's final title."""
    r = subprocess.run([chromium, "--headless=new", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                        "--hide-scrollbars", "--force-device-scale-factor=1", f"--window-size={W},{H}",
                        "--virtual-time-budget=20000", f"--screenshot={png}", "--dump-dom", url],
                       capture_output=True, text=True, timeout=180)
    title = r.stdout.split("<title>", 1)[1].split("</title>", 1)[0] if "<title>" in r.stdout else ""
    status = r.stdout.split('id="sdfc-status"', 1)[1].split("</div>", 1)[0] if 'id="sdfc-status"' in r.stdout else ""
    return r.returncode, title, status, r.stderr, r.stdout


# Can Chromium start at all (and give WebGL2)?
probe = os.path.join(work, "probe.html")
with open(probe, "w") as f:
    f.write("<!doctype html><title>x</title><script>document.title = "
            "document.createElement('canvas').getContext('webgl2') ? 'webgl2' : 'no webgl2';</script>")
try:
    rc, title, _, err, _ = browse("file://" + probe, os.path.join(work, "probe.png"))
except (OSError, subprocess.TimeoutExpired) as e:
    print(f"skipped: chromium cannot start: {e}")
    sys.exit(77)
if rc != 0 or title != "webgl2":
    print(f"skipped: chromium cannot start with WebGL2 (exit {rc}, title {title!r}): {err.strip()[-500:]}")
    sys.exit(77)

failures = 0
for name, time in SCENES:
    scene = os.path.join(source_dir, "examples", name + ".json")
    if name == "animated":
        scene = os.path.join(work, "animated.json")
        with open(scene, "w") as f:
            json.dump(ANIMATED, f)
    page, module = os.path.join(work, name + ".html"), os.path.join(work, name + ".mjs")
    reference = os.path.join(work, name + "-render.png")
    at = ["--time", str(time)] if time is not None else []
    c = subprocess.run([sdfc, "compile", scene, "-o", "/dev/null", "--html", page, "--module", module], capture_output=True, text=True)
    r = subprocess.run([sdfc, "render", scene, "-o", reference, "--width", str(W), "--height", str(H)] + at,
                       capture_output=True, text=True)
    if c.returncode != 0 or r.returncode != 0:
        print(f"{name}: compile exited {c.returncode}, render {r.returncode}: {c.stderr}{r.stderr}")
        failures += 1
        continue
    expected = read_png(reference)
    # The module, imported by a harness the way an engine would use it.
    module_url = "data:text/javascript;base64," + base64.b64encode(open(module, "rb").read()).decode()
    harness = os.path.join(work, name + "-module.html")
    with open(harness, "w") as f:
        f.write("""<!doctype html><html><head><title>loading</title><style>body{margin:0}canvas{display:block}</style></head>
<body><canvas id="c" width="%d" height="%d"></canvas><div id="sdfc-status"></div><script type="module">
const status = document.getElementById("sdfc-status");
try {
  const m = await import("%s");
  const gl = document.getElementById("c").getContext("webgl2", { preserveDrawingBuffer: true, antialias: false });
  const program = gl.createProgram();
  for (const [type, source] of [[gl.VERTEX_SHADER, m.vertexShader], [gl.FRAGMENT_SHADER, m.fragmentShader]]) {
    const s = gl.createShader(type);
    gl.shaderSource(s, "#version " + m.glslVersion + "\\n" + source);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
    gl.attachShader(program, s);
  }
  gl.linkProgram(program);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(program));
  gl.useProgram(program);
  gl.bindVertexArray(gl.createVertexArray());
  m.uniforms.sdfc_resolution.value = [%d, %d];
  for (const u of m.uniformList) {
    if (u.role === "tables") {  // unit 0, where the sampler uniform's default points
      gl.activeTexture(gl.TEXTURE0);
      if (!m.tablesTexture(gl)) throw new Error("tablesTexture made no texture of a tables entry");
      continue;
    }
    if (u.animate) m.uniforms[u.name].value = m.animatedValue(u, %s);
    const loc = gl.getUniformLocation(program, u.array_size ? u.name + "[0]" : u.name);
    if (loc === null) continue;
    const v = [m.uniforms[u.name].value].flat();
    if (u.type === "float") gl.uniform1fv(loc, v);
    else if (u.type === "int") gl.uniform1i(loc, v[0]);
    else if (u.type === "vec2") gl.uniform2fv(loc, v);
    else gl.uniform3fv(loc, v);
  }
  gl.viewport(0, 0, %d, %d);
  gl.drawArrays(gl.TRIANGLES, 0, 3);
  if (gl.getError() !== gl.NO_ERROR) throw new Error("WebGL error");
  document.title = "sdfc: drawn";
} catch (e) {
  status.textContent = String(e);
  document.title = "sdfc: error";
}
</script></body></html>
""" % (W, H, module_url, W, H, time or 0, W, H))
    held = f"&time={time}" if time is not None else ""
    for what, url in (("page", "file://" + page + "?bare" + held), ("module", "file://" + harness)):
        shot = os.path.join(work, f"{name}-{what}.png")
        rc, title, status, err, dom = browse(url, shot)
        if title != "sdfc: drawn" or not os.path.exists(shot):
            print(f"{name} {what}: not drawn (exit {rc}, title {title!r}, status {status!r}): {err.strip()[-300:]}")
            failures += 1
            continue
        if what == "page" and time is not None:
            # Each animated param's slider readout (<output>, 4 significant digits: at most 5e-4 of
            # the value off) shows its value at the held time.
            for pname, p in ANIMATED["params"].items():
                shown = re.search(r"<label>" + pname + r" <input[^>]*> <output>([^<]*)</output>", dom)
                want = animated_value(p, time)
                if not shown or abs(float(shown.group(1)) - want) > 5e-4 * abs(want):
                    print(f"{name} page: the slider of {pname} shows {shown.group(1) if shown else 'nothing'}, not {want:.4g}")
                    failures += 1
        off = far_off_fraction(read_png(shot), expected)
        print(f"{name} {what}: {100 * off:.2f}% of pixels more than 16 levels from sdfc render")
        if off > 0.02:
            print(f"{name} {what}: FAILED (more than 2%); kept in {work}")
            failures += 1
if failures == 0:
    shutil.rmtree(work)
sys.exit(1 if failures else 0)
