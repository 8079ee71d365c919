#!/usr/bin/python3
"""Random dense packing, elastic stage, against rockfem (isotropic). See README.md.

1. DEM between frictionless platens (loading.platen_friction = 0) -> E0, nu0 (interior strains from particle positions);
2. rockfem isotropic (E0, nu0), bonded platens (the no-slip limit of frictional platens);
3. DEM with the seed-001 platen condition (friction 0.5) -> apparent modulus (platen force / (L B) over the
   platen strain), lateral bulge along the height, every particle's displacement; compared with (2).
"""
import json
import math
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "report"))
sys.path.insert(0, str(HERE.parent / "lattice_elasticity"))
import h5py  # noqa: E402
import numpy as np  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

import vlib  # noqa: E402
import lattice as lt  # noqa: E402

SEED001 = HERE.parent.parent / "scenes" / "default.toml"
# The same scene on a stored specimen (specimen.file; no genesis keys): the second run of each size reads the
# first run's run.h5, so each specimen is generated once. Its numerics are set to those of default.toml below.
ON_FILE = HERE.parent / "seed001_paper" / "seed001_on_file.toml"


def scene(L, H, D, friction, strain, snapshots=8):
    """The seed-001 scene (scenes/default.toml) with a prism L x L x H, diameter D, unbreakable bonds, platen
    friction `friction` (the particles keep seed 001's 0.5), stopped at a small strain. Overrides are --set strings."""
    speed = 0.03
    t_total = strain * H / speed
    return [f"specimen.length={L}", f"specimen.width={L}", f"specimen.height={H}", f"specimen.mean_diameter={D}",
            f"loading.platen_friction={friction}", "bonds.tensile.mean=1.0e13", "loading.strain_limit=%r" % strain,
            "loading.post_peak_fraction=0.5", f"output.snapshot_interval={t_total / snapshots!r}",
            f"measurement.series_interval={t_total / 200!r}", "output.xdmf=false", "output.figures=false",
            "numerics.threads=1"]


# default.toml's keys that only drive the genesis (a stored specimen refuses them) or name the output folder.
NOT_ON_FILE = {"specimen.packing", "specimen.size_distribution", "specimen.size_std", "specimen.size_min",
               "specimen.size_max", "specimen.target_porosity", "specimen.seed", "output.directory"}


def flat(table, prefix=""):
    """{dotted.key: value} of a parsed TOML document."""
    out = {}
    for k, v in table.items():
        if isinstance(v, dict):
            out.update(flat(v, f"{prefix}{k}."))
        else:
            out[prefix + k] = v
    return out


def toml_value(v):
    return ("true" if v else "false") if isinstance(v, bool) else json.dumps(v) if isinstance(v, str) else repr(v)


def on_file(specimen):
    """Overrides that turn ON_FILE into default.toml on the stored `specimen` (the run.h5 of a default.toml run):
    every key of default.toml whose value ON_FILE does not share, so that the two scenes cannot drift apart."""
    import tomllib
    want = flat(tomllib.loads(SEED001.read_text()))
    have = flat(tomllib.loads(ON_FILE.read_text()))
    return [f"specimen.file={specimen}"] + [f"{k}={toml_value(v)}" for k, v in want.items()
                                            if k not in NOT_ON_FILE and have.get(k) != v]


def run(args, name, overrides, specimen=None):
    folder = args.out / name
    folder.mkdir(parents=True, exist_ok=True)
    scene_file = SEED001 if specimen is None else ON_FILE
    cmd = [vlib.rockdem(args.build), "run", scene_file, "--out", folder, "--quiet", "--threads", "1"]
    for o in overrides + ([] if specimen is None else on_file(specimen)):
        cmd += ["--set", o]
    t = vlib.run(cmd, log=folder / "rockdem.log")
    return t, json.loads((folder / "summary.json").read_text()), folder




