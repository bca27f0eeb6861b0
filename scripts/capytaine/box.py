#!/usr/bin/env python3
"""Generate the Capytaine test data of a floating box for the `shipmotion` RAO importers.

Writes shipmotion/tests/data/capytaine_box/ (committed; rerun to regenerate):

- box.1, box.3, box.hst        Capytaine's own WAMIT export, length scale L = 1
- box_L3.1, box_L3.3, box_L3.hst  the same with L = 3 (to test non-dimensionalisation
                                   and Capytaine 3.0.0's .hst exponent defect)
- box.nc                       Capytaine's own NetCDF export (NetCDF-4/HDF5, complex values
                               split along a `complex` dimension), with the dataset's
                               `inertia_matrix`, `hydrostatic_stiffness` and the `RAO`
                               variable from `capytaine.post_pro.rao` (with the extra roll
                               damping below as `dissipation`)
- box_nc3.nc                   the same dataset through xarray's scipy engine as NetCDF-3
                               64-bit offset (classic format)
- box_L3.4                     a WAMIT .4 file written by this script from Capytaine's RAO
                               (conjugated to exp(+i w t), non-dimensional with L = 3)
- expected_rao_at_g.csv        Capytaine's RAO converted here, with numpy, to the toolkit's
                               convention (motions of G, exp(+i w t), phase lead on the
                               crest at G): an independent check of the Rust conversions
- meta.json                    the body, mass properties and run parameters

The body: a rectangular box L x B x T = 12 x 6 x 2 m floating at its design draught
(mass = rho V), centre of gravity G = (0, 0, -0.3) m (GM = 0.8 m), radii of gyration about
G kxx = 2.1 m, kyy = kzz = 3.0 m. Rotation centre (reference point of the coefficients)
O = (0, 0, 0) on the waterline, so the importers must move the motions from O to G.
Hydrostatics with 2-point Gauss-Legendre quadrature (Capytaine's default one-point rule
is 0.6% low on C44 for a box). Irregular frequencies removed with a lid.

Conventions of Capytaine 3.0.0 (handled on the Rust side, see shipmotion::rao::capytaine and
shipmotion::rao::wamit):
- time dependence exp(-i w t): complex values are the conjugates of the toolkit's;
- wave direction beta = direction of propagation from +x (same as the toolkit's heading);
- phases relative to the incident wave at x = y = 0 (here G's horizontal position);
- its .1 export swaps the I and J columns; its .hst export uses the added-mass length
  exponents (3, 4, 5) instead of WAMIT's (2, 3, 4) when L != 1; its .3 export is
  conjugated and normalised as WAMIT's.

Usage: python3 scripts/capytaine/box.py   (needs `pip install capytaine scipy netCDF4`)
Runs in well under a minute on 2 cores.
"""

import json
import os

import numpy as np
import xarray as xr
import capytaine as cpt
from capytaine.io.wamit import export_wamit_1, export_wamit_hst, _export_wamit_excitation_force
from capytaine.io.xarray import separate_complex_values

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "..", "shipmotion", "tests", "data", "capytaine_box")

RHO = 1025.0
G_ACC = 9.81
L, B, T = 12.0, 6.0, 2.0
CG = np.array([0.0, 0.0, -0.3])
O = np.array([0.0, 0.0, 0.0])
KXX, KYY, KZZ = 2.1, 3.0, 3.0
ROLL_DAMPING_FRACTION = 0.05  # of critical, added as linear viscous roll damping
OMEGAS = np.linspace(0.3, 2.4, 10)
HEADINGS_DEG = np.array([0.0, 45.0, 90.0, 135.0, 180.0])
DOFS = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]


def skew(r):
    """S(r) v = r x v."""
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def rigid_mass_matrix(mass, cg_from_ref, inertia_at_cg):
    """6x6 rigid-body mass matrix about a reference point, CG at cg_from_ref from it."""
    r = np.asarray(cg_from_ref)
    S = skew(r)
    M = np.zeros((6, 6))
    M[:3, :3] = mass * np.eye(3)
    M[:3, 3:] = -mass * S
    M[3:, :3] = mass * S
    M[3:, 3:] = inertia_at_cg + mass * (r @ r * np.eye(3) - np.outer(r, r))
    return M


