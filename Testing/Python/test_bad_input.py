"""Bad input to Particle Neighborhoods and Anisotropic Kernels: a clear error, no partial output.

Each case runs in its own pvbatch (the error text is only on its stderr).
Run: /usr/bin/python3 test_bad_input.py
"""
import os
import re
import subprocess
import sys

import raysuite_testing as rt

HERE = os.path.dirname(os.path.abspath(__file__))

EXPECTED = {
    "empty": r"The input has no points",
    "nan_coordinate": r"Point 2 has a NaN or infinite coordinate \(0\.2, nan, 0\)",
    "inf_coordinate": r"Point 4 has a NaN or infinite coordinate \(0\.4, 0, inf\)",
    "zero_h": r"The smoothing length array 'h' holds 0\.0+ at point 3: every h must be finite and positive",
    "negative_h": r"The smoothing length array 'h' holds -0\.50+ at point 1",
    "nan_h": r"The smoothing length array 'h' holds nan at point 0",
    "missing_h_array": r"Smoothing Length Source is 'Array', but no point array is selected",
    "zero_constant_h": r"Smoothing Length Source is 'Constant': set Smoothing Length to a positive value",
    "bad_kind": r"The boundary kind array 'BoundaryKind' holds 7\.0+ at point 2",
    "coincident": r"Cannot estimate the smoothing length.*Select a smoothing length array",
    "not_point_set": r"needs particles as a point set .* the input is a vtkImageData",
    "kernels_empty": r"The input has no points: Anisotropic Kernels needs a particle point set",
    "kernels_all_nan": r"Every particle has a NaN or infinite position or velocity, or a smoothing length that is zero, negative or not finite",
}


def main():
    failures = []
    for case, pattern in EXPECTED.items():
        run = subprocess.run(rt.XVFB + ["pvbatch", os.path.join(HERE, "bad_input_case.py"), case],
                             capture_output=True, text=True, timeout=120)
        text = run.stdout + run.stderr
        if run.returncode != 0 or "PASSED" not in run.stdout:
            failures.append("%s: the case script failed (rc %d):\n%s" % (case, run.returncode, text[-2000:]))
        elif "RAYSUITE_OUTPUT_POINTS 0 0" not in run.stdout:
            failures.append("%s: partial output: %s" % (case, re.findall(r"RAYSUITE_OUTPUT_POINTS.*", run.stdout)))
        elif not re.search(pattern, text):
            failures.append("%s: message /%s/ not found in:\n%s" % (case, pattern, text[-2000:]))
        else:
            print("ok   %-15s %s" % (case, re.search(pattern, text).group(0)))
    for f in failures:
        print("FAIL " + f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
