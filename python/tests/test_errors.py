"""Bad input is refused with an error naming what and where, never a crash: arrays, parameters,
cameras, files."""

import subprocess

import numpy as np
import pytest

import ssao
from conftest import ROOT

TRIANGLE = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)
ONE = np.array([[0, 1, 2]], np.uint32)


@pytest.mark.parametrize("vertices, message", [
    (np.zeros((3, 2), np.float32), r"vertices: expected shape \(N, 3\), got \(3, 2\)"),
    (np.zeros(9, np.float32), r"vertices: expected shape \(N, 3\), got \(9,\)"),
    (np.zeros((3, 3, 1), np.float32), r"vertices: expected shape \(N, 3\), got \(3, 3, 1\)"),
    (np.array([[0, 0, 0], [1, 0, np.nan], [0, 1, 0]], np.float32),
     r"vertices\[1, 2\] is nan: values must be finite"),
    (np.array([[0, 0, 0], [1, 0, 0], [-np.inf, 1, 0]]), r"vertices\[2, 0\] is -inf"),
    (np.array([[0, 0, 0], [1, 0, 0], [0, 1e300, 0]]),
     r"vertices\[2, 1\] = 1e\+300 is beyond float32's range"),
])
def test_bad_vertices(vertices, message):
    with pytest.raises(ValueError, match=message):
        ssao.Mesh(vertices, ONE)


@pytest.mark.parametrize("indices, message", [
    (np.array([[0, 1, 3]]), r"indices\[0, 2\] = 3 is out of range 0..2 \(3 vertices\)"),
    (np.array([[0, 1, 2], [2, -1, 0]]), r"indices\[1, 1\] = -1 is out of range 0..2"),
    (np.array([[0, 1, 2, 0]]), r"indices: expected shape \(N, 3\), got \(1, 4\)"),
    (np.array([[0, 1, 2]], np.uint64) + np.uint64(2**63),
     r"indices\[0, 0\] = 9223372036854775808 is out of range"),
])
def test_bad_indices(indices, message):
    with pytest.raises(ssao.Error, match=message):
        ssao.Mesh(TRIANGLE, indices)


def test_refused_dtypes():
    with pytest.raises(TypeError, match=r"indices: expected an integer dtype, got dtype float64"):
        ssao.Mesh(TRIANGLE, ONE.astype(np.float64))
    with pytest.raises(TypeError, match=r"vertices: expected real numbers, got dtype bool"):
        ssao.Mesh(TRIANGLE.astype(bool), ONE)
    with pytest.raises(TypeError, match=r"vertices: expected real numbers, got dtype complex"):
        ssao.Mesh(TRIANGLE.astype(np.complex64), ONE)
    with pytest.raises(TypeError, match=r"vertices: expected real numbers, got dtype <U"):
        ssao.Mesh([["a", "b", "c"]], ONE)


def test_converted_dtypes_and_sequences():
    mesh = ssao.Mesh(TRIANGLE.astype(np.int16), ONE.astype(np.uint8))
    assert mesh.vertices.dtype == np.float32 and mesh.indices.dtype == np.uint32
    assert np.array_equal(mesh.vertices, TRIANGLE)
    assert mesh.normals[0].tolist() == [0, 0, 1]  # area-weighted, as for a file without normals
    listed = ssao.Mesh(TRIANGLE.tolist(), [[0, 1, 2]])
    assert np.array_equal(listed.indices, ONE)
    empty = ssao.Mesh(np.zeros((0, 3)), np.zeros((0, 3), np.int32))
    assert empty.vertex_count == 0 and empty.triangle_count == 0
    # Non-contiguous and reversed views are read element by element.
    wide = np.zeros((3, 6), np.float32)
    wide[:, ::2] = TRIANGLE[::-1]
    assert np.array_equal(ssao.Mesh(wide[::-1, ::2], ONE).vertices, TRIANGLE)


def test_bad_normals():
    with pytest.raises(ssao.Error, match=r"normals: expected shape \(3, 3\), got \(2, 3\)"):
        ssao.Mesh(TRIANGLE, ONE, np.ones((2, 3)))
    with pytest.raises(ssao.Error, match=r"normals\[1\] is \(0, 0, 0\)"):
        ssao.Mesh(TRIANGLE, ONE, [[0, 0, 1], [0, 0, 0], [0, 0, 1]])
    with pytest.raises(ssao.Error, match=r"normals\[0, 1\] is nan"):
        ssao.Mesh(TRIANGLE, ONE, [[0, np.nan, 1], [0, 0, 1], [0, 0, 1]])


def test_an_empty_mesh_renders_background():
    empty = ssao.Mesh(np.zeros((0, 3)), np.zeros((0, 3), np.int32))
    frame = ssao.render(empty, ssao.Camera(width=8, height=4), radius=1)
    assert (frame.depth == 1).all() and (frame.ao == 1).all()


def tool_error(ssao_cli, *args):
    r = subprocess.run([str(ssao_cli), "render",
                        str(ROOT / "scenes" / "data" / "default.scene"), *args],
                       capture_output=True, text=True)
    assert r.returncode != 0
    return r.stderr.strip()


