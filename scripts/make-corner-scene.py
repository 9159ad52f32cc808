#!/usr/bin/env python3
"""Writes scenes/showcase/round-the-corner.json: a corridor that turns 90 degrees left inside a
rotating region, built along the path a body walking in down its middle takes (SPEC 3.4), so
that from its door you see round the corner, and walking on you turn with it.

The region's axis a is the corner's bisector, (-1, 0, -1)/sqrt(2): a body heading anywhere
between -z and -x gains axial distance as it goes, so it turns the whole 90 degrees over the
region's length L. The law turns a body by axial distance alone, so bodies entering side by
side follow copies of one curve shifted across the axis (along w = (1, 0, -1)/sqrt(2)): the
corridor's walls are the middle's curve shifted by -+half_width along w."""
import json
import math
import os

L = 800.0                       # the region's length along its axis: the turn is 90 degrees over it
HALF_WIDTH = 150.0              # of the straight corridors, square to their walls
SHIFT = HALF_WIDTH * math.sqrt(2)  # the same walls, shifted along w
FLOOR, ROOF, THICK = -200.0, 120.0, 20.0
A = (-1 / math.sqrt(2), 0.0, -1 / math.sqrt(2))
W = (1 / math.sqrt(2), 0.0, -1 / math.sqrt(2))


def heading(psi):
    return (-math.sin(psi), 0.0, -math.cos(psi))


def middle(steps=64):
    """The middle's curve from the region's entry (origin) by axial distance u: the heading turns
    by (pi/2) u / L and the curve advances 1 / (a . heading) per unit of u (midpoint rule)."""
    points, du = [(0.0, 0.0, 0.0)], L / steps
    for i in range(steps):
        psi = math.pi / 2 * (i + 0.5) / steps
        h = heading(psi)
        ds = du / (A[0] * h[0] + A[2] * h[2])
        x, _, z = points[-1]
        points.append((x + h[0] * ds, 0.0, z + h[2] * ds))
    return points


def shifted(points, s):
    return [(x + s * W[0], y, z + s * W[2]) for x, y, z in points]


