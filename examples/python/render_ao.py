"""Loads a mesh and its camera, renders ambient occlusion, saves it as a PNG (README, "Python").

    python3 examples/python/render_ao.py [VIEW_OR_SCENE] [OUT.png]
"""
import sys

import ssao

view = sys.argv[1] if len(sys.argv) > 1 else "../shared/meshes/sponza.view"
mesh, camera = ssao.load_view(view)                     # a .view or .scene file: Mesh, Camera
camera.width, camera.height = 1920, 1080
frame = ssao.render(mesh, camera, samples=16, blur="depth")  # `ssao render`'s options by name
ssao.write_png(sys.argv[2] if len(sys.argv) > 2 else "ao.png", frame.ao)  # (1080, 1920) float32
print(frame.hashes["ao"], f"{frame.timings['total']:.1f} ms")  # the hash `ssao render --json` prints
