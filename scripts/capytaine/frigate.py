#!/usr/bin/env python3
"""Hydrodynamic database of the toolkit's built-in generic frigate, computed with Capytaine.

Writes shipmotion/data/rao/frigate.nc (committed, embedded in the crate by
`shipmotion::rao::builtin`; rerun this script to regenerate it) and prints a summary.

Ship: a generic frigate of about Halifax-class size (docs/references.md, "Benchmark ships": Lpp 124.5 m, beam 16.4 m
(14.8 m waterline), draught 4.98 m, displacement about 4 750 t). It is NOT the Halifax hull
(whose lines are not public): a parametric hull of those main dimensions, with
- waterline half-breadth (B/2) W(xi), xi = 2x/Lpp in [-1, 1]: forebody W = 1 - xi^1.8 (fine
  entrance, stem at the FP), afterbody W = 1 - (1 - 0.62) |xi|^2 (transom 62% of the beam);
- draught profile T D(xi): full draught from 55% aft to 75% forward of midship, a rounded
  forefoot to the stem at the FP, a rising run aft to a transom immersed 20% of T;
- sections y = b(xi) (1 - zeta^n(xi)), zeta = depth / local draught: U-shaped amidships
  (n = n_mid, midship coefficient n/(n+1) ~ 0.78), V-shaped forward (n -> 1.2 at the stem),
  fuller aft (n -> 2.0 at the transom); n_mid is set by bisection so the displacement is
  4 750 t (rho = 1025 kg/m^3) for the analytic hull, then the mesh's own volume is used.
Only the immersed hull is meshed (linear potential flow needs no more), with port/starboard
symmetry, and a lid on the inner waterplane to remove irregular frequencies.

Mass properties (choices, documented in shipmotion::rao::builtin):
- mass = rho * (mesh displaced volume), G on the centreline above the centre of buoyancy
  (LCG = LCB: floating level), KG such that GM_T = 1.6 m;
- radii of gyration about G: kxx = 0.40 B_wl = 5.92 m, kyy = 0.25 Lpp, kzz = 0.26 Lpp.
- coefficients are computed about G (rotation centre = G) with the mesh shifted so that G is
  at x = y = 0: phases are then relative to the wave crest at G, as the toolkit's RAOs.

Extra linearised viscous roll damping: 7% of critical (bilge keels, hull friction and eddies at
low speed; lift from hull, keels and fins at speed would add more), B44v = 2 zeta
sqrt(C44 (I44 + A44(w_n))). The Rust side (builtin.rs) applies the same damping when it solves
the equations of motion from these coefficients; the dataset's `RAO` variable is Capytaine's
own `post_pro.rao` with that damping, kept as a cross-check.

Frequencies 0.10 .. 2.00 rad/s every 0.05 (39), headings 0 .. 180 deg every 15 (13).
Hydrostatics with the 2-point Gauss-Legendre rule.

Usage: python3 scripts/capytaine/frigate.py   (needs `pip install capytaine scipy netCDF4`;
a few minutes on 2 cores)
"""

import os
import time

import numpy as np
import xarray as xr
import capytaine as cpt

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "..", "shipmotion", "data", "rao", "frigate.nc")

RHO = 1025.0
G_ACC = 9.81
LPP, BWL, T = 124.5, 14.8, 4.98
TARGET_DISPLACEMENT = 4750.0e3  # kg
GM = 1.6
KXX, KYY, KZZ = 0.40 * BWL, 0.25 * LPP, 0.26 * LPP
ROLL_DAMPING_FRACTION = 0.07
OMEGAS = np.round(np.arange(0.10, 2.0001, 0.05), 10)
HEADINGS_DEG = np.arange(0.0, 180.01, 15.0)
DOFS = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]

PF, PA, WT = 1.8, 2.0, 0.62  # waterline: forebody exponent, afterbody exponent, transom ratio
DT = 0.20  # transom immersion / T
N_BOW, N_AFT = 1.2, 2.0


def waterline(xi):
    return np.where(xi > 0, 1 - np.clip(xi, 0, 1) ** PF, 1 - (1 - WT) * np.clip(-xi, 0, 1) ** PA)