def polyline_obj(path, strips):
    """An OBJ of quad strips: each strip a list of (bottom, top) point pairs, textured by length
    along it and height, 100 units to a texture repeat."""
    lines, vertex, uv = ["# made by scripts/make-corner-scene.py"], 0, 0
    for strip in strips:
        along = 0.0
        for i, (bottom, top) in enumerate(strip):
            if i:
                along += math.dist(strip[i - 1][0], bottom)
            lines += [f"v {bottom[0]:.6f} {bottom[1]:.6f} {bottom[2]:.6f}", f"v {top[0]:.6f} {top[1]:.6f} {top[2]:.6f}"]
            lines += [f"vt {along / 100:.6f} 0", f"vt {along / 100:.6f} {math.dist(bottom, top) / 100:.6f}"]
        for i in range(len(strip) - 1):
            a, b, c, d = (vertex + 2 * i + k + 1 for k in range(4))
            ta, tb, tc, td = (uv + 2 * i + k + 1 for k in range(4))
            lines.append(f"f {a}/{ta} {c}/{tc} {d}/{td} {b}/{tb}")
        vertex += 2 * len(strip)
        uv += 2 * len(strip)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    curve = middle()
    end = curve[-1]
    out_end = 900.0  # the straight corridor beyond, heading -x
    here = os.path.dirname(os.path.abspath(__file__))
    models = os.path.join(here, "..", "scenes", "showcase", "models", "corner")
    os.makedirs(models, exist_ok=True)
    # Each wall: straight in from the door at z = 400 to where its copy of the middle starts (on
    # the entry plane a . p = 0), along that copy, and straight out along -x.
    walls, tops = [], []
    for sign in (-1, 1):
        wall = shifted(curve, sign * SHIFT)
        line = [(wall[0][0], 0.0, 400.0)] + wall + [(end[0] - out_end, 0.0, wall[-1][2])]
        walls.append([((x, FLOOR, z), (x, ROOF, z)) for x, _, z in line])
        tops.append(line)
    polyline_obj(os.path.join(models, "walls.obj"), walls)
    # The roof: across from the left wall's line to the right one's, point for point.
    polyline_obj(os.path.join(models, "roof.obj"),
                 [[((l[0], ROOF, l[2]), (r[0], ROOF, r[2])) for l, r in zip(tops[0], tops[1])]])
    objects = [{"name": "floor", "material": "floor",
                "mesh": {"quad": {"min": [-2600, FLOOR, -2200], "max": [1000, FLOOR, 1000], "facing": "+y"}, "uv_scale": 200}},
               {"name": "walls", "material": "wall", "mesh": {"obj": "models/corner/walls.obj"}},
               {"name": "roof", "material": "roof", "mesh": {"obj": "models/corner/roof.obj"}}]
    far = (end[0] - out_end, 0, end[2])
    objects.append({"name": "end wall", "material": "wall",
                    "mesh": {"box": {"min": [far[0] - THICK, FLOOR, far[2] - HALF_WIDTH - THICK],
                                     "max": [far[0], ROOF, far[2] + HALF_WIDTH + THICK]}, "uv_scale": 100}})
    objects.append({"name": "Spot", "material": "spot",
                    "mesh": {"obj": "models/spot/spot_triangulated.obj",
                             "transform": {"scale": 120, "rotation": {"axis": [0, 1, 0], "angle_deg": 270},
                                           "translation": [far[0] + 150, -111.6, far[2]]}}})
    scene = {
        "format": "bolyai-scene/1",
        "name": "Round the corner",
        "description": "A corridor that turns 90 degrees left, inside a rotating region whose axis is the corner's bisector: walking in, your heading turns as you go (90 degrees over the region's 800 units along its axis), and the corridor is built along the way that takes you. Light obeys the same law, so from the door the corridor looks straight, and Spot the cow, round the corner at its far end, is in plain sight.",
        "hint": "Look down the corridor ahead: the cow at its end stands round a corner. Walk in and you turn with the corridor without touching the mouse.",
        "floor_y": FLOOR,
        "start": {"position": [0, 0, 700], "yaw_deg": 0, "pitch_deg": 0},
        "sky": {"procedural": "stars"},
        "textures": {"spot": {"file": "models/spot/spot_texture.png"}, "tiles": {"procedural": "tiles"},
                     "wall": {"procedural": "bricks"}, "roof": {"procedural": "wall"}},
        "materials": {"spot": {"texture": "spot", "ka": 1, "kd": 0.9, "ks": 0.25, "ns": 30},
                      "floor": {"texture": "tiles", "ka": 1, "kd": 0.9, "ks": 0.1, "ns": 20},
                      "wall": {"texture": "wall", "ka": 1, "kd": 0.9, "ks": 0.2, "ns": 20},
                      "roof": {"texture": "roof", "ka": 1, "kd": 0.9, "ks": 0.1, "ns": 10}},
        "objects": objects,
        "lights": [{"type": "distant", "direction": [-0.4, -1, -0.6], "intensity": 0.6},
                   {"type": "point", "position": [0, -20, 500], "intensity": 800000},
                   {"type": "point", "position": [end[0] - 300, 50, end[2]], "intensity": 1500000},
                   {"type": "point", "position": [curve[32][0], 50, curve[32][2]], "intensity": 1500000}],
        "regions": [{"name": "corner", "kind": "rotating",
                     "mesh": {"box": {"min": [-1200, FLOOR - 5, -L], "max": [1200, ROOF + 5, 0]},
                              "transform": {"rotation": {"axis": [0, 1, 0], "angle_deg": 45}}},
                     "axis": [A[0], A[1], A[2]], "angle_deg": 90, "body_axis": [0, 1, 0], "length": L}],
    }
    path = os.path.join(here, "..", "scenes", "showcase", "round-the-corner.json")
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
