#!/usr/bin/env python3
"""Write the shipped objects' meshes (issue 27) as OBJ files, so their geometry
is reproducible and free of licence questions:

- scenes/objects/mug.obj: a mug with a handle, a concave solid. A cup of
  revolution (a 32-gon, outer radius 40 mm, 95 mm tall, 5 mm wall, 8 mm base)
  and a handle of three bars, each 0.1 mm clear of the cup and of each other
  (one rigid object of four closed parts, none overlapping: every surface
  crossing of a line is an entry or an exit).
- scenes/objects/bottle.obj: a bottle of revolution (a 32-gon, 70 mm across,
  240 mm tall, with shoulder and neck), the long object.

Frames: the mesh's own, origin at the centre of the bottom, z up; metres.
Triangles counter-clockwise seen from outside. Run from the repository root:
    python3 tools/gen_objects.py
"""
import math
import pathlib

N = 32


def ring(radius, z):
    # Vertices at (k + 1/2) 2pi/N: a facet of the polygon faces +x.
    return [(radius * math.cos((k + 0.5) * 2 * math.pi / N), radius * math.sin((k + 0.5) * 2 * math.pi / N), z) for k in range(N)]


class Mesh:
    def __init__(self):
        self.v, self.f = [], []

    def add(self, points):
        base = len(self.v)
        self.v.extend(points)
        return base

    def band(self, lower, upper):
        """Side quads between two rings (indices of their first vertex), outward for a wall going up."""
        for k in range(N):
            j = (k + 1) % N
            self.f.append((lower + k, lower + j, upper + j))
            self.f.append((lower + k, upper + j, upper + k))

    def cap(self, centre, rim, up):
        for k in range(N):
            j = (k + 1) % N
            self.f.append((centre, rim + k, rim + j) if up else (centre, rim + j, rim + k))

    def box(self, lo, hi):
        base = self.add([(hi[0] if k & 1 else lo[0], hi[1] if k & 2 else lo[1], hi[2] if k & 4 else lo[2]) for k in range(8)])
        for q in [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]:
            self.f.append((base + q[0], base + q[1], base + q[2]))
            self.f.append((base + q[0], base + q[2], base + q[3]))

    def write(self, path, comment):
        lines = [f"# {c}" for c in comment] + [f"v {x!r} {y!r} {z!r}" for x, y, z in self.v]
        lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in self.f]
        path.write_text("\n".join(lines) + "\n")


def mug():
    ro, ri, height, base, gap = 0.040, 0.035, 0.095, 0.008, 1e-4
    m = Mesh()
    bottom_centre = m.add([(0.0, 0.0, 0.0)])
    o0 = m.add(ring(ro, 0.0))
    o1 = m.add(ring(ro, height))
    i1 = m.add(ring(ri, height))
    i0 = m.add(ring(ri, base))
    inner_centre = m.add([(0.0, 0.0, base)])
    m.cap(bottom_centre, o0, up=False)
    m.band(o0, o1)
    m.band(o1, i1)  # the rim, inwards at the top
    m.band(i1, i0)  # the inner wall, going down: faces the axis
    m.cap(inner_centre, i0, up=True)
    # The handle on the facet that faces +x (its plane at ro cos(pi/N)).
    face = ro * math.cos(math.pi / N)
    w, reach, thick = 0.003, 0.030, 0.008
    m.box((face + gap, -w, 0.065), (face + reach, w, 0.075))
    m.box((face + gap, -w, 0.020), (face + reach, w, 0.030))
    m.box((face + reach + gap, -w, 0.020), (face + reach + gap + thick, w, 0.075))
    return m


def bottle():
    profile = [(0.035, 0.0), (0.035, 0.160), (0.030, 0.175), (0.020, 0.190), (0.013, 0.200), (0.013, 0.240)]
    m = Mesh()
    bottom_centre = m.add([(0.0, 0.0, 0.0)])
    rings = [m.add(ring(r, z)) for r, z in profile]
    top_centre = m.add([(0.0, 0.0, profile[-1][1])])
    m.cap(bottom_centre, rings[0], up=False)
    for a, b in zip(rings, rings[1:]):
        m.band(a, b)
    m.cap(top_centre, rings[-1], up=True)
    return m


if __name__ == "__main__":
    out = pathlib.Path(__file__).resolve().parent.parent / "scenes" / "objects"
    out.mkdir(parents=True, exist_ok=True)
    note = "written by tools/gen_objects.py; metres, origin at the bottom's centre, z up"
    mug().write(out / "mug.obj", ["A mug with a handle: a 32-gon cup (r 40 mm, 95 mm tall, 5 mm wall, 8 mm base) and three bars.", note])
    bottle().write(out / "bottle.obj", ["A bottle: a 32-gon of revolution, 70 mm across, 240 mm tall.", note])
