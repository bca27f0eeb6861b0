#!/usr/bin/env python3
"""Write box_undamped_nc3.nc: box_nc3.nc with its RAO variable replaced by the
undamped potential-flow RAOs (no extra roll damping), solved here with numpy
from the dataset's own coefficients, in Capytaine's convention (exp(-i w t),
motions of rotation_center, phases on the crest at x = y = 0):

    [-w^2 (M + A(w)) - i w B(w) + C] xi = F(w, beta)

which is what `capytaine.post_pro.rao(dataset)` computes without `dissipation`.
An independent check of the Rust rebuild (shipmotion::rao::capytaine::
CapytaineDataset::rebuilt_rao_set with RollDamping::None). The attribute
extra_roll_damping_N_m_s is set to 0.

Usage: python3 make_undamped.py   (needs numpy and scipy; run in this folder)
"""

import numpy as np
from scipy.io import netcdf_file

src = netcdf_file("box_nc3.nc", "r", mmap=False)
out = netcdf_file("box_undamped_nc3.nc", "w", version=2)
for k, v in src._attributes.items():
    setattr(out, k, v)
out.extra_roll_damping_N_m_s = np.float64(0.0)
for name, dim in src.dimensions.items():
    out.createDimension(name, dim)

omega = src.variables["omega"][:]
M = src.variables["inertia_matrix"][:]
C = src.variables["hydrostatic_stiffness"][:]
A = src.variables["added_mass"][:]
B = src.variables["radiation_damping"][:]
F = src.variables["excitation_force"][:]  # (complex, omega, dir, influenced)
Fc = F[0] + 1j * F[1]
rao = np.zeros_like(Fc)
for iw, w in enumerate(omega):
    H = -w**2 * (M + A[iw]) - 1j * w * B[iw] + C
    for ih in range(Fc.shape[1]):
        rao[iw, ih, :] = np.linalg.solve(H, Fc[iw, ih, :])

for name, v in src.variables.items():
    o = out.createVariable(name, v.typecode(), v.dimensions)
    for k, a in v._attributes.items():
        setattr(o, k, a)
    if name == "RAO":
        o[0] = rao.real
        o[1] = rao.imag
    else:
        o[...] = v[...] if v.shape else v.getValue()
out.close()
src.close()
print("wrote box_undamped_nc3.nc")
