#!/usr/bin/env python3
"""A host of our own (tests/host/host.c, C11, EGL + libepoxy) against `sdfc render`.

The host knows only the glsl410 snippet and its `--uniforms` JSON: it sets what the JSON marks
"must_be_set" from the defaults, uploads the tables' texture to the JSON's "unit", recomputes the
instance groups by the JSON's "group_size" and "group_padding" (and checks that the rule gives the
JSON's boxes bit for bit), takes its camera from the JSON's "camera", and uses sceneColor where the
JSON says "has_color". Its marcher, normals and shading are its own; the lighting, background, fog
and march limits come from the scene's render block (with the defaults spec/scene-format.md
states), passed on its command line by this script.

Scenes: examples/city.json (a union table in the texture, no colour) and examples/marble_bowl.json
(colour, culled instances over a vec3_array param: the groups uniform); no example has all three.
Each is drawn from a copy written under the build tree that differs from the example in two ways:
no physics block (sdfc render starts the physics world, which moves marbles that start above the
walls into the box, so it would draw them elsewhere than their defaults), and `"shadows": "none"`
(the city's hard shadows: the shadow ray's start offset and threshold are the full shader's own
choices, which spec/ does not state; a host draws its own shadows or none).

Match: at most 0.5% of pixels have a channel more than 16 levels apart (the issue's bound). The
host marches and estimates normals its own way (central differences against sdfc's tetrahedral,
pow(c, 1 / 2.2) against 0.4545), which moves colours by a level or two and flips a few pixels on
silhouettes; a uniform left unset or a wrong camera changes far more (checked below: the host run
with --skip of one must_be_set uniform per scene must miss the bound).

Also: the marbles moved by the host (--shift, group boxes recomputed by the rule) against sdfc render
of the scene with its default positions moved the same way. Stale groups would hide marbles.

Writes under SDFC_HOST_WORK (the build tree); sdfc from SDFC_BINARY, the host from SDFC_TEST_HOST.
Exit 0 when every check passes, 1 otherwise."""
import json
import os
import subprocess
import sys
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from images import far_off_fraction, read_png  # noqa: E402  (the suite's PNG reader and comparison)

if sys.argv[1:2] == ["--list-test-names-only"]:  # tests/check_ctest_entries.py asks what this checks
    print("draws_what_render_draws")
    sys.exit(0)

source_dir = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sdfc = os.environ.get("SDFC_BINARY", os.path.join(source_dir, "build", "sdfc"))
host = os.environ.get("SDFC_TEST_HOST", os.path.join(source_dir, "build", "tests", "sdfc_test_host"))
work = os.environ.get("SDFC_HOST_WORK", os.path.join(source_dir, "build", "tests", "host-out"))
os.makedirs(work, exist_ok=True)
W, H = 320, 240
LIMIT = 0.005
SKIP = {"city": "sdfc_tables", "marble_bowl": "u_marbles"}  # one must_be_set uniform per scene
SHIFT = [0.0, 0.0, 3.0]  # the marbles moved by the host, out of their groups' old boxes (stale boxes: 7% off)
COLOURED = {"city": False, "marble_bowl": True}  # the city is drawn in the default grey

failures = []


def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what, flush=True)
    if not ok:
        failures.append(what)


def read_ppm(path):
    data = open(path, "rb").read()
    magic, size, depth, pixels = data.split(b"\n", 3)
    width, height = map(int, size.split())
    assert magic == b"P6" and depth == b"255" and len(pixels) == 3 * width * height, path
    return width, height, [pixels[3 * width * y:3 * width * (y + 1)] for y in range(height)]