def main():
    os.makedirs(OUT, exist_ok=True)
    mesh = cpt.mesh_parallelepiped(size=(L, B, T + 1.0), center=(0, 0, (1.0 - T) / 2),
                                   faces_max_radius=0.7, name="box")
    hull = mesh.immersed_part()
    lid = hull.generate_lid(z=-0.01)
    body = cpt.FloatingBody(mesh=hull, lid_mesh=lid, dofs=cpt.rigid_body_dofs(rotation_center=O),
                            center_of_mass=CG, name="box")
    volume = L * B * T
    mass = RHO * volume
    body.mass = mass

    # Hydrostatics with the 2-point Gauss-Legendre rule.
    body_hs = cpt.FloatingBody(mesh=hull.with_quadrature("Gauss-Legendre 2"),
                               dofs=cpt.rigid_body_dofs(rotation_center=O),
                               center_of_mass=CG, mass=mass, name="box")
    C = body_hs.compute_hydrostatic_stiffness(rho=RHO, g=G_ACC)
    inertia_at_cg = mass * np.diag([KXX**2, KYY**2, KZZ**2])
    M = rigid_mass_matrix(mass, CG - O, inertia_at_cg)
    coords = {"influenced_dof": DOFS, "radiating_dof": DOFS}
    M_da = xr.DataArray(M, dims=["influenced_dof", "radiating_dof"], coords=coords)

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
    ds["inertia_matrix"] = M_da
    ds["hydrostatic_stiffness"] = C.assign_coords(coords)

    # Extra linear roll damping: fraction of critical at the roll natural frequency
    # (about O), iterating w_n = sqrt(C44 / (M44 + A44(w_n))) on the linearly
    # interpolated A44.
    a44 = ds["added_mass"].sel(influenced_dof="Roll", radiating_dof="Roll").values
    c44 = float(C.sel(influenced_dof="Roll", radiating_dof="Roll"))
    m44 = M[3, 3]
    wn = np.sqrt(c44 / m44)
    for _ in range(100):
        wn = np.sqrt(c44 / (m44 + np.interp(wn, OMEGAS, a44)))
    b44_visc = 2.0 * ROLL_DAMPING_FRACTION * np.sqrt(c44 * (m44 + np.interp(wn, OMEGAS, a44)))
    dissipation = np.zeros((6, 6))
    dissipation[3, 3] = b44_visc
    diss_da = xr.DataArray(dissipation, dims=["influenced_dof", "radiating_dof"], coords=coords)
    ds["RAO"] = cpt.post_pro.rao(ds, dissipation=diss_da)
    ds.attrs["extra_roll_damping_N_m_s"] = float(b44_visc)

    # NetCDF exports.
    cpt.export_dataset(os.path.join(OUT, "box.nc"), ds)
    ds3 = separate_complex_values(ds)
    for name in ["radiating_dof", "influenced_dof"]:
        ds3[name] = ds3[name].astype("S")
    ds3 = ds3.drop_vars([v for v in ds3.variables if ds3[v].dtype == object], errors="ignore")
    ds3.to_netcdf(os.path.join(OUT, "box_nc3.nc"), format="NETCDF3_64BIT", engine="scipy")

    # WAMIT exports (Capytaine's own writers).
    ds_w = ds.squeeze()  # single water_depth, rho, g
    for tag, ls in [("box", 1.0), ("box_L3", 3.0)]:
        export_wamit_1(ds_w, os.path.join(OUT, f"{tag}.1"), length_scale=ls)
        export_wamit_hst(ds_w, os.path.join(OUT, f"{tag}.hst"), length_scale=ls)
        _export_wamit_excitation_force(ds_w, "excitation_force", os.path.join(OUT, f"{tag}.3"),
                                       length_scale=ls)

    rao = ds["RAO"].squeeze().transpose("omega", "wave_direction", "radiating_dof")
    rao_conj = np.conj(rao.values)  # exp(+i w t), about O, phase at x = y = 0

    # .4 written here (WAMIT layout: PER BETA I |xi| phase Re Im, sorted by period), L = 3.
    ls = 3.0
    with open(os.path.join(OUT, "box_L3.4"), "w") as f:
        order = np.argsort(2 * np.pi / OMEGAS)
        for iw in order:
            per = 2 * np.pi / OMEGAS[iw]
            for ih, beta in enumerate(HEADINGS_DEG):
                for j in range(6):
                    x = rao_conj[iw, ih, j] * (ls if j >= 3 else 1.0)
                    f.write(f"{per:14.7E}{beta:14.7E}{j + 1:6d}{abs(x):14.7E}"
                            f"{np.degrees(np.angle(x)):14.7E}{x.real:14.7E}{x.imag:14.7E}\n")

    # Expected RAO at G in the toolkit convention: translation of G = xi_O + theta x (G - O).
    r = CG - O
    with open(os.path.join(OUT, "expected_rao_at_g.csv"), "w") as f:
        f.write("# Capytaine post_pro.rao of the box, conjugated to exp(+i w t) and moved from O to G\n")
        f.write("# by numpy in scripts/capytaine/box.py; rotations in rad/m\n")
        f.write("omega_rad_s,heading_deg," + ",".join(
            f"{d.lower()}_re,{d.lower()}_im" for d in DOFS) + "\n")
        for iw, w in enumerate(OMEGAS):
            for ih, beta in enumerate(HEADINGS_DEG):
                x = rao_conj[iw, ih, :].copy()
                x[:3] = x[:3] + np.cross(x[3:], r)
                f.write(f"{w:.12g},{beta:.12g}," + ",".join(
                    f"{v.real:.12e},{v.imag:.12e}" for v in x) + "\n")

    meta = {
        "body": "rectangular box",
        "length": L, "beam": B, "draught": T,
        "rho": RHO, "g": G_ACC,
        "mass": mass,
        "cg": CG.tolist(),
        "reference_point": O.tolist(),
        "radii_of_gyration": [KXX, KYY, KZZ],
        "roll_damping_fraction": ROLL_DAMPING_FRACTION,
        "roll_natural_frequency": float(wn),
        "extra_roll_damping_N_m_s": float(b44_visc),
        "omegas": OMEGAS.tolist(),
        "headings_deg": HEADINGS_DEG.tolist(),
        "panels_hull": int(hull.nb_faces),
        "panels_lid": int(lid.nb_faces),
        "capytaine_version": cpt.__version__,
        "hydrostatic_stiffness": np.asarray(C.values).tolist(),
    }
    with open(os.path.join(OUT, "meta.json"), "w") as f:
        json.dump(meta, f, indent=1)
    print(f"wrote {OUT}: {hull.nb_faces} hull panels, {lid.nb_faces} lid panels, "
          f"roll w_n = {wn:.4f} rad/s, B44 visc = {b44_visc:.6g} N m s")


if __name__ == "__main__":
    main()
