"""ssao.testing: golden files recorded deliberately, compared bit for bit, and a mismatch reported
as `ssao render --check` reports it (the buffer, the first differing pixel, the largest
difference), with the actual and difference images written."""

import os
import subprocess

import numpy as np
import pytest

import ssao
from ssao.testing import assert_matches_golden, record_golden

FILES = ("depth", "normal", "ao_raw", "ao")


@pytest.fixture
def frame(small_scene):
    return ssao.render(*small_scene, samples=16, radius=0.4)


def test_a_recorded_golden_matches(frame, tmp_path):
    written = record_golden(frame, tmp_path / "golden" / "scene")
    assert written == [str(tmp_path / "golden" / f"scene.{b}.exr") for b in FILES]
    assert_matches_golden(frame, tmp_path / "golden" / "scene", output=tmp_path / "out")
    assert not (tmp_path / "out" / "scene.ao.diff.exr").exists()


def test_one_flipped_bit_fails_and_is_located(frame, tmp_path):
    record_golden(frame, tmp_path / "scene")
    out = tmp_path / "out"
    frame.ao.view(np.uint32)[5, 17] ^= 1  # the lowest mantissa bit of pixel (x 17, y 5)
    with pytest.raises(AssertionError) as e:
        assert_matches_golden(frame, tmp_path / "scene", output=out)
    message = str(e.value)
    assert message.startswith(f"1 of 4 buffers differ from the golden {tmp_path / 'scene'} (ao)")
    assert f"MISMATCH ao with {tmp_path / 'scene.ao.exr'}: 1 of 5184 values differ; " \
           "first differing pixel (17, 5)" in message
    assert "largest difference" in message and "at (17, 5)" in message
    for b in ("depth", "normal", "ao_raw"):
        assert f"matches {b}: bit-identical" in message
    for name in ("scene.ao.actual.exr", "scene.ao.actual.png", "scene.ao.diff.exr"):
        assert (out / name).exists(), name
        assert str(out / name) in message
    assert not (out / "scene.depth.diff.exr").exists()
    # Within a tolerance the flipped bit passes; flipped back, the stale images are removed.
    assert_matches_golden(frame, tmp_path / "scene", tolerance=1e-6, output=out)
    frame.ao.view(np.uint32)[5, 17] ^= 1
    assert_matches_golden(frame, tmp_path / "scene", output=out)
    assert not any(out.iterdir())


def test_a_normal_channel_is_named(frame, tmp_path):
    record_golden(frame, tmp_path / "scene")
    frame.normal[1].view(np.uint32)[50, 3] ^= 1 << 30
    with pytest.raises(AssertionError, match=r"MISMATCH normal .* first differing pixel \(3, 50\) "
                                             r"channel y"):
        assert_matches_golden(frame, tmp_path / "scene", output=tmp_path / "out")


def test_the_report_is_the_tools(frame, small_scene, tmp_path, ssao_cli):
    # A golden one bit away from the render: `ssao render --check` and the assertion say the same.
    flipped = ssao.render(*small_scene, samples=16, radius=0.4)
    flipped.ao.view(np.uint32)[7, 40] ^= 1 << 20
    record_golden(flipped, tmp_path / "golden")
    with pytest.raises(AssertionError) as e:
        assert_matches_golden(frame, tmp_path / "golden", output=tmp_path / "out")
    scene = os.path.join(os.path.dirname(__file__), "..", "..", "scenes", "data", "default.scene")
    r = subprocess.run([str(ssao_cli), "render", scene, "--width", "96", "--height", "54",
                        "--samples", "16", "--radius", "0.4", "--check", str(tmp_path / "golden"),
                        "--out", str(tmp_path / "tool")], capture_output=True, text=True)
    assert r.returncode == 4
    tool_line = next(line for line in r.stderr.splitlines() if line.startswith("check ao:"))
    tool_report = tool_line.split(": ", 2)[2].split("; wrote ")[0]
    assert "first differing pixel (40, 7)" in tool_report
    assert tool_report in str(e.value)


def test_goldens_of_the_tool_are_goldens_here(frame, small_scene, tmp_path, ssao_cli):
    scene = os.path.join(os.path.dirname(__file__), "..", "..", "scenes", "data", "default.scene")
    subprocess.run([str(ssao_cli), "render", scene, "--width", "96", "--height", "54",
                    "--samples", "16", "--radius", "0.4", "--out", str(tmp_path / "tool")],
                   check=True, capture_output=True)
    assert_matches_golden(frame, tmp_path / "tool", output=tmp_path / "out")


