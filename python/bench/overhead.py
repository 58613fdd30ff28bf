"""What a render costs through Python: ssao.render against the C++ render_frame, side by side.

    PYTHONPATH=build/python /usr/bin/python3 python/bench/overhead.py \
        [VIEW] [--width W] [--height H] [--runs N] [--threads T]

Both sides render the same Mesh and Camera objects with the same parameters (the option table's
defaults, the scene's radius) in this one process, in alternating order; the C++ side is timed in
C++ around render_frame, in the module's own copy of the library (ssao._ssao._time_render_frame,
python/src/bench_hooks.cpp), the Python side with time.perf_counter
around the ssao.render call (parameter handling, frame allocation, the GIL released and taken
back). Two forms: a new frame per call, and renders into one reused frame. Prints the medians of
each side's wall time, the Python side's overhead (of the medians, and the median of the ratios
of each C++/Python pair), and the median time each call spends outside the three passes it
renders: the part the binding could add to, measured in the same call and so far less noisy on
a shared machine than the wall times. Not a test: it asserts nothing.
"""

import argparse
import os
import platform
import statistics
import subprocess
import time

import ssao

HERE = os.path.dirname(os.path.abspath(__file__))


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def commit():
    r = subprocess.run(["git", "-C", HERE, "rev-parse", "--short", "HEAD"], capture_output=True,
                       text=True)
    dirty = subprocess.run(["git", "-C", HERE, "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    return (r.stdout.strip() or "unknown") + (" (modified)" if dirty else "")


def python_ms(mesh, camera, threads, frame=None):
    """(wall ms of the ssao.render call, ms of its three passes as the frame times them)."""
    t0 = time.perf_counter()
    result = ssao.render(mesh, camera, threads=threads, out=frame)
    t1 = time.perf_counter()
    passes = result.timings["total"]
    del result  # a new frame is freed after the clock stops, as the C++ side's
    return (t1 - t0) * 1e3, passes


def main():
    default_view = os.path.join(HERE, "..", "..", "..", "shared", "meshes", "sponza.view")
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("view", nargs="?", default=os.path.normpath(default_view))
    ap.add_argument("--width", type=int, default=1920)
    ap.add_argument("--height", type=int, default=1080)
    ap.add_argument("--runs", type=int, default=15, help="timed renders per side and form")
    ap.add_argument("--threads", type=int, default=os.cpu_count())
    a = ap.parse_args()

    mesh, camera = ssao.load_view(a.view)
    camera.width, camera.height = a.width, a.height
    t = a.threads
    reused_py, reused_cxx = ssao.Frame(), ssao.Frame()
    cxx_ms = ssao._ssao._time_render_frame
    forms = {
        "new frame per call": (lambda: cxx_ms(mesh, camera, t, None),
                               lambda: python_ms(mesh, camera, t)),
        "reused frame": (lambda: cxx_ms(mesh, camera, t, reused_cxx),
                         lambda: python_ms(mesh, camera, t, reused_py)),
    }
    frame = ssao.render(mesh, camera, threads=t)
    print(f"{os.path.basename(a.view)} {a.width}x{a.height}, {mesh.triangle_count} triangles, "
          f"{t} threads, kernel {frame.kernel}, default parameters; {a.runs} runs per side and "
          f"form, C++ and Python alternating")
    print(f"machine: {cpu_name()}, {os.cpu_count()} cores, load average "
          f"{os.getloadavg()[0]:.1f}; commit {commit()}")
    print("medians in ms; 'outside' = the call's wall time minus its three passes (raster, ssao, "
          "blur), i.e. what the call adds around the rendering")
    print(f"{'form':<20} {'C++ wall':>9} {'Python wall':>12} {'overhead':>9} "
          f"{'paired':>8} {'C++ outside':>12} {'Python outside':>15}")
    for name, (cxx, py) in forms.items():
        cxx(), py()  # warm-up: first-touch pages, thread pools
        c, p = [], []
        for i in range(a.runs):
            if i % 2:
                p.append(py()), c.append(cxx())
            else:
                c.append(cxx()), p.append(py())
        mc = statistics.median(w for w, _ in c)
        mp = statistics.median(w for w, _ in p)
        paired = statistics.median(pw / cw for (cw, _), (pw, _) in zip(c, p))
        oc = statistics.median(w - passes for w, passes in c)
        op = statistics.median(w - passes for w, passes in p)
        print(f"{name:<20} {mc:>9.2f} {mp:>12.2f} {(mp / mc - 1) * 100:>+8.1f}% "
              f"{(paired - 1) * 100:>+7.1f}% {oc:>12.3f} {op:>15.3f}")


if __name__ == "__main__":
    main()
