"""Records the example project's goldens: the one deliberate way to write them (the tests never
do). Refuses to replace existing goldens unless --overwrite is given, which rewrites only the
files whose buffer changed; review the diff after.

    PYTHONPATH=build/python python3 examples/python/record_goldens.py [--overwrite] [CASE ...]
"""

import argparse

import ssao
from cases import CASES, golden_prefix, render_case

ap = argparse.ArgumentParser(description="Records golden/<case>.<buffer>.exr")
ap.add_argument("cases", nargs="*", metavar="CASE", help=f"some of {', '.join(CASES)} (default: all)")
ap.add_argument("--overwrite", action="store_true", help="replace existing goldens")
a = ap.parse_args()
unknown = set(a.cases) - set(CASES)
if unknown:
    ap.error(f"unknown case {', '.join(sorted(unknown))}")
for name in a.cases or CASES:
    written = ssao.testing.record_golden(render_case(name), golden_prefix(name),
                                         overwrite=a.overwrite)
    for path in written:
        print("wrote", path)
    if not written:
        print(f"{name}: unchanged")
