#!/usr/bin/env python3
"""Synthetic sea trials for the calibration tests, written independently of
the Rust fitting code (numpy only).

Run once; the outputs are committed and the Rust test reads them (it needs no
Python):

    python3 scripts/calibration/synth_trials.py

The trial: 3 runs of 15 min at 20 Hz, 2 observed stations. At each (run,
station) the four MII indices are known signals: the absolute value of a
narrow-band sum of cosines (`index(t) = |sum_j a_j cos(2 pi f_j t + phi_j)|`,
summed in component order, `t = i / fs`). The true thresholds give the true
episodes: starts of `index > threshold`, at the linear interpolation of the
upcrossing between the bracketing samples, and at the first sample when the
record starts above the threshold. Then the observers:

* each true episode is logged with probability `p`, at its start plus a
  normal timing error of standard deviation `sigma` (s); logged times outside
  the record are dropped;
* a logged episode carries its mode with probability `q`, else `unknown`;
* false events arrive as a homogeneous Poisson process of `false_per_min` per
  station; each carries `unknown` with probability `1 - q`, else one of the
  four modes uniformly.

Outputs in criteria/tests/data/calibration/synth/:

* components.csv: `run,station,mode,amplitude,freq_hz,phase_rad`;
* <run>-events.csv: `t,station,kind`, sorted by time;
* truth.json: the parameters, the record layout and the true episode counts
  per (run, station, mode) (a cross-check of the episode semantics).
"""

import json
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "..", "criteria", "tests", "data", "calibration", "synth")

FS = 20.0
DURATION = 900.0
RUNS = ["run-01", "run-02", "run-03"]
STATIONS = ["bridge", "aft"]
MODES = ["slide", "tip_frontal", "tip_sagittal", "yaw"]
# Standard deviation of each index's underlying signal.
STD = {"slide": 0.25, "tip_frontal": 0.10, "tip_sagittal": 0.07, "yaw": 0.05}
# True thresholds: tip_* are the ones to recover; slide and yaw are held at
# the values the fit is given.
THRESHOLDS = {"slide": 0.7, "tip_frontal": 0.18, "tip_sagittal": 0.12, "yaw": 0.175}
P_DETECT = 0.8
SIGMA_S = 0.5
Q_LABEL = 0.7
FALSE_PER_MIN = 0.2
N_COMPONENTS = 40
SEED = 11


def components(rng):
    """Narrow-band: frequencies in 0.08..0.25 Hz, a bell-shaped spectrum
    peaked at 0.14 Hz, amplitudes scaled to the target standard deviation."""
    out = []
    for run in RUNS:
        for st in STATIONS:
            for mode in MODES:
                f = np.sort(rng.uniform(0.08, 0.25, N_COMPONENTS))
                s = np.exp(-0.5 * ((f - 0.14) / 0.035) ** 2)
                a = np.sqrt(s)
                a *= STD[mode] * np.sqrt(2.0 / np.sum(a**2))
                ph = rng.uniform(0.0, 2.0 * np.pi, N_COMPONENTS)
                for j in range(N_COMPONENTS):
                    out.append((run, st, mode, float(a[j]), float(f[j]), float(ph[j])))
    return out


def signal(comps, run, st, mode, t):
    x = np.zeros_like(t)
    for r, s, m, a, f, ph in comps:
        if (r, s, m) == (run, st, mode):
            x = x + a * np.cos(2.0 * np.pi * f * t + ph)
    return np.abs(x)


def episodes(t, x, th):
    """Starts of x > th, as the event detector defines them."""
    starts = []
    if x[0] > th:
        starts.append(t[0])
    for i in range(1, t.size):
        if x[i - 1] <= th < x[i]:
            f = (th - x[i - 1]) / (x[i] - x[i - 1])
            starts.append(t[i - 1] + f * (t[i] - t[i - 1]))
    return starts


def main():
    rng = np.random.default_rng(SEED)
    os.makedirs(OUT, exist_ok=True)
    comps = components(rng)
    with open(os.path.join(OUT, "components.csv"), "w") as f:
        f.write("run,station,mode,amplitude,freq_hz,phase_rad\n")
        for c in comps:
            f.write(f"{c[0]},{c[1]},{c[2]},{c[3]!r},{c[4]!r},{c[5]!r}\n")
    n = int(round(DURATION * FS)) + 1
    t = np.arange(n) / FS
    counts = []
    logged_total = 0
    false_total = 0
    for run in RUNS:
        events = []
        for st in STATIONS:
            for mode in MODES:
                x = signal(comps, run, st, mode, t)
                ep = episodes(t, x, THRESHOLDS[mode])
                counts.append({"run": run, "station": st, "mode": mode, "episodes": len(ep)})
                for s in ep:
                    if rng.uniform() < P_DETECT:
                        tl = s + SIGMA_S * rng.standard_normal()
                        if 0.0 <= tl <= t[-1]:
                            kind = mode if rng.uniform() < Q_LABEL else "unknown"
                            events.append((tl, st, kind))
                            logged_total += 1
            nf = rng.poisson(FALSE_PER_MIN * t[-1] / 60.0)
            false_total += nf
            for tf in rng.uniform(0.0, t[-1], nf):
                kind = MODES[rng.integers(4)] if rng.uniform() < Q_LABEL else "unknown"
                events.append((float(tf), st, kind))
        events.sort()
        with open(os.path.join(OUT, f"{run}-events.csv"), "w") as f:
            f.write("t,station,kind\n")
            for tl, st, kind in events:
                f.write(f"{float(tl)!r},{st},{kind}\n")
    truth = {
        "fs_hz": FS,
        "samples": n,
        "runs": RUNS,
        "stations": STATIONS,
        "thresholds": THRESHOLDS,
        "fitted": ["tip_frontal", "tip_sagittal"],
        "detection_probability": P_DETECT,
        "timing_sd_s": SIGMA_S,
        "label_probability": Q_LABEL,
        "false_events_per_min": FALSE_PER_MIN,
        "logged_true_events": logged_total,
        "false_events": false_total,
        "episode_counts": counts,
    }
    with open(os.path.join(OUT, "truth.json"), "w") as f:
        json.dump(truth, f, indent=1)
        f.write("\n")
    print(f"logged {logged_total} true, {false_total} false events")


if __name__ == "__main__":
    main()
