#!/usr/bin/env python3
"""Write the synthetic forward-speed datasets read by
shipmotion/tests/rao_importers.rs (capytaine_forward_speed_*), in the layout of
a Capytaine >= 2 dataset with forward speed: `forward_speed` a coordinate (or a
scalar), `RAO` (complex, forward_speed, omega, wave_direction, radiating_dof)
indexed by the wave frequency `omega`, and the coordinate
`encounter_omega(forward_speed, wave_direction, omega) = |omega - k U cos(beta)|`.

The RAO values are box_nc3.nc's (zero speed) at 0 m/s and, at every nonzero
speed, box_nc3.nc's times FACTOR (Capytaine's convention, exp(-i w t)); they are
synthetic, not a forward-speed computation: the tests check that each speed's
set is read from its own slice, with the zero-speed conversions.

Files:
- box_speeds_nc3.nc:         forward_speed = [0, 2] m/s
- box_speed2_nc3.nc:         forward_speed = 2 m/s (scalar)
- box_speeds_dup_nc3.nc:     forward_speed = [2, 2] m/s   (refused)
- box_speeds_neg_nc3.nc:     forward_speed = [-1, 2] m/s  (refused)
- box_speeds_fast_nc3.nc:    forward_speed = [0, 6] m/s, encounter frequency
                             <= 0 in following seas at the top frequencies (refused)
- box_speeds_badwe_nc3.nc:   forward_speed = [0, 2] m/s with encounter_omega
                             equal to omega (refused: not |omega - k U cos beta|)

Usage: python3 make_forward_speed.py   (needs numpy and scipy; run in this folder)
"""

import numpy as np
from scipy.io import netcdf_file

FACTOR = 0.5 - 0.25j
KEEP = ["omega", "wave_direction", "radiating_dof", "complex", "space_coordinate",
        "rotation_center", "center_of_mass", "g", "rho", "water_depth"]

src = netcdf_file("box_nc3.nc", "r", mmap=False)
rao0 = src.variables["RAO"][:]  # (complex, omega, wave_direction, radiating_dof)
omega = src.variables["omega"][:]
k = src.variables["wavenumber"][:]
beta = src.variables["wave_direction"][:]


def write(name, speeds, scalar=False, bad_encounter=False):
    out = netcdf_file(name, "w", version=1)
    out.title = "synthetic forward-speed test data from box_nc3.nc (make_forward_speed.py)"
    for d in ["omega", "wave_direction", "radiating_dof", "complex", "space_coordinate",
              "string1", "string2", "string5"]:
        out.createDimension(d, src.dimensions[d])
    for n in KEEP:
        v = src.variables[n]
        o = out.createVariable(n, v.typecode(), v.dimensions)
        if v.shape:
            o[...] = v[...]
        else:
            o[...] = v.getValue()
    speeds = np.asarray(speeds, dtype=float)
    if scalar:
        fs = out.createVariable("forward_speed", "d", ())
        fs[...] = speeds[0]
        rao = out.createVariable("RAO", "d", ("complex", "omega", "wave_direction", "radiating_dof"))
        c = (rao0[0] + 1j * rao0[1]) * (FACTOR if speeds[0] != 0 else 1.0)
        rao[0] = c.real
        rao[1] = c.imag
        speed_dims = ()
    else:
        out.createDimension("forward_speed", len(speeds))
        fs = out.createVariable("forward_speed", "d", ("forward_speed",))
        fs[:] = speeds
        rao = out.createVariable(
            "RAO", "d", ("complex", "forward_speed", "omega", "wave_direction", "radiating_dof"))
        data = np.zeros((2, len(speeds)) + rao0.shape[1:])
        for i, u in enumerate(speeds):
            c = (rao0[0] + 1j * rao0[1]) * (FACTOR if u != 0 else 1.0)
            data[0, i] = c.real
            data[1, i] = c.imag
        rao[...] = data
        speed_dims = ("forward_speed",)
    we = np.zeros((len(speeds), len(beta), len(omega)))
    for i, u in enumerate(speeds):
        for j, b in enumerate(beta):
            we[i, j] = omega if bad_encounter else np.abs(omega - k * u * np.cos(b))
    e = out.createVariable("encounter_omega", "d", speed_dims + ("wave_direction", "omega"))
    e[...] = we[0] if scalar else we
    out.close()


write("box_speeds_nc3.nc", [0.0, 2.0])
write("box_speed2_nc3.nc", [2.0], scalar=True)
write("box_speeds_dup_nc3.nc", [2.0, 2.0])
write("box_speeds_neg_nc3.nc", [-1.0, 2.0])
write("box_speeds_fast_nc3.nc", [0.0, 6.0])
write("box_speeds_badwe_nc3.nc", [0.0, 2.0], bad_encounter=True)
