"""The frame's arrays view its buffers without a copy, keep it alive, and the reusable form renders
into the same memory."""

import gc
import weakref

import numpy as np
import pytest

import ssao


def data_address(a):
    return a.__array_interface__["data"][0]


def buffers(frame):
    return [frame.depth, *frame.normal, frame.prim_id, frame.ao_raw, frame.ao]


def test_arrays_are_views_of_the_frame(small_scene):
    frame = ssao.render(*small_scene)
    for a in buffers(frame):
        assert a.shape == (54, 96)
        assert not a.flags.owndata
        assert a.base is frame
    assert frame.depth.dtype == np.float32 and frame.prim_id.dtype == np.uint32
    # Two reads view the same memory; a write through one is seen by the other and by the hash.
    first, second = frame.ao, frame.ao
    assert data_address(first) == data_address(second)
    assert np.shares_memory(first, second)
    before = frame.hashes["ao"]
    first[3, 5] = 0.25
    assert second[3, 5] == np.float32(0.25)
    assert frame.hashes["ao"] != before
    # The buffers are distinct memory.
    addresses = {data_address(a) for a in buffers(frame)}
    assert len(addresses) == 7


def test_an_array_keeps_its_frame_alive(small_scene):
    frame = ssao.render(*small_scene)
    expected = frame.ao.copy()
    nz = frame.normal[2]
    ao = frame.ao
    alive = weakref.ref(frame)
    del frame
    gc.collect()
    assert alive() is not None  # held by the arrays
    assert np.array_equal(ao, expected)
    del ao
    gc.collect()
    assert alive() is not None  # nz still holds it
    assert np.isfinite(nz).all()
    del nz
    gc.collect()
    assert alive() is None  # freed with the last array


def test_a_frame_without_arrays_is_freed(small_scene):
    frame = ssao.render(*small_scene)
    alive = weakref.ref(frame)
    del frame
    gc.collect()
    assert alive() is None


def test_the_reusable_form_renders_into_the_same_memory(small_scene):
    mesh, camera = small_scene
    frame = ssao.Frame()
    assert frame.width == 0 and frame.kernel is None
    assert ssao.render(mesh, camera, samples=4, out=frame) is frame
    ao = frame.ao
    address = data_address(ao)
    four = frame.hashes
    ssao.render(mesh, camera, samples=16, out=frame)
    assert data_address(frame.ao) == address
    sixteen = frame.hashes
    assert sixteen["ao"] != four["ao"] and sixteen["depth"] == four["depth"]
    # The array taken before sees the new render; a fresh render gives the same bits.
    assert ao.tobytes() == frame.ao.tobytes()
    assert ssao.render(mesh, camera, samples=16).hashes == sixteen
    ssao.render(mesh, camera, samples=4, out=frame)
    assert frame.hashes == four


def test_a_frame_keeps_its_size(small_scene):
    mesh, camera = small_scene
    frame = ssao.render(mesh, camera)
    ao = frame.ao
    camera.width = 97
    with pytest.raises(ssao.Error, match=r"out: the frame is 96x54, the camera 97x54"):
        ssao.render(mesh, camera, out=frame)
    assert ao.shape == (54, 96) and frame.width == 96


def test_timings_and_description(small_scene):
    frame = ssao.render(*small_scene, threads=2)
    t = frame.timings
    assert set(t) == {"raster", "ssao", "blur", "total"}
    assert all(v >= 0 for v in t.values())
    assert t["total"] == pytest.approx(t["raster"] + t["ssao"] + t["blur"])
    assert frame.threads == 2
    assert repr(frame).startswith("<ssao.Frame: 96x54, ")


def test_mesh_arrays_are_read_only_views(small_scene):
    mesh, _ = small_scene
    v = mesh.vertices
    assert v.shape == (mesh.vertex_count, 3) and v.dtype == np.float32
    assert mesh.indices.shape == (mesh.triangle_count, 3) and mesh.indices.dtype == np.uint32
    assert mesh.normals.shape == v.shape
    assert not v.flags.writeable and not mesh.indices.flags.writeable
    with pytest.raises(ValueError):
        v[0, 0] = 1.0
    box = ssao.builtin_mesh("box")
    corners = box.vertices
    alive = weakref.ref(box)
    del box
    gc.collect()
    assert alive() is not None and corners.shape == (24, 3) and np.isfinite(corners).all()
    del corners
    gc.collect()
    assert alive() is None
