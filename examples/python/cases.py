"""The example project's golden cases: what each renders, every AO parameter pinned (the library's
defaults may change; a golden must not). Shared by test_goldens.py and record_goldens.py."""

import os

import numpy as np

import ssao

HERE = os.path.dirname(os.path.abspath(__file__))
GOLDEN_DIR = os.path.join(HERE, "golden")

# Every parameter of ssao.render that the AO reads, pinned.
PINNED = dict(method="seed", radius=0.4, bias=0.02, falloff=1, samples=16, noise=4, seed=1,
              blur="box", blur_size=4, blur_tolerance=0.05)


def terrain_mesh(n=48):
    """A heightfield of two hills made with NumPy: only + - * / (exactly rounded everywhere), no
    transcendental whose last bit could depend on the machine."""
    t = np.arange(n + 1, dtype=np.float64) / n * 4 - 2
    x, z = np.meshgrid(t, t)
    hill = lambda cx, cz, r: 1 / (1 + ((x - cx) ** 2 + (z - cz) ** 2) / (r * r))  # noqa: E731
    y = 1.0 * hill(-0.6, -0.4, 0.4) + 0.8 * hill(0.7, 0.5, 0.3)
    vertices = np.stack([x, y, z], axis=-1).reshape(-1, 3)
    i = np.arange(n)[None, :] + (n + 1) * np.arange(n)[:, None]  # lower-left corner of each cell
    quads = np.stack([i, i + n + 1, i + 1, i + 1, i + n + 1, i + n + 2], axis=-1)
    return ssao.Mesh(vertices, quads.reshape(-1, 3))


def render_case(name, threads=None, path="auto"):
    """The case's frame; `threads` and `path` change the speed, never the bits."""
    if name == "terrain":
        mesh = terrain_mesh()
        camera = ssao.Camera(eye=(0, 2.2, 3.2), target=(0, 0, -0.2), fovy_deg=45, near=0.1,
                             far=20, width=128, height=72)
    elif name == "pillars":
        mesh, camera = ssao.load_view(os.path.join(HERE, "scenes", "pillars.scene"))
    else:
        raise KeyError(name)
    return ssao.render(mesh, camera, threads=threads, path=path, **PINNED)


CASES = ("terrain", "pillars")


def golden_prefix(name):
    return os.path.join(GOLDEN_DIR, name)
