#!/usr/bin/env python3
"""Writes the seed corpus of the two fuzz targets (tests/fuzz/corpus/{loaders,raster}).

Loader seeds: byte 0 is the kind (harness.h kLoaderExtensions: 0 obj, 1 ply, 2 off, 3 stl,
4 view, 5 scene), the rest is a small valid file of that kind. Raster seeds follow the layout that
ssao::fuzz::raster_one_input reads. Run from anywhere; the output is deterministic.
"""
import os
import struct

here = os.path.dirname(os.path.abspath(__file__))
data = os.path.join(here, "..", "data")


def put(sub, name, payload):
    with open(os.path.join(here, "corpus", sub, name), "wb") as f:
        f.write(payload)


def loader(name, kind, text):
    put("loaders", name, bytes([kind]) + (text.encode() if isinstance(text, str) else text))


for fname, kind in (("fan_and_fin.obj", 0), ("flat_cube.obj", 0), ("cube_quads.off", 2),
                    ("tetra_ascii.stl", 3)):
    with open(os.path.join(data, fname), "rb") as f:
        loader(fname, kind, f.read())

loader("quad_normals.obj", 0, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\n"
       "f 1/1/1 2/1/1 3/1/1 4/1/1\nf -4 -2 -1\n")
tri = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]
head = ("ply\nformat {} 1.0\ncomment seed\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n")
loader("ascii.ply", 1, head.format("ascii") + "0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n")
for fmt, end in (("binary_little_endian", "<"), ("binary_big_endian", ">")):
    body = b"".join(struct.pack(end + "6f", *v, 0, 0, 1) for v in tri)
    body += struct.pack(end + "B3i", 3, 0, 1, 2)
    loader(fmt + ".ply", 1, head.format(fmt).encode() + body)
loader("noff.off", 2, "NOFF 4 2 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n"
       "3 0 1 2\n4 0 1 2 3 255 0 0\n")
stl = b"binary seed".ljust(80, b" ") + struct.pack("<I", 2)
for face in (tri, [(1, 0, 0), (1, 1, 0), (0, 1, 0)]):
    stl += struct.pack("<12fH", 0, 0, 1, *[c for v in face for c in v], 0)
loader("binary.stl", 3, stl)
camera = ("eye = 1 2 3\ntarget = 0 0 0\nup = 0 1 0\nfovy_deg = 50\nnear = 0.1\nfar = 20\n"
          "width = 64\nheight = 48\n")
loader("box.view", 4, "mesh = builtin:box # comment\r\n" + camera)
loader("obj.view", 4, "mesh = m.obj\n" + camera)
loader("mixed.scene", 5, camera + "mesh = builtin:plane\nscale = 8 1 8\nmesh = m.ply\n"
       "rotate_deg = 1 0 0 -90\ntranslate = 1 0 0\nmesh = builtin:box\nscale = 1 2 -1\n"
       "mesh = m.off\nmesh = m.stl\nmesh = builtin:sphere\ntranslate = 0 0.5 2\n")


def number(v):
    """harness.h Reader::number: mode byte (exponent + 30), then int16 little endian."""
    for mode in range(48):  # the finest scale that holds v (rounded)
        scaled = round(v / 2.0 ** (mode - 30))
        if -32768 <= scaled <= 32767:
            return bytes([mode]) + struct.pack("<h", scaled)
    raise ValueError(v)


def raster(name, flags, w, h, eye, target, fov, near, far, params, verts, idx, normals=None):
    b = bytes([flags, w - 1, h - 1]) + b"".join(number(c) for c in eye + target)
    b += bytes([0]) + bytes([0, fov - 10]) + number(near) + number(far)
    samples, radius, bias, falloff, noise, seed, pf, tol = params
    b += bytes([samples - 1]) + number(radius) + bytes([bias, falloff, noise - 1])
    b += struct.pack("<H", seed) + bytes([pf, tol])
    b += bytes([len(verts) - 3]) + b"".join(number(c) for v in verts for c in v)
    if normals:
        b += b"".join(number(c) for v in normals for c in v)
    b += bytes(idx)
    put("raster", name, b)


box = [(x, y, z) for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)]
box_idx = [0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5, 0, 4, 5, 0, 5, 1, 2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6,
           4, 1, 5, 7, 1, 7, 3]
p16 = (16, 0.25, 2, 1, 4, 1, 0, 3)
raster("box", 0, 32, 24, [1.5, 1.0, 2.0], [0, 0, 0], 50, 0.1, 20, p16, box, box_idx)
raster("box_cull_normals", 4 | 8, 40, 40, [0.2, 0.1, 0.3], [0, 0, 0], 90, 0.01, 100,
       (8, 1.0, 5, 2, 3, 7, 2, 10), box, box_idx, normals=[(x * 2, y * 2, z * 2) for x, y, z in box])
floor = [(-50, 0, -50), (50, 0, -50), (50, 0, 50), (-50, 0, 50), (0, 0, 0), (0, 1, 0)]
raster("floor_near_plane", 16, 37, 19, [0, 0.5, 3], [0, 0.4, 0], 60, 0.05, 1000,
       (12, 0.5, 2, 0, 4, 3, 4, 3), floor, [0, 2, 1, 0, 3, 2, 4, 5, 1])
raster("raw_view_misc", 2, 17, 13, [0, 0, 3], [0, 0, 0], 40, 0.1, 10, p16, floor, [0, 1, 2, 0, 2, 3])
