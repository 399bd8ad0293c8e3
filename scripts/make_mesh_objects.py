#!/usr/bin/env python3
"""Writes the benchmark's mesh objects: models/objects/cone-frustum.{xml,stl} and wine-glass.{xml,stl}.

Two bodies of revolution as closed, outward-facing triangle meshes (binary STL, as MuJoCo 2.2.2 reads it),
from a profile of (radius, height) rings, 32 segments around:
- cone-frustum: bottom radius 4 cm, top radius 2 cm, 12 cm tall (convex);
- wine-glass: a foot (radius 3.5 cm, 0.6 cm thick), a stem (radius 0.5 cm) up to 8 cm, a solid bowl that
  widens to radius 4 cm and closes at 17 cm (concave: the stem is a waist between foot and bowl).
The object frame is the centre of the bounding box. The site object_centre is put at the centre of mass
*as MuJoCo 2.2.2 compiles it* (the body's `body_ipos`), given below as COMPILED_CENTRE: MuJoCo computes a
mesh's inertia its own way, and for the concave glass that centre is not the triangles' one (both are
written in the file's header). tests/planner_sides.rs checks each site against the compiled model; after
changing a profile, run that test, copy the centre it prints here and run this script again. Python 3.11,
standard library only; run from the repository root:

    python3 scripts/make_mesh_objects.py

The output is a pure function of the constants below (same bytes every run). See docs/objects.md.
"""

import math
import struct
from pathlib import Path

SEGMENTS = 32
MASS = 0.25


def frustum_profile():
    """(radius, z) rings from bottom to top, z from the table."""
    return [(0.04, 0.0), (0.03, 0.06), (0.02, 0.12)]


def glass_profile():
    """Foot, stem, bowl: (radius, z) rings from bottom to top, z from the table."""
    rings = [(0.035, 0.0), (0.035, 0.004), (0.030, 0.006), (0.008, 0.009), (0.005, 0.014), (0.005, 0.075)]
    steps = 12
    for k in range(steps + 1):
        s = k / steps
        z = 0.08 + s * 0.09
        if s <= 0.6:
            r = 0.006 + 0.034 * math.sin(0.5 * math.pi * s / 0.6)
        else:
            r = 0.04 - 0.004 * ((s - 0.6) / 0.4) ** 2
        rings.append((r, z))
    return rings


# (name, mesh name, profile, rgba, COMPILED_CENTRE (object frame, m) read from MuJoCo 2.2.2's body_ipos)
OBJECTS = [
    ("cone-frustum", "cone_frustum_mesh", frustum_profile, "0.85 0.55 0.2 1", (0.0, 0.0, -0.01286)),
    ("wine-glass", "wine_glass_mesh", glass_profile, "0.75 0.85 0.9 1", (0.0, 0.0, 0.00294)),
]

DESCRIPTIONS = {
    "cone-frustum": "a cone frustum: bottom radius 4.0 cm, top radius 2.0 cm, 12.0 cm tall (convex, so MuJoCo's\n"
    "    hull is the mesh itself)",
    "wine-glass": "a wine glass: foot radius 3.5 cm and 0.6 cm thick, stem radius 0.5 cm up to 8 cm, a solid\n"
    "    bowl widening to radius 4 cm at 13.4 cm and closing at 17 cm. MuJoCo 2.2.2 collides with the mesh's\n"
    "    CONVEX HULL, so the waist of the stem is filled in for contacts (the hand closes on a cone from the\n"
    "    foot's rim to the bowl)",
}


