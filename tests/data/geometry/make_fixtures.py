#!/usr/bin/env python3
"""Writes the geometry fixtures of tests/io/geometry_test.cpp (run from anywhere; commit output).

The solid ("house"): a box x 0..4, y 0..2, z 0..1 (units) with a pyramid roof whose apex sits
off-centre at (3, 0.5, 2.5), so a mirror, an axis swap or assimp's 90-degree DXF rotation all
change the bounds or the picture. Bounds: (0,0,0)..(4,2,2.5). 9 vertices, 5 quads (bottom and
4 sides), 4 roof triangles, 16 polygon edges, 14 triangles once triangulated. Faces wind
counter-clockwise seen from outside in the OBJ and STL; the DXF files reverse some on purpose
(CAD winding is unreliable).

  vertex  x    y    z           face (1-based vertices)
  1       0    0    0           bottom   1 4 3 2
  2       4    0    0           y=0      1 2 6 5
  3       4    2    0           x=4      2 3 7 6
  4       0    2    0           y=2      3 4 8 7
  5       0    0    1           x=0      4 1 5 8
  6       4    0    1           roof     5 6 9 / 6 7 9 / 7 8 9 / 8 5 9
  7       4    2    1
  8       0    2    1
  9       3    0.5  2.5
"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))

V = [(0, 0, 0), (4, 0, 0), (4, 2, 0), (0, 2, 0), (0, 0, 1), (4, 0, 1), (4, 2, 1), (0, 2, 1),
     (3, 0.5, 2.5)]
QUADS = [(1, 4, 3, 2), (1, 2, 6, 5), (2, 3, 7, 6), (3, 4, 8, 7), (4, 1, 5, 8)]
TRIS = [(5, 6, 9), (6, 7, 9), (7, 8, 9), (8, 5, 9)]


def num(v):
    return f"{v:g}" if v != int(v) else f"{int(v)}.0"


def write(name, text, newline="\n"):
    with open(os.path.join(HERE, name), "w", newline=newline) as f:
        f.write(text)


def pairs(*items):
    """DXF group code / value pairs, group codes right-aligned in 3 columns like AutoCAD."""
    return "".join(f"{code:>3}\n{value}\n" for code, value in items)


def dxf(entities, blocks=""):
    head = pairs((0, "SECTION"), (2, "HEADER"), (9, "$ACADVER"), (1, "AC1009"), (0, "ENDSEC"))
    if blocks:
        head += pairs((0, "SECTION"), (2, "BLOCKS")) + blocks + pairs((0, "ENDSEC"))
    return head + pairs((0, "SECTION"), (2, "ENTITIES")) + entities + pairs((0, "ENDSEC"),
                                                                             (0, "EOF"))


def corner(i, p):
    return pairs((10 + i, num(p[0])), (20 + i, num(p[1])), (30 + i, num(p[2])))


def face3d(layer, pts):
    pts = list(pts) + ([pts[-1]] if len(pts) == 3 else [])  # AutoCAD repeats the 3rd corner
    return pairs((0, "3DFACE"), (8, layer)) + "".join(corner(i, p) for i, p in enumerate(pts))


def line(p, q, kind="LINE"):
    return pairs((0, kind), (8, "0")) + corner(0, p) + corner(1, q)


def obj():
    out = ["# crashreel geometry fixture: the house solid (see make_fixtures.py)", "o house"]
    out += [f"v {num(x)} {num(y)} {num(z)}" for x, y, z in V]
    out += ["f " + " ".join(map(str, f)) for f in QUADS + TRIS]
    return "\n".join(out) + "\n"


def stl():
    def tri(a, b, c):
        pa, pb, pc = V[a - 1], V[b - 1], V[c - 1]
        u = [pb[k] - pa[k] for k in range(3)]
        w = [pc[k] - pa[k] for k in range(3)]
        n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
        ln = sum(x * x for x in n) ** 0.5
        s = f"  facet normal {' '.join(f'{x / ln:.6f}' for x in n)}\n    outer loop\n"
        for p in (pa, pb, pc):
            s += f"      vertex {' '.join(num(x) for x in p)}\n"
        return s + "    endloop\n  endfacet\n"
    body = "".join(tri(q[0], q[1], q[2]) + tri(q[0], q[2], q[3]) for q in QUADS)
    body += "".join(tri(*t) for t in TRIS)
    return "solid house\n" + body + "endsolid house\n"


def house_3dface():
    # Box on layer BOX, roof on layer ROOF: assimp makes one mesh and one child node per layer.
    ents = ""
    for k, q in enumerate(QUADS):
        q = q[::-1] if k % 2 else q  # every other quad wound the other way
        ents += face3d("BOX", [V[i - 1] for i in q])
    for k, t in enumerate(TRIS):
        pts = [V[i - 1] for i in t]
        if k == 1:
            pts = pts[::-1]
        if k == 3:
            # Some exporters repeat the first corner instead of the third.
            ents += pairs((0, "3DFACE"), (8, "ROOF")) + "".join(
                corner(i, p) for i, p in enumerate(pts + [pts[0]]))
        else:
            ents += face3d("ROOF", pts)
    return dxf(ents)


def house_polyface():
    # As AutoCAD writes a PFACE: vertices (flags 128+64), then faces (flags 128, 71-74, one-based;
    # triangles leave out 74).
    ents = pairs((0, "POLYLINE"), (8, "HOUSE"), (66, 1), (10, "0.0"), (20, "0.0"), (30, "0.0"),
                 (70, 64), (71, len(V)), (72, len(QUADS) + len(TRIS)))
    for p in V:
        ents += pairs((0, "VERTEX"), (8, "HOUSE")) + corner(0, p) + pairs((70, 192))
    for k, f in enumerate(QUADS + TRIS):
        f = f[::-1] if k in (1, 6) else f
        ents += pairs((0, "VERTEX"), (8, "HOUSE"), (10, "0.0"), (20, "0.0"), (30, "0.0"),
                      (70, 128))
        ents += pairs(*[(71 + i, idx) for i, idx in enumerate(f)])
    ents += pairs((0, "SEQEND"), (8, "HOUSE"))
    return dxf(ents)


def lines():
    # The outline of the house's bottom (4 LINE) plus one 3DLINE up the x=0,y=0 corner.
    b = [V[0], V[1], V[2], V[3]]
    ents = "".join(line(b[i], b[(i + 1) % 4]) for i in range(4))
    ents += line(V[0], V[4], "3DLINE")
    return dxf(ents)


def polylines():
    # An open 3-D polyline through 5 points (4 segments; assimp keeps only (0,1),(2,3)) and a
    # closed 2-D polyline through 4 points (4 segments; assimp keeps (0,1),(2,3),(3,0)).
    def poly(flags, vflags, pts):
        s = pairs((0, "POLYLINE"), (8, "0"), (66, 1), (10, "0.0"), (20, "0.0"), (30, "0.0"),
                  (70, flags))
        for p in pts:
            s += pairs((0, "VERTEX"), (8, "0")) + corner(0, p) + pairs((70, vflags))
        return s + pairs((0, "SEQEND"), (8, "0"))
    open3d = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (1, 1, 1), (2, 1, 1)]
    closed2d = [(5, 0, 0), (6, 0, 0), (6, 1, 0), (5, 1, 0)]
    return dxf(poly(8, 32, open3d) + poly(1, 0, closed2d))


def circle(c, r):
    return pairs((0, "CIRCLE"), (8, "0")) + corner(0, c) + pairs((40, num(r)))


def mixed():
    # One 3DFACE quad (the house bottom) beside entities assimp drops: 3 CIRCLE, 1 LWPOLYLINE.
    ents = circle((1, 1, 0), 0.5) + face3d("0", [V[i - 1] for i in QUADS[0]])
    ents += circle((2, 1, 0), 0.25) + circle((3, 1, 0), 0.25)
    ents += pairs((0, "LWPOLYLINE"), (8, "0"), (90, 3), (70, 0), (10, "0.0"), (20, "0.0"),
                  (10, "1.0"), (20, "0.0"), (10, "1.0"), (20, "1.0"))
    return dxf(ents)


def circles_only():
    return dxf(circle((0, 0, 0), 1) + circle((2, 0, 0), 1))


write("house.obj", obj())
write("house.stl", stl())
write("house_3dface.dxf", house_3dface(), newline="\r\n")  # AutoCAD writes CRLF
write("house_polyface.dxf", house_polyface())
write("lines.dxf", lines())
write("polylines.dxf", polylines())
write("mixed.dxf", mixed())
write("circles_only.dxf", circles_only())
