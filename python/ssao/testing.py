"""Golden-image tests of ssao frames, for pytest or any test runner.

A golden is a set of EXR files GOLDEN_PREFIX.<buffer>.exr (buffer: depth, normal, ao_raw, ao), as
`ssao render --out PREFIX` writes them and `ssao render --check` reads them.

    frame = ssao.render(mesh, camera, samples=16, radius=0.3)
    ssao.testing.assert_matches_golden(frame, "golden/ball")

On a mismatch the assertion writes each differing buffer (.actual.exr, and .actual.png for the
one-channel ones) and its difference image (|actual - golden|, .diff.exr) to the output folder,
and fails with the buffer, the first differing pixel (x, y, top row first) and the largest
difference: the report of `ssao render --check` and the C++ golden suite.

Goldens are written only by record_golden(), called deliberately (never by a test), and it
refuses to replace an existing file unless overwrite=True.
"""

import math
import os
import tempfile

from . import _ssao

BUFFERS = ("depth", "normal", "ao_raw", "ao")

__all__ = ["BUFFERS", "assert_matches_golden", "golden_paths", "output_dir", "record_golden"]


def golden_paths(golden_prefix, buffers=BUFFERS):
    """The file of each buffer: {buffer: GOLDEN_PREFIX.<buffer>.exr}."""
    prefix = os.fspath(golden_prefix)
    return {b: f"{prefix}.{b}.exr" for b in _checked_buffers(buffers)}


def output_dir():
    """Where failing assertions write their images: $SSAO_TEST_OUTPUT_DIR, else
    ./ssao-test-output."""
    return os.environ.get("SSAO_TEST_OUTPUT_DIR") or "ssao-test-output"


def assert_matches_golden(frame, golden_prefix, tolerance=0, *, buffers=BUFFERS, output=None):
    """Raises AssertionError unless every buffer of `frame` in `buffers` equals its golden file.

    tolerance: 0 compares every float32 bit (-0.0 differs from 0.0); T > 0 accepts
        |actual - golden| <= T per value (OpenImageIO's compare, as `ssao render --tolerance`).
    buffers: which buffers to compare; each golden file must exist.
    output: the folder for the actual and difference images (default: output_dir()); they are
        named after the golden's file name: <name>.<buffer>.actual.exr, .actual.png, .diff.exr.
    """
    if isinstance(tolerance, bool) or not isinstance(tolerance, (int, float)) or \
            not math.isfinite(tolerance) or tolerance < 0:
        raise ValueError(f"tolerance: {tolerance!r} is not a finite number >= 0")
    prefix = os.fspath(golden_prefix)
    goldens = golden_paths(prefix, buffers)
    missing = [p for p in goldens.values() if not os.path.exists(p)]
    if missing:
        raise AssertionError(
            f"no golden {', '.join(missing)}; record goldens deliberately with "
            f"ssao.testing.record_golden(frame, {prefix!r})")
    out = os.fspath(output) if output is not None else output_dir()
    os.makedirs(out, exist_ok=True)
    stem = os.path.join(out, os.path.basename(prefix))
    lines, failed = [], []
    for b, golden in goldens.items():
        actual_exr, actual_png = f"{stem}.{b}.actual.exr", f"{stem}.{b}.actual.png"
        matched, message = _ssao._check_buffer(frame, b, golden, tolerance or None,
                                               f"{stem}.{b}.diff.exr")
        if matched:
            for stale in (actual_exr, actual_png):  # of an earlier failing run
                if os.path.exists(stale):
                    os.remove(stale)
            lines.append(f"  matches {b}: {message}")
            continue
        failed.append(b)
        _ssao._write_buffer_exr(frame, b, actual_exr)
        wrote = actual_exr
        if b != "normal":
            _ssao._write_buffer_png(frame, b, actual_png)
            wrote += f" and {actual_png}"
        lines.append(f"  MISMATCH {b} with {golden}: {message}\n    wrote {wrote}")
    if failed:
        raise AssertionError(
            f"{len(failed)} of {len(goldens)} buffers differ from the golden {prefix} "
            f"({', '.join(failed)}):\n" + "\n".join(lines))


def record_golden(frame, golden_prefix, *, buffers=BUFFERS, overwrite=False):
    """Writes the golden files of `frame` (GOLDEN_PREFIX.<buffer>.exr); returns the paths written.

    Refuses (FileExistsError, nothing written) when any of them exists, unless overwrite=True.
    With overwrite=True a golden whose every float bit already equals the frame's buffer is left
    as it is (not rewritten, so a review sees only the buffers that changed) and is not in the
    returned list. Creates the golden's folder. Call it from a deliberate step (a script, a make
    target), never from a test.
    """
    goldens = golden_paths(golden_prefix, buffers)
    existing = [p for p in goldens.values() if os.path.exists(p)]
    if existing and not overwrite:
        raise FileExistsError(
            f"golden {', '.join(existing)} exists; pass overwrite=True to replace it")
    folder = os.path.dirname(os.fspath(golden_prefix))
    if folder:
        os.makedirs(folder, exist_ok=True)
    written = []
    with tempfile.TemporaryDirectory() as scratch:
        for b, path in goldens.items():
            if os.path.exists(path):
                matched, _ = _ssao._check_buffer(frame, b, path, None,
                                                 os.path.join(scratch, f"{b}.diff.exr"))
                if matched:
                    continue
            _ssao._write_buffer_exr(frame, b, path)
            written.append(path)
    return written


def _checked_buffers(buffers):
    if isinstance(buffers, str):
        buffers = (buffers,)
    buffers = tuple(buffers)
    unknown = [b for b in buffers if b not in BUFFERS]
    if unknown or not buffers:
        raise ValueError(f"buffers: {unknown or buffers!r}: expected some of {', '.join(BUFFERS)}")
    return buffers
