#!/usr/bin/env python3
"""Reference zero-phase Butterworth outputs for shipmotion's filter tests.

Run once (needs numpy and scipy); the outputs are committed and the Rust
tests read them, so the tests need no Python:

    python3 scripts/calibration/filter_reference.py

Writes to shipmotion/tests/data/filter/:

* butter_coefficients.csv: `case,order,cutoff_hz,fs_hz,kind,index,value`, the
  transfer function `b`, `a` of `scipy.signal.butter(order, cutoff, fs=fs)`.
* butter_reference.csv: `t,x,<case>...`, a test signal and, per case, the
  zero-phase output. For the cases marked `ba` the output is
  `scipy.signal.filtfilt(*butter(order, cutoff, fs=fs), x)` (default padding:
  odd extension, padlen = 3 * max(len(a), len(b))). For the case marked `sos`
  (order 8 at a low cutoff, where the transfer-function form loses digits,
  see below) it is `sosfiltfilt(butter(..., output='sos'), x, padlen=3 * (order + 1))`:
  the same padding and initial conditions in exact arithmetic, evaluated in
  second-order sections.

The script also prints, per case, the largest difference between the `ba` and
`sos` evaluations so the choice of reference is visible.
"""

import os
import sys

import numpy as np
from scipy import signal

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "..", "shipmotion", "tests", "data", "filter")

FS = 20.0
# (name, order, cutoff_hz, reference form)
CASES = [
    ("o1_c2", 1, 2.0, "ba"),
    ("o2_c2", 2, 2.0, "ba"),
    ("o3_c1", 3, 1.0, "ba"),
    ("o4_c2", 4, 2.0, "ba"),
    ("o4_c05", 4, 0.5, "ba"),
    ("o5_c3", 5, 3.0, "ba"),
    ("o6_c2", 6, 2.0, "ba"),
    ("o8_c2", 8, 2.0, "ba"),
    ("o8_c02", 8, 0.2, "sos"),
]


def test_signal():
    """30 s at 20 Hz: an offset, a ramp (so the two ends differ), a slow and a
    fast sine, and deterministic pseudo-noise. The ends are not at rest, so
    the padding and initial conditions matter."""
    t = np.arange(600) / FS
    rng = np.random.default_rng(20261217)
    x = (
        1.5
        + 0.04 * t
        + np.sin(2 * np.pi * 0.12 * t + 0.4)
        + 0.35 * np.sin(2 * np.pi * 3.1 * t + 1.1)
        + 0.1 * rng.standard_normal(t.size)
    )
    return t, x


def main():
    os.makedirs(OUT, exist_ok=True)
    t, x = test_signal()
    cols = []
    with open(os.path.join(OUT, "butter_coefficients.csv"), "w") as f:
        f.write("case,order,cutoff_hz,fs_hz,kind,index,value\n")
        for name, order, fc, form in CASES:
            b, a = signal.butter(order, fc, fs=FS)
            for kind, v in (("b", b), ("a", a)):
                for i, c in enumerate(v):
                    f.write(f"{name},{order},{fc!r},{FS!r},{kind},{i},{float(c)!r}\n")
            y_ba = signal.filtfilt(b, a, x)
            sos = signal.butter(order, fc, fs=FS, output="sos")
            y_sos = signal.sosfiltfilt(sos, x, padlen=3 * max(len(a), len(b)))
            diff = np.max(np.abs(y_ba - y_sos))
            print(f"{name}: max |filtfilt(ba) - sosfiltfilt| = {diff:.3e}", file=sys.stderr)
            cols.append((name, y_ba if form == "ba" else y_sos))
    with open(os.path.join(OUT, "butter_reference.csv"), "w") as f:
        f.write("t,x," + ",".join(n for n, _ in cols) + "\n")
        for i in range(t.size):
            f.write(f"{float(t[i])!r},{float(x[i])!r}," + ",".join(repr(float(c[i])) for _, c in cols) + "\n")


if __name__ == "__main__":
    main()
