#!/usr/bin/env python3
"""Synthetic sea trials measured by a motion sensor, for the calibration
chain test (motion-sensor import, filter, rigid-body transfer, fit), written
independently of the Rust code (numpy only).

    python3 scripts/calibration/synth_sensor_trials.py

The ship: G moves and turns as sums of sines (components in
motion_components.csv: `run,channel,amplitude,freq_hz,phase_rad`, channels
x, y, z (m) and roll, pitch, yaw (rad, XYZ Bryant: R = Rx(roll) Ry(pitch)
Rz(yaw))). One observed station at P (SH from G, model axes = ship axes).
Its index is the quasi-static tipping ratio of the specific force in ship
axes, f = R^T (a_P - g) with g = (0, 0, -9.80665) m/s^2 in IN:
tip_frontal = |f_y| / f_z, tip_sagittal = |f_x| / f_z (a stand-in for a
person model: the chain, not the model, is under test). The acceleration of
P is the second central difference (h = 1e-3 s) of its position
x_G + R p. Episodes: starts of index > threshold (linear interpolation at the
upcrossing, first sample if the record starts above). Observers: as in
synth_trials.py (detection p, timing sd sigma, label probability q, false
events per minute, labels of false events unknown with probability 1 - q,
else uniform over the four modes).

The Rust test computes what a sensor at P_S reads from the same components,
adds noise, imports it, filters and rebuilds the station's index. Outputs in
criteria/tests/data/calibration/sensor/: motion_components.csv,
<run>-events.csv, truth.json.
"""

import json
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "..", "criteria", "tests", "data", "calibration", "sensor")

FS = 20.0
DURATION = 1200.0
RUNS = ["run-a", "run-b"]
STATION = [-30.0, 5.0, 6.0]
SENSOR = [10.0, -2.0, 3.0]
G = 9.80665
# (channel, standard deviation): translations m, angles rad.
CHANNELS = [("x", 0.4), ("y", 0.8), ("z", 1.0), ("roll", 0.09), ("pitch", 0.035), ("yaw", 0.02)]
THRESHOLDS = {"slide": 10.0, "tip_frontal": 0.16, "tip_sagittal": 0.10, "yaw": 10.0}
P_DETECT = 0.85
SIGMA_S = 0.6
Q_LABEL = 0.8
FALSE_PER_MIN = 0.15
N_COMPONENTS = 12
SEED = 5


def components(rng):
    out = []
    for run in RUNS:
        for ch, std in CHANNELS:
            f = np.sort(rng.uniform(0.07, 0.2, N_COMPONENTS))
            a = np.full(N_COMPONENTS, std * np.sqrt(2.0 / N_COMPONENTS))
            ph = rng.uniform(0.0, 2.0 * np.pi, N_COMPONENTS)
            for j in range(N_COMPONENTS):
                out.append((run, ch, float(a[j]), float(f[j]), float(ph[j])))
    return out


def channel(comps, run, ch, t):
    x = np.zeros_like(t)
    for r, c, a, f, ph in comps:
        if (r, c) == (run, ch):
            x = x + a * np.sin(2.0 * np.pi * f * t + ph)
    return x


def rotations(comps, run, t):
    a, b, c = (channel(comps, run, ch, t) for ch in ("roll", "pitch", "yaw"))
    n = t.size
    rx = np.zeros((n, 3, 3)); ry = np.zeros((n, 3, 3)); rz = np.zeros((n, 3, 3))
    rx[:, 0, 0] = 1; rx[:, 1, 1] = np.cos(a); rx[:, 1, 2] = -np.sin(a); rx[:, 2, 1] = np.sin(a); rx[:, 2, 2] = np.cos(a)
    ry[:, 1, 1] = 1; ry[:, 0, 0] = np.cos(b); ry[:, 0, 2] = np.sin(b); ry[:, 2, 0] = -np.sin(b); ry[:, 2, 2] = np.cos(b)
    rz[:, 2, 2] = 1; rz[:, 0, 0] = np.cos(c); rz[:, 0, 1] = -np.sin(c); rz[:, 1, 0] = np.sin(c); rz[:, 1, 1] = np.cos(c)
    return rx @ ry @ rz


def point_position(comps, run, t, p):
    xg = np.stack([channel(comps, run, ch, t) for ch in ("x", "y", "z")], axis=1)
    return xg + rotations(comps, run, t) @ np.asarray(p)


def station_index(comps, run, t):
    h = 1e-3
    acc = (point_position(comps, run, t + h, STATION) - 2 * point_position(comps, run, t, STATION)
           + point_position(comps, run, t - h, STATION)) / (h * h)
    f_in = acc - np.array([0.0, 0.0, -G])
    r = rotations(comps, run, t)
    f = np.einsum("nji,nj->ni", r, f_in)  # R^T f_in
    return np.abs(f[:, 1]) / f[:, 2], np.abs(f[:, 0]) / f[:, 2]


def episodes(t, x, th):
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
    with open(os.path.join(OUT, "motion_components.csv"), "w") as f:
        f.write("run,channel,amplitude,freq_hz,phase_rad\n")
        for c in comps:
            f.write(f"{c[0]},{c[1]},{c[2]!r},{c[3]!r},{c[4]!r}\n")
    n = int(round(DURATION * FS)) + 1
    t = np.arange(n) / FS
    counts = []
    for run in RUNS:
        tf, ts = station_index(comps, run, t)
        events = []
        for mode, x in (("tip_frontal", tf), ("tip_sagittal", ts)):
            ep = episodes(t, x, THRESHOLDS[mode])
            counts.append({"run": run, "mode": mode, "episodes": len(ep), "max_index": float(x.max())})
            for s in ep:
                if rng.uniform() < P_DETECT:
                    tl = s + SIGMA_S * rng.standard_normal()
                    if 0.0 <= tl <= t[-1]:
                        kind = mode if rng.uniform() < Q_LABEL else "unknown"
                        events.append((float(tl), "deck", kind))
        nf = rng.poisson(FALSE_PER_MIN * t[-1] / 60.0)
        for tf_ in rng.uniform(0.0, t[-1], nf):
            kind = ["slide", "tip_frontal", "tip_sagittal", "yaw"][rng.integers(4)] if rng.uniform() < Q_LABEL else "unknown"
            events.append((float(tf_), "deck", kind))
        events.sort()
        with open(os.path.join(OUT, f"{run}-events.csv"), "w") as f:
            f.write("t,station,kind\n")
            for tl, st, kind in events:
                f.write(f"{tl!r},{st},{kind}\n")
    truth = {
        "fs_hz": FS,
        "samples": n,
        "runs": RUNS,
        "station": STATION,
        "sensor": SENSOR,
        "thresholds": THRESHOLDS,
        "detection_probability": P_DETECT,
        "timing_sd_s": SIGMA_S,
        "label_probability": Q_LABEL,
        "false_events_per_min": FALSE_PER_MIN,
        "episode_counts": counts,
    }
    with open(os.path.join(OUT, "truth.json"), "w") as f:
        json.dump(truth, f, indent=1)
        f.write("\n")
    print(counts)


if __name__ == "__main__":
    main()
