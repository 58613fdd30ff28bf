"""Deterministic CPU rasterizer and screen-space ambient occlusion, over NumPy.

    import ssao
    mesh, camera = ssao.load_view("../shared/meshes/sponza.view")
    frame = ssao.render(mesh, camera, samples=16)
    ssao.write_png("sponza.ao.png", frame.ao)

The same bits as the C++ library and `ssao render` for the same inputs: this package only calls
them. ssao.testing holds the golden-image assertion for pytest.
"""

from . import _ssao
from ._ssao import (Camera, Error, Frame, Mesh, builtin_mesh, load_mesh, load_view, write_exr,
                    write_png)

__all__ = ["Camera", "Error", "Frame", "Mesh", "builtin_mesh", "load_mesh", "load_view", "render",
           "write_exr", "write_png", "testing"]


def render(mesh, camera, *, threads=None, path="auto", out=None, **params):
    """Renders `mesh` seen by `camera`: depth, normals, primitive ids, raw and blurred AO.

    threads: worker threads, 1..1024 (None: all cores); every thread count gives the same bits.
    path: the SIMD path, "auto", "scalar", "sse4.1", "avx2" or "avx512" (same bits on each).
    out: a Frame to render into again, reusing its memory (and the arrays that view it); it keeps
        the size of its first render. None: a new Frame.
    params: the AO parameters of `ssao render`'s option table, by the option's name without the
        dashes ('-' as '_'), with its defaults and its checks (ssao.Error names the parameter and
        its range); listed below.

    The GIL is released while rendering, so renders in several Python threads run in parallel.
    Returns the Frame.
    """
    return _ssao._render(mesh, camera, params, threads, path, out)


def _parameter_doc():
    lines = ["", "    AO parameters (name: type, accepted values; default):"]
    for row in _ssao._ao_options():
        accepted = row["range"] or "True"
        lines.append(f"      {row['keyword']}: {row['kind']}, {accepted}; default {row['default']}")
        lines.append(f"          {row['help']}")
    return "\n".join(lines) + "\n"


render.__doc__ += _parameter_doc()

from . import testing  # noqa: E402  (uses the names above)