def draught(xi):
    d = np.ones_like(xi)
    f = xi > 0.75
    a = xi < -0.55
    d[f] = np.sqrt(np.clip(1 - ((xi[f] - 0.75) / 0.25) ** 2, 0, 1))
    d[a] = 1 - (1 - DT) * ((-0.55 - xi[a]) / 0.45) ** 1.6
    return d


def section_exponent(xi, n_mid):
    return np.where(xi > 0, n_mid - (n_mid - N_BOW) * np.clip(xi, 0, 1),
                    n_mid - (n_mid - N_AFT) * np.abs(xi) ** 1.5)


def analytic_displacement(n_mid):
    xi = np.linspace(-1, 1, 40001)
    n = section_exponent(xi, n_mid)
    area = BWL * waterline(xi) * T * draught(xi) * n / (n + 1)
    return RHO * np.trapezoid(area, xi) * LPP / 2


def half_hull_mesh(n_mid, nx=72, nz=8, ns=4):
    """Port half (y >= 0) of the immersed hull; normals into the fluid."""
    # Cosine-clustered stations, finer at the ends.
    xi = -np.cos(np.linspace(0, np.pi, nx + 1))
    zeta = np.linspace(0, 1, nz + 1)
    b = BWL / 2 * waterline(xi)
    d = T * draught(xi)
    n = section_exponent(xi, n_mid)
    verts = []
    index = {}
    for i in range(nx + 1):
        for j in range(nz + 1):
            index[(i, j)] = len(verts)
            verts.append((xi[i] * LPP / 2, b[i] * (1 - zeta[j] ** n[i]), -zeta[j] * d[i]))
    faces = []
    for i in range(nx):
        for j in range(nz):
            faces.append([index[(i, j)], index[(i + 1, j)], index[(i + 1, j + 1)], index[(i, j + 1)]])
    # Transom at xi = -1: vertical flat face x = -Lpp/2, normal -x.
    s = np.linspace(0, 1, ns + 1)
    tindex = {}
    for j in range(nz + 1):
        for k in range(ns + 1):
            tindex[(j, k)] = len(verts)
            verts.append((-LPP / 2, s[k] * b[0] * (1 - zeta[j] ** n[0]), -zeta[j] * d[0]))
    for j in range(nz):
        for k in range(ns):
            faces.append([tindex[(j, k)], tindex[(j, k + 1)], tindex[(j + 1, k + 1)], tindex[(j + 1, k)]])
    return cpt.Mesh(vertices=np.array(verts), faces=np.array(faces), name="frigate_half")


