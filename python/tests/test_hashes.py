"""The module gives the C++ library's bits: its hashes are `ssao render --json`'s, and the arrays
themselves hash to them (so they hold the buffers, top row first, nothing else)."""

import numpy as np
import pytest

import ssao
from conftest import ROOT, SHARED_MESHES, array_hashes


def test_sponza_hashes_equal_the_tool(shared_view, tool_json):
    mesh, camera = shared_view("sponza")
    camera.width, camera.height = 320, 180
    frame = ssao.render(mesh, camera)
    tool = tool_json(SHARED_MESHES / "sponza.view", "--width", 320, "--height", 180)
    assert frame.hashes == tool["hashes"]
    assert frame.kernel == tool["kernel"]
    assert (frame.width, frame.height) == (320, 180)


def test_every_parameter_reaches_the_library_as_the_tool_reads_it(shared_view, tool_json):
    params = dict(method="seed", radius=0.3, bias=0.05, falloff=2, samples=12, noise=5, seed=7,
                  no_hemisphere=True, blur="depth", blur_size=3, blur_tolerance=0.1)
    args = []
    for name, value in params.items():
        args.append("--" + name.replace("_", "-"))
        if value is not True:
            args.append(value)
    mesh, camera = shared_view("teapot")
    camera.width, camera.height = 200, 120
    frame = ssao.render(mesh, camera, **params)
    tool = tool_json(SHARED_MESHES / "teapot.view", "--width", 200, "--height", 120, *args)
    assert frame.hashes == tool["hashes"]
    # The parameters changed the output: the defaults give other AO.
    assert ssao.render(mesh, camera).hashes["ao"] != frame.hashes["ao"]


def test_horizon_method_and_a_scene_file_equal_the_tool(tool_json):
    scene = ROOT / "scenes" / "data" / "default.scene"
    mesh, camera = ssao.load_view(scene)
    camera.width, camera.height = 160, 90
    params = dict(method="horizon", horizon_slices=3, horizon_steps=6, horizon_spacing=1,
                  horizon_seed=5, blur="none")
    frame = ssao.render(mesh, camera, **params)
    args = [a for k, v in params.items() for a in ("--" + k.replace("_", "-"), v)]
    assert frame.hashes == tool_json(scene, "--width", 160, "--height", 90, *args)["hashes"]


def test_the_arrays_hash_to_the_frame_hashes(small_scene):
    frame = ssao.render(*small_scene, samples=16)
    assert array_hashes(frame) == frame.hashes


def test_arrays_are_top_row_first(small_scene):
    mesh, camera = small_scene
    frame = ssao.render(mesh, camera)
    # The default scene's floor fills the bottom of the image, the sky (depth 1) part of the top.
    assert frame.depth.shape == (54, 96)
    assert (frame.depth[-1] < 1).all()
    assert (frame.depth[0] == 1).any()
    assert (frame.prim_id[frame.depth == 1] == 0xFFFFFFFF).all()
    assert (frame.prim_id[frame.depth < 1] < mesh.triangle_count).all()


def test_same_bits_on_every_path_and_thread_count(small_scene):
    mesh, camera = small_scene
    reference = ssao.render(mesh, camera, path="scalar", threads=1).hashes
    for path in ("auto", "sse4.1"):
        for threads in (1, 3):
            assert ssao.render(mesh, camera, path=path, threads=threads).hashes == reference


def test_a_mesh_from_arrays_renders_as_the_loaded_one(shared_view):
    # The arrays of a loaded mesh, given back: the same mesh, the same bits.
    mesh, camera = shared_view("teapot")
    camera.width, camera.height = 120, 80
    again = ssao.Mesh(mesh.vertices, mesh.indices, mesh.normals)
    assert np.array_equal(again.vertices, mesh.vertices)
    assert np.array_equal(again.normals, mesh.normals)
    assert ssao.render(again, camera).hashes == ssao.render(mesh, camera).hashes
    # float64 and int64 inputs are converted exactly (the values are float32 and small ints).
    converted = ssao.Mesh(mesh.vertices.astype(np.float64), mesh.indices.astype(np.int64),
                          mesh.normals.astype(np.float64))
    assert ssao.render(converted, camera).hashes == ssao.render(mesh, camera).hashes


def test_builtin_meshes(small_scene):
    box = ssao.builtin_mesh("box")
    assert box.triangle_count == 12
    with pytest.raises(ssao.Error, match="no-such"):
        ssao.builtin_mesh("no-such")