@pytest.mark.parametrize("params, message", [
    ({"samples": 0}, "samples: 0 is out of range 1..4096"),
    ({"samples": 5000}, "samples: 5000 is out of range 1..4096"),
    ({"radius": 0.0}, "radius: 0 is out of range 0 < R <= 1e+30"),
    ({"radius": float("nan")}, "radius: 'nan' is not a finite number"),
    ({"bias": 1}, "bias: 1 is out of range 0 <= B < 1"),
    ({"blur": "gauss"}, "blur: unknown blur 'gauss' (expected none, box, depth or plane)"),
    ({"method": "hbao"}, "method: unknown"),
    ({"seed": -1}, "seed: -1 is out of range 0..18446744073709551615"),
    ({"seed": 2**64}, "seed: 18446744073709551616 is out of range"),
    ({"horizon_steps": 65}, "horizon_steps: 65 is out of range 1..64"),
])
def test_bad_parameters_as_the_tool_refuses_them(small_scene, ssao_cli, params, message):
    with pytest.raises(ssao.Error) as e:
        ssao.render(*small_scene, **params)
    assert str(e.value).startswith(message)
    # `ssao render` says the same after its option's dashes.
    (name, value), = params.items()
    assert tool_error(ssao_cli, f"--{name.replace('_', '-')}={value}").endswith(str(e.value).split(": ", 1)[1])


@pytest.mark.parametrize("params, message", [
    ({"samples": 8.0}, r"samples: expected int, got float 8.0"),
    ({"samples": True}, r"samples: expected int, got bool True"),
    ({"samples": "8"}, r"samples: expected int, got str '8'"),
    ({"radius": "0.3"}, r"radius: expected float, got str '0.3'"),
    ({"blur": 1}, r"blur: expected str, got int 1"),
    ({"no_hemisphere": 1}, r"no_hemisphere: expected bool, got int 1"),
    ({"sample": 8}, r"unexpected keyword argument 'sample' \(the AO parameters: method, radius"),
])
def test_parameters_of_the_wrong_type(small_scene, params, message):
    with pytest.raises(TypeError, match=message):
        ssao.render(*small_scene, **params)


def test_numpy_scalars_are_numbers(small_scene):
    reference = ssao.render(*small_scene, samples=12, radius=0.5).hashes
    assert ssao.render(*small_scene, samples=np.int64(12), radius=np.float32(0.5)).hashes == reference
    assert ssao.render(*small_scene, samples=12, radius=np.float64(0.5)).hashes == reference
    # no_hemisphere=False is the default.
    assert ssao.render(*small_scene, samples=12, radius=0.5, no_hemisphere=False).hashes == reference


@pytest.mark.parametrize("kwargs, error, message", [
    ({"threads": 0}, ssao.Error, "threads: 0 is out of range 1..1024"),
    ({"threads": 1.5}, TypeError, "threads: expected int, got float 1.5"),
    ({"path": "avx9"}, ssao.Error, "path: unknown SIMD path 'avx9'"),
    ({"path": 2}, TypeError, "path: expected str, got int 2"),
    ({"out": "frame"}, TypeError, "out: expected an ssao.Frame or None, got str"),
])
def test_bad_threads_and_path(small_scene, kwargs, error, message):
    with pytest.raises(error, match=message):
        ssao.render(*small_scene, **kwargs)


@pytest.mark.parametrize("field, value, message", [
    ("eye", (0, 0, 0), "eye"),  # equal to the target
    ("fovy_deg", 180.0, "fovy_deg"),
    ("near", 0.0, "near"),
    ("far", 0.01, "far"),
    ("width", 0, "width"),
    ("height", 70000, "height"),
    ("up", (0, 0, float("nan")), "up"),
])
def test_bad_cameras(small_scene, field, value, message):
    mesh, _ = small_scene
    camera = ssao.Camera(eye=(0, 0, 5), target=(0, 0, 0), width=16, height=9)
    setattr(camera, field, value)
    with pytest.raises(ssao.Error, match=message):
        camera.validate()
    with pytest.raises(ssao.Error, match=message):
        ssao.render(mesh, camera, radius=1)


def test_camera_attributes():
    camera = ssao.Camera()
    assert camera.eye == (0, 0, 1) and camera.width == 1280 and camera.fovy_deg == 60
    camera.eye = np.array([1.5, 2, 3])
    assert camera.eye == (1.5, 2, 3)
    with pytest.raises(ssao.Error, match=r"eye: expected three numbers, got shape \(2,\)"):
        camera.eye = (1, 2)
    with pytest.raises(TypeError):
        camera.width = 3.5
    assert "width=1280" in repr(camera)


def test_files(tmp_path):
    with pytest.raises(FileNotFoundError) as e:
        ssao.load_mesh(tmp_path / "missing.obj")
    assert e.value.filename == str(tmp_path / "missing.obj")
    with pytest.raises(FileNotFoundError):
        ssao.load_view(tmp_path / "missing.view")
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n")
    with pytest.raises(ssao.Error, match="bad.obj"):
        ssao.load_mesh(bad)
    with pytest.raises(ssao.Error, match="bad.view"):
        (tmp_path / "bad.view").write_text("eye = 1 2\n")
        ssao.load_view(tmp_path / "bad.view")