def main():
    t0 = time.time()
    lo, hi = 2.0, 8.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if analytic_displacement(mid) > TARGET_DISPLACEMENT:
            hi = mid
        else:
            lo = mid
    n_mid = 0.5 * (lo + hi)

    half = half_hull_mesh(n_mid)
    mesh0 = cpt.ReflectionSymmetricMesh(half, plane="xOz", name="frigate")
    # Hydrostatics of the unshifted hull to place G.
    probe = cpt.FloatingBody(mesh=mesh0.with_quadrature("Gauss-Legendre 2"), dofs=cpt.rigid_body_dofs(),
                             center_of_mass=(0, 0, 0), name="probe")
    volume = probe.disp_volume
    cob = probe.center_of_buoyancy
    bmt = probe.transversal_metacentric_radius
    zg = cob[2] + bmt - GM
    lcb = cob[0]
    shift = np.array([-lcb, 0.0, 0.0])
    mesh = mesh0.translated(shift)
    cg = np.array([0.0, 0.0, zg])
    mass = RHO * volume
    lid = mesh.generate_lid(z=-0.02)
    dofs = cpt.rigid_body_dofs(rotation_center=cg)
    body = cpt.FloatingBody(mesh=mesh, lid_mesh=lid, dofs=dofs, center_of_mass=cg, mass=mass, name="frigate")
    body_hs = cpt.FloatingBody(mesh=mesh.with_quadrature("Gauss-Legendre 2"), dofs=cpt.rigid_body_dofs(rotation_center=cg),
                               center_of_mass=cg, mass=mass, name="frigate")
    C = body_hs.compute_hydrostatic_stiffness(rho=RHO, g=G_ACC)
    coords = {"influenced_dof": DOFS, "radiating_dof": DOFS}
    M = np.diag([mass, mass, mass, mass * KXX**2, mass * KYY**2, mass * KZZ**2])

    test_matrix = xr.Dataset(coords={
        "omega": OMEGAS,
        "wave_direction": np.radians(HEADINGS_DEG),
        "radiating_dof": DOFS,
        "water_depth": [np.inf],
        "rho": [RHO],
        "g": [G_ACC],
    })
    solver = cpt.BEMSolver()
    ds = solver.fill_dataset(test_matrix, body, progress_bar=False)
    ds["inertia_matrix"] = xr.DataArray(M, dims=["influenced_dof", "radiating_dof"], coords=coords)
    ds["hydrostatic_stiffness"] = C.assign_coords(coords)

    a44 = ds["added_mass"].sel(influenced_dof="Roll", radiating_dof="Roll").squeeze().values
    c44 = float(C.sel(influenced_dof="Roll", radiating_dof="Roll"))
    m44 = M[3, 3]
    wn = np.sqrt(c44 / m44)
    for _ in range(200):
        wn = np.sqrt(c44 / (m44 + np.interp(wn, OMEGAS, a44)))
    b44v = 2 * ROLL_DAMPING_FRACTION * np.sqrt(c44 * (m44 + np.interp(wn, OMEGAS, a44)))
    diss = np.zeros((6, 6))
    diss[3, 3] = b44v
    ds["RAO"] = cpt.post_pro.rao(ds, dissipation=xr.DataArray(diss, dims=["influenced_dof", "radiating_dof"], coords=coords))

    keep = ["added_mass", "radiation_damping", "excitation_force", "hydrostatic_stiffness", "inertia_matrix", "RAO"]
    out = ds.drop_vars([v for v in ds.data_vars if v not in keep])  # coordinates stay
    out.attrs = dict(ds.attrs)
    out.attrs.update({
        "title": "mii built-in generic frigate (parametric hull of about Halifax-class size)",
        "script": "scripts/capytaine/frigate.py",
        "lpp_m": LPP, "beam_wl_m": BWL, "draught_m": T,
        "displacement_t": mass / 1000.0, "volume_m3": volume,
        "section_exponent_midship": n_mid,
        "lcb_aft_of_midship_m": -lcb,
        "kb_m": T + cob[2], "bmt_m": bmt, "kg_m": T + zg, "gm_m": GM,
        "kxx_m": KXX, "kyy_m": KYY, "kzz_m": KZZ,
        "roll_damping_fraction": ROLL_DAMPING_FRACTION,
        "roll_natural_frequency_rad_s": wn,
        "extra_roll_damping_N_m_s": b44v,
        "panels_hull": int(mesh.nb_faces), "panels_lid": int(lid.nb_faces),
        "waterplane_area_m2": float(probe.waterplane_area),
    })
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    cpt.export_dataset(OUT, out)
    dt = time.time() - t0
    rao = ds["RAO"].squeeze()
    heave = np.abs(rao.sel(radiating_dof="Heave", wave_direction=np.pi).values)
    roll = np.abs(rao.sel(radiating_dof="Roll", wave_direction=np.pi / 2).values)
    print(f"wrote {OUT} in {dt:.0f} s: {mesh.nb_faces} hull + {lid.nb_faces} lid panels, "
          f"displacement {mass / 1000:.0f} t, Cb {volume / (LPP * BWL * T):.3f}, "
          f"Awp {probe.waterplane_area:.1f} m2, KB {T + cob[2]:.3f} m, BMt {bmt:.3f} m, KG {T + zg:.3f} m, "
          f"LCB {-lcb:.2f} m aft of midship, n_mid {n_mid:.3f}")
    print(f"roll w_n {wn:.4f} rad/s (T = {2 * np.pi / wn:.2f} s), B44v {b44v:.4e} N m s")
    print(f"head-seas heave peak {heave.max():.3f} m/m at {OMEGAS[heave.argmax()]:.2f} rad/s; "
          f"beam-seas roll peak {np.degrees(roll.max()):.2f} deg/m at {OMEGAS[roll.argmax()]:.2f} rad/s")


if __name__ == "__main__":
    main()