def run(args):
    r = subprocess.run(args, capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        raise RuntimeError(" ".join(args) + f" exited {r.returncode}:\n{r.stdout}{r.stderr}")
    return r


def host_args(render):
    """The render block as the host's options, with the defaults of spec/scene-format.md."""
    args = ["--width", str(W), "--height", str(H), "--ambient", repr(render.get("ambient", 0.2))]
    lights = render.get("lights") or [{"direction": [0.6, 0.8, 0.4]}]  # "lit" without lights: one default light
    for light in lights:
        values = light["direction"] + light.get("color", [1, 1, 1]) + [light.get("intensity", 1)]
        args += ["--light"] + [repr(float(v)) for v in values]
    background = render.get("background", {"top": [0.35, 0.42, 0.52], "bottom": [0.08, 0.09, 0.11]})
    if isinstance(background, list):
        background = {"top": background, "bottom": background}
    args += ["--background"] + [repr(float(v)) for v in background["top"] + background["bottom"]]
    if "fog" in render:
        args += ["--fog", repr(float(render["fog"]["density"]))] + [repr(float(v)) for v in render["fog"]["color"]]
    march = render.get("march", {})
    args += ["--max-steps", str(march.get("max_steps", 256)), "--epsilon", repr(march.get("epsilon", 0.0005)),
             "--max-distance", repr(march.get("max_distance", 200))]
    if march.get("epsilon_mode", "relative") == "absolute":
        args.append("--absolute-epsilon")
    return args


def prepare(name, scene, tag=""):
    """The scene written under the build tree, its snippet, uniforms JSON and sdfc render's image."""
    base = os.path.join(work, name + tag)
    with open(base + ".json", "w") as f:
        json.dump(scene, f)
    run([sdfc, "compile", base + ".json", "--target", "glsl410", "-o", base + ".glsl", "--uniforms", base + ".uniforms.json"])
    run([sdfc, "render", base + ".json", "-o", base + ".render.png", "--width", str(W), "--height", str(H)])
    with open(base + ".uniforms.json") as f:
        return base, json.load(f)


def draw(base, render, extra, out):
    run([host, "--uniforms", base + ".uniforms.json", "--snippet", base + ".glsl", "--out", out] + host_args(render) + extra)
    return read_ppm(out)


def check_scene(name):
    with open(os.path.join(source_dir, "examples", name + ".json")) as f:
        scene = json.load(f)
    scene.pop("physics", None)
    scene.setdefault("render", {})["shadows"] = "none"
    render = scene["render"]
    base, uniforms = prepare(name, scene)

    # What the user had to guess is in the JSON.
    entries = {u["name"]: u for u in uniforms["uniforms"]}
    coloured = "vec3 sceneColor(vec3 p)" in open(base + ".glsl").read()
    check(coloured == COLOURED[name], f"{name}: the snippet {'defines' if coloured else 'has no'} sceneColor")
    check(uniforms.get("has_color") is coloured, f"{name}: has_color is {uniforms.get('has_color')}")
    check(uniforms.get("camera", {}).get("position") == render["camera"]["position"], f"{name}: the JSON's camera is the scene's")
    for u in entries.values():
        array_or_sampler = "array_size" in u or u["type"] == "sampler2D"
        check(u.get("must_be_set") is array_or_sampler,
              f"{name}: {u['name']} must_be_set is {u.get('must_be_set')} (glsl410 initializes scalars and vectors only)")
    if name == "city":
        check(entries.get("sdfc_tables", {}).get("unit") == 0, "city: the tables' texture names its unit")
    else:
        groups = [u for u in entries.values() if u["role"] == "groups"]
        check(len(groups) == 1 and groups[0].get("group_size", 0) > 0 and "group_padding" in groups[0],
              "marble_bowl: the groups uniform states its group size and padding")

    reference = read_png(base + ".render.png")
    drawn = draw(base, render, [], base + ".host.ppm")
    far = far_off_fraction(drawn, reference)
    check(far <= LIMIT, f"{name}: host vs sdfc render: {100 * far:.2f}% of pixels more than 16 levels apart (at most 0.5%)")

    skip = SKIP[name]
    check(entries[skip]["must_be_set"], f"{name}: {skip} is marked must_be_set")
    unset = draw(base, render, ["--skip", skip], base + ".skip.ppm")
    far = far_off_fraction(unset, reference)
    check(far > LIMIT, f"{name}: host without {skip} set differs: {100 * far:.2f}% of pixels (must be above 0.5%)")

    if name == "marble_bowl":
        moved_scene = json.loads(json.dumps(scene))
        marbles = moved_scene["params"]["marbles"]
        marbles["default"] = [[p[a] + SHIFT[a] for a in range(3)] for p in marbles["default"]]
        moved_base, _ = prepare(name, moved_scene, ".moved")
        moved = draw(base, render, ["--shift"] + [repr(v) for v in SHIFT], base + ".shift.ppm")
        far = far_off_fraction(moved, read_png(moved_base + ".render.png"))
        check(far <= LIMIT, f"marble_bowl: marbles moved by the host (groups recomputed) vs sdfc render of them moved: "
                            f"{100 * far:.2f}% of pixels more than 16 levels apart (at most 0.5%)")

for scene_name in ["city", "marble_bowl"]:
    try:
        check_scene(scene_name)
    except (RuntimeError, subprocess.TimeoutExpired, OSError, KeyError, AssertionError) as e:
        check(False, f"{scene_name}: {e}")

if failures:
    print(f"{len(failures)} check(s) failed", file=sys.stderr)
    sys.exit(1)
print("all checks passed")