def mesh(rings):
    """Vertices (object frame: z centred on the bounding box) and outward-wound triangles."""
    height = rings[-1][1]
    verts = []
    for r, z in rings:
        for k in range(SEGMENTS):
            t = 2.0 * math.pi * k / SEGMENTS
            verts.append((r * math.cos(t), r * math.sin(t), z - height / 2))
    bottom = len(verts)
    verts.append((0.0, 0.0, -height / 2))
    top = len(verts)
    verts.append((0.0, 0.0, height / 2))
    tris = []
    for i in range(len(rings) - 1):
        for k in range(SEGMENTS):
            a = i * SEGMENTS + k
            b = i * SEGMENTS + (k + 1) % SEGMENTS
            c = (i + 1) * SEGMENTS + k
            d = (i + 1) * SEGMENTS + (k + 1) % SEGMENTS
            tris += [(a, b, d), (a, d, c)]
    last = (len(rings) - 1) * SEGMENTS
    for k in range(SEGMENTS):
        kn = (k + 1) % SEGMENTS
        tris.append((bottom, kn, k))
        tris.append((top, last + k, last + kn))
    return verts, tris


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def centre_of_mass(verts, tris):
    """Volume and centre of mass of a closed mesh (sum of signed tetrahedra with the origin)."""
    vol = 0.0
    c = [0.0, 0.0, 0.0]
    for i, j, k in tris:
        a, b, d = verts[i], verts[j], verts[k]
        v = dot(a, cross(b, d)) / 6.0
        vol += v
        for n in range(3):
            c[n] += v * (a[n] + b[n] + d[n]) / 4.0
    return vol, [x / vol for x in c]


def stl_bytes(name, verts, tris):
    out = bytearray(f"pi2grasp {name}, scripts/make_mesh_objects.py".encode().ljust(80, b" "))
    out += struct.pack("<I", len(tris))
    for i, j, k in tris:
        a, b, d = verts[i], verts[j], verts[k]
        n = cross(sub(b, a), sub(d, a))
        length = math.sqrt(dot(n, n)) or 1.0
        out += struct.pack("<3f", *(x / length for x in n))
        for p in (a, b, d):
            out += struct.pack("<3f", *p)
        out += struct.pack("<H", 0)
    return bytes(out)


def main():
    folder = Path("models/objects")
    for name, mesh_name, profile, rgba, compiled in OBJECTS:
        rings = profile()
        verts, tris = mesh(rings)
        vol, com = centre_of_mass(verts, tris)
        assert vol > 0, "triangles must face outwards"
        (folder / f"{name}.stl").write_bytes(stl_bytes(name, verts, tris))
        off = math.dist(com, compiled)
        xml = f"""<!--
  A benchmark object as a MESH object (generated by scripts/make_mesh_objects.py; do not edit by hand, run the
  script). pi2grasp object fragment: the same convention as cylinder.xml (geoms + site object_centre inside the
  scene's body "object"), plus an <asset> that holds only the <mesh> of its mesh geom, naming a binary STL file
  beside this file (docs/objects.md, "Mesh objects").

  SHAPE: {DESCRIPTIONS[name]}.
    A body of revolution, {SEGMENTS} segments around, {len(verts)} vertices, {len(tris)} triangles; frame = centre
    of the bounding box ({rings[-1][1] * 100:.1f} cm tall, so the frame is {rings[-1][1] * 50:.1f} cm above the table).
  MASS: {MASS} kg (volume {vol * 1e6:.1f} cm^3 from the triangles). CENTRE OF MASS as MuJoCo 2.2.2 compiles it
    (body_ipos): z {compiled[2] * 100:+.2f} cm from the frame, where object_centre is; the triangles' own centre is at
    z {com[2] * 100:+.2f} cm ({off * 1000:.1f} mm away).
  CONTACT: as cylinder.xml (condim 3, friction 0.3, contype 8 / conaffinity 16).
-->
<mujoco>
  <asset>
    <mesh name="{mesh_name}" file="{name}.stl"/>
  </asset>
  <geom name="object_geom" type="mesh" mesh="{mesh_name}" mass="{MASS}" condim="3" friction="0.3 0.005 0.0001"
        solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16" rgba="{rgba}"/>
  <site name="object_centre" pos="{compiled[0]:.5f} {compiled[1]:.5f} {compiled[2]:.5f}" size="0.005" rgba="1 1 0 1"/>
</mujoco>
"""
        (folder / f"{name}.xml").write_text(xml)
        print(f"wrote {folder}/{name}.xml and {name}.stl: {len(verts)} vertices, {len(tris)} triangles, "
              f"volume {vol * 1e6:.1f} cm^3, triangle centre z {com[2]:+.5f} m, compiled z {compiled[2]:+.5f} m")


if __name__ == "__main__":
    main()