def body(args, res):
    rockfem = vlib.rockfem(args.build)
    if args.mode == "quick":
        cases = [(0.05, 0.1, 0.009)]
    else:
        cases = [(0.1, 0.2, d) for d in (0.009, 0.008, 0.007, 0.006)]
    strain = 3e-4
    table = []
    for L, H, D in cases:
        tag = f"D{D*1e3:.0f}mm_{L*1e3:.0f}x{H*1e3:.0f}"
        # (1) frictionless platens (particle friction 0.5 as in seed 001): E0, nu0 from the interior
        t0, s0, f0 = run(args, f"{tag}_frictionless", scene(L, H, D, 0.0, strain))
        m0 = lt.measure(f0)
        area_e = s0["specimen"]["effective_area_m2"]
        E0 = m0["E"] * area_e / (L * L)      # stress over the prism's section L x B, as the FEM's
        nu0 = m0["nu"]
        # The FEM models the DEM material as an isotropic linear-elastic solid, which needs -1 < nu0 < 0.5; an
        # apparent nu0 outside that range means the comparison cannot be made for this size (a failed row, not
        # a crash).
        admissible = -1.0 < nu0 < 0.5
        res.add(f"{tag}: nu0 of the frictionless DEM within the isotropic elastic range (-1, 0.5)", "-", 0.5,
                "isotropic linear elasticity (the FEM's material model)", nu0, 0.0, run_time_s=t0, error_kind="absolute",
                error=0.0 if admissible else max(abs(nu0 - 0.5) if nu0 >= 0.5 else abs(nu0 + 1.0), 1e-12))
        if not admissible:
            res.note(f"{tag}: E0 = {E0:.4e} Pa, nu0 = {nu0:.4f} (frictionless DEM interior): no isotropic elastic solid "
                     "has this Poisson's ratio, so no FEM comparison for this size")
            continue
        # (3) seed-001 platens
        t1, s1, f1 = run(args, f"{tag}_mu05", scene(L, H, D, 0.5, strain), specimen=f0 / "run.h5")
        m1 = lt.measure(f1)
        with h5py.File(f1 / "run.h5", "r", swmr=True) as f:
            ser = f["series"][()]
        use = ser["strain"] >= 0.4 * ser["strain"].max()
        Eapp = np.polyfit(ser["strain"][use], ser["stress"][use], 1)[0] * area_e / (L * L)
        eps_end = float(ser["strain"][-1])
        # (2) rockfem isotropic bonded, same prism, the DEM's final platen strain, at every particle centre
        fdir = args.out / f"{tag}_fem"
        fdir.mkdir(exist_ok=True)
        x0 = m1["x0"]
        u = m1["u_final"]
        zlo = x0[:, 2].min() - D / 2       # the bottom platen sits at the lowest sphere's underside
        pts = np.column_stack([x0[:, 0], x0[:, 1], x0[:, 2] - zlo])
        pts[:, :2] = np.clip(pts[:, :2], 0, L)
        pts[:, 2] = np.clip(pts[:, 2], 0, H)
        np.savetxt(fdir / "points.txt", pts)
        vlib.fem_scene(fdir / "scene.toml", (L, L, H), eps_end,
                       {"material": "isotropic", "youngs_modulus": E0, "poisson_ratio": nu0, "platen": "bonded",
                        "degree": 1, "refinement": 3, "grading": 2.0, "write_vtu": False})
        tf = vlib.run([rockfem, "run", fdir / "scene.toml", "--out", fdir, "--points", fdir / "points.txt"],
                      log=fdir / "rockfem.log")
        fs = json.loads((fdir / "summary.json").read_text())
        uf = np.loadtxt(fdir / "points.txt")[:, 3:6]
        ok = np.all(np.isfinite(uf), axis=1)
        d = u[ok] - uf[ok]
        d -= d.mean(axis=0)          # the DEM's rigid offset (wall penetration) is not in the FEM
        ufc = uf[ok] - uf[ok].mean(axis=0)
        rms = float(np.sqrt(np.mean(np.sum(d**2, 1)) / np.mean(np.sum(ufc**2, 1))))
        # lateral bulge: mean outward normal displacement of particles within D of each vertical face, in 5 bins
        xo = x0[ok]
        nb = 5
        edges = np.linspace(zlo, zlo + H, nb + 1)
        bd, bf = [], []
        out_dem = np.zeros(len(xo))
        out_fem = np.zeros(len(xo))
        face = np.zeros(len(xo), bool)
        for ax_ in (0, 1):
            lo_f = xo[:, ax_] < xo[:, ax_].min() + D
            hi_f = xo[:, ax_] > xo[:, ax_].max() - D
            out_dem[lo_f] = -u[ok][lo_f, ax_]
            out_fem[lo_f] = -uf[ok][lo_f, ax_]
            out_dem[hi_f] = u[ok][hi_f, ax_]
            out_fem[hi_f] = uf[ok][hi_f, ax_]
            face |= lo_f | hi_f
        zc = []
        for i in range(nb):
            sel = face & (xo[:, 2] >= edges[i]) & (xo[:, 2] < edges[i + 1])
            zc.append(0.5 * (edges[i] + edges[i + 1]) - zlo)
            bd.append(out_dem[sel].mean())
            bf.append(out_fem[sel].mean())
        bd, bf = np.array(bd), np.array(bf)
        bulge_err = float(np.sqrt(np.mean((bd - bf) ** 2)) / np.max(np.abs(bf)))
        ttot = t0 + t1 + tf
        table.append((D, ttot, abs(Eapp / fs["apparent_modulus_Pa"] - 1), bulge_err, rms, m1["n_particles"]))
        # Tolerances: a random packing of ~10 particles across is a continuum only to a few percent (the spread of E
        # between seeds at D = 7 mm is ~3 %, docs/performance.md / seed 001); 5 % apparent modulus, bulge profile
        # 25 % of its maximum, displacement RMS 10 % (particle-scale fluctuations of a random packing).
        res.add(f"{tag}: apparent modulus, DEM mu=0.5 vs FEM bonded", "Pa", fs["apparent_modulus_Pa"],
                "rockfem isotropic (E0, nu0 of the frictionless DEM), bonded platens", float(Eapp), 0.05, run_time_s=ttot,
                detail={"E0": E0, "nu0": nu0, "particles": m1["n_particles"]})
        res.add(f"{tag}: lateral bulge along the height (RMS / max)", "-", 0.0, "rockfem bonded, face particles binned",
                bulge_err, 0.25, error_kind="absolute", run_time_s=ttot)
        res.add(f"{tag}: particle displacement RMS relative error", "-", 0.0, "rockfem bonded at particle centres",
                rms, 0.10, error_kind="absolute", run_time_s=ttot)
        # the same material between frictionless and frictional platens: away from the platens the interior
        # moduli should agree to the 5 % of a continuum comparison (the platen condition only acts near the ends)
        res.add(f"{tag}: interior E with platen mu=0.5 vs E0 (platen mu=0)", "Pa", E0, "frictionless-platen DEM interior (step 1)",
                m1["E"] * area_e / (L * L), 0.05, run_time_s=t1)
        res.note(f"{tag}: E0 = {E0:.4e} Pa, nu0 = {nu0:.4f} (frictionless DEM interior); DEM mu=0.5 interior E = "
                 f"{m1['E'] * area_e / L**2:.4e}, nu = {m1['nu']:.4f}; apparent E DEM = {Eapp:.4e}, FEM = "
                 f"{fs['apparent_modulus_Pa']:.4e}; DEM run times {t0:.1f} + {t1:.1f} s, FEM {tf:.1f} s")
        fig, ax = plt.subplots(figsize=(4.5, 3.6))
        ax.plot(bd * 1e6, zc, "o-", label="DEM mu=0.5 (face particles)")
        ax.plot(bf * 1e6, zc, "s--", label="FEM bonded")
        ax.set_xlabel("outward lateral displacement (um)")
        ax.set_ylabel("height (m)")
        ax.legend(fontsize=7)
        ax.set_title(tag, fontsize=9)
        res.figure(fig, f"bulge_{tag}.png")
    fig = vlib.error_vs_time_figure(
        [("apparent modulus", [r[1] for r in table], [r[2] for r in table], [f"D={r[0]*1e3:.0f}" for r in table]),
         ("bulge", [r[1] for r in table], [r[3] for r in table], None),
         ("displacement RMS", [r[1] for r in table], [r[4] for r in table], None)],
        "random packing vs FEM: error against run time")
    res.figure(fig, "error_vs_time.png")
    if len(table) > 1:
        fig, ax = plt.subplots(figsize=(4.5, 3.6))
        for j, lab in ((2, "apparent modulus"), (3, "bulge"), (4, "displacement RMS")):
            ax.semilogy([r[0] * 1e3 for r in table], [r[j] for r in table], "o-", label=lab)
        ax.set_xlabel("D (mm)")
        ax.set_ylabel("error")
        ax.legend(fontsize=7)
        res.figure(fig, "error_vs_D.png")


if __name__ == "__main__":
    sys.exit(vlib.main("random_packing_fem", "Random dense packing elastic stage vs rockfem (bonded platens)", body))
