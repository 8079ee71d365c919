#!/usr/bin/python3
"""Seed 000: AE number and stress versus strain, and the Kaiser effect under load cycles (README.md).

1. monotonic run of seed000_kaiser.toml: stress and cumulative AE count (one event per broken bond) vs strain;
2. cyclic run, loads to 20/40/60/80 % of the monotonic UCS, unloads to 2 MPa, then to failure; the felicity
   ratio FR = stress at AE onset on reload / previous maximum stress, per cycle, from summary.json `kaiser`
   (onset: first sample of a reload with >= 3 events since the reload began, measure/kaiser.h).
Expected FR = 1 within FR_TOL; a cycle whose previous loading emitted no AE has no memory to show, so for it only
the lower bound applies (AE must stay quiet up to the previous maximum).
"""
import os, sys, time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "seed001_paper"))
from v2case import case_args, quantity, rockdem_run, write_result  # noqa: E402
SCENE = os.path.join(HERE, "seed000_kaiser.toml")
MONO = os.path.join(HERE, "seed000_monotonic.toml")
# Quick: a 35 x 35 x 70 mm prism (234 spheres, D / width = 20 %), physical inertia, dt = 0.6 x critical; full: the
# 100 x 100 x 200 mm prism of seed 001 (about 8000 spheres) with scenes/default.toml's density scaling 16 and
# safety 0.8 (the inertia of a 0.12 m/s test, validation/convergence and docs/performance.md "The default scene";
# without them the two runs take about 25 core-minutes).
MODES = {"quick": ["specimen.length=0.035", "specimen.width=0.035", "specimen.height=0.07"],
         "full": ["numerics.density_scaling=16", "numerics.safety_factor=0.8"]}
# FR tolerance 0.1: the onset needs 3 events, and the stress rises by a few percent of the previous maximum while
# they accumulate once breaking resumes; rocks show FR falling below 1 near the peak (felicity effect, Lavrov
# 2003), so a deviation beyond 10 % is a physical finding, not noise.
FR_TOL = 0.10


def run(build, scene, out, sets):
    rc, err, s, t = rockdem_run(build, scene, out, sets)
    if rc != 0:
        print(err, file=sys.stderr)
    with h5py.File(os.path.join(out, "run.h5"), "r") as f:
        ser = f["series"][:]
    return rc, s, ser, t


def q(name, unit, ref, src, meas, err, tol, ok, t, kind=None):
    del err
    return quantity(name, unit, ref, src, meas, tol, t, error_kind=kind or "relative", judged=ok is not None, ok=ok)


