"""Fixtures of the module's tests: the shared meshes, the `ssao` tool to compare with, and the
project hash computed here in Python (independently of the module)."""

import copy
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import ssao

ROOT = pathlib.Path(__file__).resolve().parents[2]
SHARED_MESHES = ROOT.parent / "shared" / "meshes"


def fnv1a(data):
    """64-bit FNV-1a over bytes: the project hash (README, `ssao render --json`)."""
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


def array_hashes(frame):
    """The project hash of each buffer, from the NumPy arrays alone."""
    return {"depth": fnv1a(frame.depth.tobytes()),
            "normal": fnv1a(np.dstack(frame.normal).tobytes()),  # x, y, z per pixel
            "prim_id": fnv1a(frame.prim_id.tobytes()),
            "ao_raw": fnv1a(frame.ao_raw.tobytes()),
            "ao": fnv1a(frame.ao.tobytes())}


@pytest.fixture(scope="session")
def ssao_cli():
    """The `ssao` tool of the same build ($SSAO_CLI, which ctest sets; else build/tool/ssao)."""
    path = pathlib.Path(os.environ.get("SSAO_CLI") or ROOT / "build" / "tool" / "ssao")
    if not path.exists():
        pytest.fail(f"no ssao tool at {path}: build it, or set SSAO_CLI")
    return path


@pytest.fixture(scope="session")
def tool_json(ssao_cli, tmp_path_factory):
    """Runs `ssao render FILE ARGS --json` (its images into a scratch folder), returns the JSON."""
    out = tmp_path_factory.mktemp("tool")

    def run(file, *args):
        r = subprocess.run([str(ssao_cli), "render", str(file), *map(str, args), "--json",
                            "--out", str(out / "render")], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        return json.loads(r.stdout)
    return run


@pytest.fixture(scope="session")
def shared_view():
    """A .view of ../shared/meshes, loaded once per session."""
    loaded = {}

    def load(name):
        if name not in loaded:
            path = SHARED_MESHES / f"{name}.view"
            if not path.exists():
                pytest.fail(f"{path} is missing: the shared meshes are part of the test data")
            loaded[name] = ssao.load_view(path)
        mesh, camera = loaded[name]
        return mesh, copy.copy(camera)  # each test sets its own size
    return load


@pytest.fixture
def small_scene():
    """The bundled default scene at 96x54: a fast render for the tests of behaviour."""
    mesh, camera = ssao.load_view(ROOT / "scenes" / "data" / "default.scene")
    camera.width, camera.height = 96, 54
    return mesh, camera
