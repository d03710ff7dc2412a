"""ContourTreeDepthImages in pvbatch: segmentation, bundle writer, LDI Reader and Explorer, bad input.

Each case runs in its own pvbatch (errors are only on its stderr).
Run: /usr/bin/python3 test_contour_tree_depth_images.py [CASE ...]
"""
import os
import re
import subprocess
import sys

import raysuite_testing as rt

HERE = os.path.dirname(os.path.abspath(__file__))
GOOD = ["segmentation", "many_branches", "bundle", "time_series"]
BAD = {
    "bad_components": (r"needs a one-component array; 'f' has 3", "RAYSUITE_OUTPUT points 0 arrays 0"),
    "bad_nan": (r"2 of 120 scalar values are NaN or infinite", "RAYSUITE_OUTPUT points 0 arrays 0"),
    "bad_writer_input": (r"not the image output of Contour Tree Segmentation", "RAYSUITE_OUTPUT file 0"),
}


def main():
    cases = sys.argv[1:] or GOOD + list(BAD)
    failures = []
    for case in cases:
        run = subprocess.run(rt.XVFB + ["pvbatch", os.path.join(HERE, "contour_tree_depth_images_case.py"),
                                        case, os.path.join(rt.WORK_DIR, case)],
                             capture_output=True, text=True, timeout=600)
        text = run.stdout + run.stderr
        if run.returncode != 0 or "PASSED" not in run.stdout:
            failures.append("%s failed (rc %d):\n%s" % (case, run.returncode, text[-3000:]))
            continue
        if case in BAD:
            pattern, nothing = BAD[case]
            if not re.search(pattern, text):
                failures.append("%s: no error matching %r:\n%s" % (case, pattern, text[-2000:]))
            if nothing not in run.stdout:
                failures.append("%s: partial output:\n%s" % (case, run.stdout[-1000:]))
        print("%s: ok" % case)
    if failures:
        print("\n\n".join(failures))
        sys.exit(1)
    print("PASSED")


if __name__ == "__main__":
    main()