def main():
    a = case_args()
    t_case = time.time()
    quantities, figures = [], []
    rc_m, sm, serm, tm = run(a.build, MONO, os.path.join(a.out, "monotonic"), MODES[a.mode])
    ucs = sm["results"]["ucs_Pa"]
    quantities.append(q("monotonic run completed (exit 0)", "-", 0, "expected outcome", rc_m, rc_m, 0, rc_m == 0, tm, "absolute"))
    # Seed 000: "stress and AE number both rise with strain" -- AE count is non-decreasing and most events come
    # with rising stress up to the peak; reported (pass = null): the paper gives no numbers.
    quantities.append(q("monotonic UCS", "Pa", None, "seed 000 gives no value", ucs, None, None, None, tm))
    quantities.append(q("monotonic AE events (bond breaks)", "events", None, "seed 000 gives no value",
                        sm["results"]["breaks_total"], None, None, None, tm))
    pre = sm["results"]["breaks_before_peak"]
    quantities.append(q("share of AE events before the peak", "-", None, "seed 000: AE rises with stress", pre / max(1, sm["results"]["breaks_total"]),
                        None, None, None, tm))
    # The cyclic run stops at the scene's 0.8 x the peak of its final loading (loading/cyclic.cpp: the post-peak
    # stop compares with the peak of the branch being loaded, so an unload is not taken for failure).
    sets = MODES[a.mode] + [f"loading.cyclic.reference_strength={ucs:.6e}"]
    rc_c, sc, serc, tc = run(a.build, SCENE, os.path.join(a.out, "cyclic"), sets)
    quantities.append(q("cyclic run completed (exit 0)", "-", 0, "expected outcome", rc_c, rc_c, 0, rc_c == 0, tc, "absolute"))
    cyc = serc["cycle"]
    ae = serc["ae_count"]
    for k in sc.get("kaiser", []):
        c = k["cycle"]
        # AE during the loading before this reload (cycle index c - 1 in the series' numbering).
        prev = ae[cyc == c - 1]
        prev_active = len(prev) > 0 and prev.max() - prev.min() > 0
        fr = k["felicity_ratio"]
        if fr is None:
            # No onset: the reload reached its target (above the previous maximum) with fewer than 3 events, so AE
            # stayed quiet past the previous maximum -- the Kaiser effect holds, and FR > (reload max / previous max).
            rl = serc["stress"][(cyc == c) & (serc["loading"] > 0)]
            bound = float(rl.max() / k["previous_max_stress_Pa"]) if len(rl) else None
            quantities.append(q(f"cycle {c}: no AE onset up to the reload's maximum: FR > this bound (one-sided: >= 0.9)", "-", 1.0,
                                "Kaiser effect (seed 000)", bound, None, FR_TOL, bound is not None and bound >= 1 - FR_TOL, tc, "absolute"))
            continue
        ok = abs(fr - 1) <= FR_TOL if prev_active else fr >= 1 - FR_TOL
        quantities.append(q(f"cycle {c}: felicity ratio" + ("" if prev_active else " (no AE in the previous loading: FR >= 0.9 only)"),
                            "-", 1.0, "Kaiser effect (seed 000; VALIDATION_NOTES)", fr, fr - 1, FR_TOL, ok, tc, "absolute"))
    figures += plot(a.out, serm, serc, sc)
    return write_result(a.out, "seed000_kaiser", "Seed 000: AE and stress vs strain, Kaiser effect", a.mode, t_case, figures,
                        quantities,
                        f"{sm['specimen']['particles']} particles (FCC, D = 7 mm), {sm['specimen']['bonds']} bonds; "
                        f"monotonic UCS {ucs / 1e6:.1f} MPa used as the cycles' reference strength; {sc.get('kaiser_method', '')}; "
                        "pass = null: reported, not judged (seed 000 gives no numbers).")


def plot(out, serm, serc, sc):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return []
    figs = []
    for name, ser, title in (("monotonic", serm, "monotonic"), ("cyclic", serc, "load cycles")):
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot(ser["strain"] * 1e3, ser["stress"] / 1e6, "b-", label="stress")
        ax.set_xlabel("axial strain [1e-3]"); ax.set_ylabel("stress [MPa]", color="b")
        ax2 = ax.twinx()
        ax2.plot(ser["strain"] * 1e3, ser["ae_count"], "r-", label="AE number")
        ax2.set_ylabel("cumulative AE number", color="r")
        ax.set_title(f"seed 000, {title}")
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"{name}_stress_ae.png"), dpi=90)
        plt.close(fig)
        figs.append(f"{name}_stress_ae.png")
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(serc["stress"] / 1e6, serc["ae_count"], "k-", lw=0.8)
    for k in sc.get("kaiser", []):
        ax.axvline(k["previous_max_stress_Pa"] / 1e6, color="g", ls=":", lw=0.8)
        if k["onset_stress_Pa"] is not None:
            ax.axvline(k["onset_stress_Pa"] / 1e6, color="r", ls="--", lw=0.8)
    ax.set_xlabel("stress [MPa]"); ax.set_ylabel("cumulative AE number")
    ax.set_title("AE vs stress (green: previous max, red: AE onset)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "kaiser_ae_vs_stress.png"), dpi=90)
    plt.close(fig)
    figs.append("kaiser_ae_vs_stress.png")
    return figs


if __name__ == "__main__":
    sys.exit(main())
