#!/usr/bin/env python3
"""Writes a static city of N objects as an sdfc scene (version 1): one top-level union of a floor
plane and N translated primitives (boxes, rounded boxes, cylinders, cones, spheres, tori,
octahedra, ellipsoids, capsules) on a jittered grid, taller towards the centre, some rotated, with
a lit render block whose camera looks over the whole city.

    python3 scripts/gen-city.py --count 1000 --seed 1 --out examples/city.json

The output depends on --seed and --count only (the standard library's random is not used: a
splitmix64 stream and integer arithmetic, every number a multiple of 0.001), so
bench/city_scene.cpp, which builds the same scene for `sdfc bench`, writes the same bytes;
tests/bench_test.cpp holds the two to that.
"""
import argparse
import sys

MASK = (1 << 64) - 1


class Rng:
    """splitmix64: the same stream as bench/city_scene.cpp's."""

    def __init__(self, seed):
        self.state = seed & MASK

    def next(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        return z ^ (z >> 31)

    def int(self, lo, hi):
        """A whole number in [lo, hi]."""
        return lo + self.next() % (hi - lo + 1)


def num(m):
    """m thousandths as a JSON number: 1500 -> 1.5, -50 -> -0.05, 2000 -> 2."""
    sign = "-" if m < 0 else ""
    m = abs(m)
    whole, frac = divmod(m, 1000)
    if frac == 0:
        return sign + str(whole)
    return sign + str(whole) + "." + ("%03d" % frac).rstrip("0")


def vec(a, b, c):
    return "[" + num(a) + ", " + num(b) + ", " + num(c) + "]"


# Kinds and their weights out of 100: mostly buildings.
KINDS = [("box", 34), ("round_box", 14), ("capped_cylinder", 12), ("capped_cone", 8), ("sphere", 7),
         ("torus", 7), ("octahedron", 6), ("ellipsoid", 7), ("capsule", 5)]

SPACING = 4000  # grid pitch, thousandths
JITTER = 500    # each object moves up to this far from its cell centre on x and z
MIN_HALF, MAX_HALF = 400, 1400  # footprint half width: neighbours never overlap unrotated


def pick_kind(rng):
    r = rng.int(0, 99)
    for name, weight in KINDS:
        if r < weight:
            return name
        r -= weight
    raise AssertionError("weights add up to 100")


def city(count, seed):
    rng = Rng(seed)
    side = 1
    while side * side < count:
        side += 1
    rows = (count + side - 1) // side
    # Heights: up to 1 + 5 units of half height at the centre, falling off to 1 at the rim.
    r2 = (side * side + rows * rows) // 4 + 1
    children = []
    for i in range(count):
        col, row = i % side, i // side
        x = (2 * col - (side - 1)) * SPACING // 2 + rng.int(0, 2 * JITTER) - JITTER
        z = (2 * row - (rows - 1)) * SPACING // 2 + rng.int(0, 2 * JITTER) - JITTER
        dc, dr = 2 * col - (side - 1), 2 * row - (rows - 1)
        d2 = (dc * dc + dr * dr) // 4
        tall = 1000 + 5000 * max(0, r2 - d2) // r2
        kind = pick_kind(rng)
        w = rng.int(MIN_HALF, MAX_HALF)
        d = rng.int(MIN_HALF, MAX_HALF)
        h = rng.int(300, tall)
        turn = rng.int(0, 99)
        angle = rng.int(5, 85)
        rotate = None  # (axis or euler text, angle or None)
        if kind == "box":
            shape = '{"op": "box", "half_size": %s}' % vec(w, h, d)
            y = h
            if turn < 40:
                rotate = ("axis", angle)
        elif kind == "round_box":
            rr = min(w, h, d) // 4
            shape = '{"op": "round_box", "half_size": %s, "radius": %s}' % (vec(w - rr, h - rr, d - rr), num(rr))
            y = h
            if turn < 40:
                rotate = ("axis", angle)
        elif kind == "capped_cylinder":
            shape = '{"op": "capped_cylinder", "half_height": %s, "radius": %s}' % (num(h), num(w))
            y = h
        elif kind == "capped_cone":
            shape = '{"op": "capped_cone", "half_height": %s, "bottom_radius": %s, "top_radius": %s}' % (
                num(h), num(w), num(w * (turn % 60) // 100))
            y = h
        elif kind == "sphere":
            shape = '{"op": "sphere", "radius": %s}' % num(w)
            y = w
        elif kind == "torus":
            minor = w // 4
            major = w - minor
            shape = '{"op": "torus", "major_radius": %s, "minor_radius": %s}' % (num(major), num(minor))
            if turn < 50:  # standing on its rim, turned about y
                rotate = ("euler", angle)
                y = w
            else:
                y = minor
        elif kind == "octahedron":
            shape = '{"op": "octahedron", "size": %s}' % num(w)
            y = w
            if turn < 40:
                rotate = ("axis", angle)
        elif kind == "ellipsoid":
            shape = '{"op": "ellipsoid", "radii": %s}' % vec(w, h, d)
            y = h
            if turn < 40:
                rotate = ("axis", angle)
        else:  # capsule: a vertical post
            r = w // 2
            shape = '{"op": "capsule", "a": %s, "b": %s, "radius": %s}' % (vec(0, -h, 0), vec(0, h, 0), num(r))
            y = h + r
        if rotate is not None:
            if rotate[0] == "axis":
                shape = '{"op": "rotate", "axis": [0, 1, 0], "angle": %s, "child": %s}' % (num(rotate[1] * 1000), shape)
            else:
                shape = '{"op": "rotate", "euler": %s, "child": %s}' % (vec(90000, rotate[1] * 1000, 0), shape)
        children.append('{"op": "translate", "offset": %s, "child": %s}' % (vec(x, y, z), shape))

    # The camera looks over the city from a corner, above it; everything scales with its extent.
    extent = max(side, rows) * SPACING // 2 + SPACING  # half the city's width, plus a margin
    camera = vec(extent, extent * 8 // 10 + 6000, extent * 15 // 10)
    target = vec(0, 0, -(extent // 5))
    max_distance = extent * 4 + 20000
    fog = num(max(1, 350000 // extent))  # about e^-0.75 over the view's depth
    out = []
    out.append("{")
    out.append('  "version": 1,')
    out.append('  "description": "A generated city of %d objects (python3 scripts/gen-city.py --count %d --seed %d): '
               'varied primitives on a jittered grid, one union over a floor plane.",' % (count, count, seed))
    out.append('  "render": {')
    out.append('    "camera": {"position": %s, "target": %s, "fov": 45},' % (camera, target))
    out.append('    "shading": "lit",')
    out.append('    "lights": [{"direction": [0.5, 0.9, 0.3], "color": [1, 0.96, 0.9], "intensity": 0.85}],')
    out.append('    "ambient": 0.2,')
    out.append('    "shadows": "hard",')
    out.append('    "fog": {"density": %s, "color": [0.62, 0.68, 0.75]},' % fog)
    out.append('    "background": {"top": [0.45, 0.58, 0.75], "bottom": [0.62, 0.68, 0.75]},')
    out.append('    "march": {"max_distance": %s}' % num(max_distance))
    out.append("  },")
    out.append('  "root": {"op": "union", "children": [')
    lines = ['    {"op": "plane", "normal": [0, 1, 0], "offset": 0}'] + ["    " + c for c in children]
    out.append(",\n".join(lines))
    out.append("  ]}")
    out.append("}")
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--count", type=int, default=1000, help="objects besides the floor, 1 to 20000 (default 1000)")
    ap.add_argument("--seed", type=int, default=1, help="random seed, 0 or more (default 1)")
    ap.add_argument("--out", default="-", help="output file (default: standard output)")
    args = ap.parse_args()
    if not 1 <= args.count <= 20000:
        ap.error("--count must be from 1 to 20000")
    if args.seed < 0:
        ap.error("--seed must be 0 or more")
    text = city(args.count, args.seed)
    if args.out == "-":
        sys.stdout.write(text)
    else:
        with open(args.out, "w", encoding="utf-8") as f:
            f.write(text)


if __name__ == "__main__":
    main()