def test_recording_never_overwrites_unless_told(frame, tmp_path):
    record_golden(frame, tmp_path / "scene")
    before = (tmp_path / "scene.ao.exr").read_bytes()
    other = ssao.render(ssao.builtin_mesh("box"), ssao.Camera(eye=(2, 2, 3), width=96, height=54),
                        radius=0.2)
    with pytest.raises(FileExistsError, match="scene.depth.exr"):
        record_golden(other, tmp_path / "scene")
    assert (tmp_path / "scene.ao.exr").read_bytes() == before
    (tmp_path / "scene.depth.exr").unlink()
    with pytest.raises(FileExistsError):  # one existing file is enough: nothing is written
        record_golden(other, tmp_path / "scene")
    assert not (tmp_path / "scene.depth.exr").exists()
    record_golden(other, tmp_path / "scene", overwrite=True)
    assert_matches_golden(other, tmp_path / "scene", output=tmp_path / "out")


def test_overwriting_rewrites_only_the_buffers_that_changed(frame, tmp_path):
    record_golden(frame, tmp_path / "scene")
    stamps = {b: os.stat(tmp_path / f"scene.{b}.exr").st_mtime_ns for b in FILES}
    for b in FILES:  # a recognisable old time, so that a rewrite cannot go unnoticed
        os.utime(tmp_path / f"scene.{b}.exr", ns=(stamps[b] - 10**9, stamps[b] - 10**9))
    assert record_golden(frame, tmp_path / "scene", overwrite=True) == []
    for b in FILES:
        assert os.stat(tmp_path / f"scene.{b}.exr").st_mtime_ns == stamps[b] - 10**9
    frame.ao.view(np.uint32)[3, 4] ^= 1  # one bit of one buffer
    written = record_golden(frame, tmp_path / "scene", overwrite=True)
    assert written == [str(tmp_path / "scene.ao.exr")]
    assert_matches_golden(frame, tmp_path / "scene", output=tmp_path / "out")
    assert not list(tmp_path.glob("*.diff.exr"))


def test_missing_goldens_and_bad_arguments(frame, tmp_path):
    with pytest.raises(AssertionError, match=r"no golden .*scene.depth.exr.*record_golden"):
        assert_matches_golden(frame, tmp_path / "scene", output=tmp_path / "out")
    record_golden(frame, tmp_path / "scene", buffers=["ao"])
    assert_matches_golden(frame, tmp_path / "scene", buffers=["ao"], output=tmp_path / "out")
    with pytest.raises(AssertionError, match="no golden"):
        assert_matches_golden(frame, tmp_path / "scene", output=tmp_path / "out")
    with pytest.raises(ValueError, match="buffers"):
        assert_matches_golden(frame, tmp_path / "scene", buffers=["colour"])
    with pytest.raises(ValueError, match="tolerance"):
        assert_matches_golden(frame, tmp_path / "scene", tolerance=-1)
    with pytest.raises(ssao.Error, match="render into it first"):
        assert_matches_golden(ssao.Frame(), tmp_path / "scene", buffers=["ao"])


def test_a_golden_of_another_size_fails(frame, small_scene, tmp_path):
    mesh, camera = small_scene
    camera.width = 95
    record_golden(ssao.render(mesh, camera, samples=16, radius=0.4), tmp_path / "scene")
    with pytest.raises(AssertionError, match=r"golden is 95x54, 1 channel, the render is 96x54"):
        assert_matches_golden(frame, tmp_path / "scene", output=tmp_path / "out")


def test_write_png_and_exr(frame, tmp_path):
    ssao.write_png(tmp_path / "ao.png", frame.ao)
    assert (tmp_path / "ao.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    ssao.write_exr(tmp_path / "depth.exr", frame.depth)
    with pytest.raises(ssao.Error, match=r"image: expected a 2-D array"):
        ssao.write_png(tmp_path / "x.png", np.zeros((2, 2, 3)))
    with pytest.raises(TypeError, match=r"image: expected real numbers"):
        ssao.write_png(tmp_path / "x.png", np.array([["a"]]))
    with pytest.raises(ssao.Error, match="cannot write"):
        ssao.write_png(tmp_path / "no" / "such" / "x.png", frame.ao)
