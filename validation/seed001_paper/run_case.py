#!/usr/bin/python3
"""Seed 001 side by side with the paper (001_*.txt; targets in /work/shared/papers/README.md), README.md.

The bond modulus and bond radius multiplier (not given by the paper) are calibrated on E and UCS only with
`rockdem calibrate` (GSL Nelder-Mead); every other quantity is a prediction, reported with its distance from the
paper (pass = null: reported, not judged). Quick mode: the paper's specimen (100 x 100 x 200 mm, 0.03 m/s), on which
the committed calibration was made: E and UCS are judged against the calibration tolerance (3 %). Full mode: the
reduced-specimen protocol (50 x 50 x 100 mm, 0.3 m/s) is rerun from a neutral start (up to 30 runs), then the
paper's specimen is run with its result; E and UCS of that run are predictions of the transfer from the reduced
specimen.
"""
import json, math, os, subprocess, sys, time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from v2case import case_args, quantity, rockdem_run, write_result  # noqa: E402

SCENE = os.path.join(HERE, "seed001.toml")
ON_FILE = os.path.join(HERE, "seed001_on_file.toml")
# The calibration's reduced specimen, run as it was calibrated: 0.3 m/s with the physical inertia (density
# scaling 1) and the step 0.3 x critical (seed001.toml itself has the default scene's 16 and 0.8).
REDUCED = ["specimen.length=0.05", "specimen.width=0.05", "specimen.height=0.1", "loading.platen_speed=0.3",
           "numerics.density_scaling=1", "numerics.safety_factor=0.3"]
PAPER = {  # 001_*.txt as summarised in papers/README.md
    "E": 49.4e9, "UCS": 217.4e6, "peak_strain": 5.2e-3, "linear_end": 2.5e-3, "nu": 0.223, "nu_x": 0.220,
    "nu_y": 0.226, "breaks": 7082, "tensile_share": 5451 / 7082, "plane": 45.0, "tensile_peak": 45.0, "shear_peak": 30.0}
CAL_TOL = 0.03  # the calibration's stopping tolerance on E and UCS (rockdem calibrate --tolerance 0.03)


def peak_abs_angle(edges, counts):
    """Mean |angle| of the highest bin on each side of 0 (two symmetric peaks expected)."""
    c = np.asarray(counts, float)
    mid = 0.5 * (np.asarray(edges[:-1]) + np.asarray(edges[1:]))
    neg, pos = mid < 0, mid > 0
    if c.sum() == 0:
        return None
    return float(0.5 * (abs(mid[neg][np.argmax(c[neg])]) + abs(mid[pos][np.argmax(c[pos])])))


def main():
    a = case_args()
    t_case = time.time()
    quantities, notes = [], []
    rdm = os.path.join(a.build, "bin", "rockdem")
    quiet = ["output.xdmf=false", "output.figures=false", "output.snapshot_interval=1.0"]
    with open(os.path.join(HERE, "calibration_record.json")) as f:
        cal = json.load(f)
    if a.mode == "quick":
        rc, err, s, t = rockdem_run(a.build, SCENE, os.path.join(a.out, "paper_specimen"), quiet)
        run_dir, judged_cal = os.path.join(a.out, "paper_specimen"), True
        notes.append("quick: the paper's 100 x 100 x 200 mm specimen on which the committed calibration was made, "
                     f"calibrated values {cal['best']['overrides']} from calibration_record.json")
    else:
        # 1. the reduced specimen (genesis once), 2. calibration on it from a neutral start, 3. the paper's specimen.
        rc0, err0, s0, t0 = rockdem_run(a.build, SCENE, os.path.join(a.out, "reduced_genesis"), REDUCED + quiet)
        spec = os.path.join(a.out, "reduced_genesis", "run.h5")
        cmd = [rdm, "calibrate", ON_FILE, "--target-E", "49.4e9", "--target-ucs", "217.4e6",
               "--params", "bonds.modulus=40e9:3e9:300e9", "--params", "bonds.radius_multiplier=1.3:0.5:2.0",
               "--max-evals", "30", "--tolerance", str(CAL_TOL), "--threads", "1", "--out", os.path.join(a.out, "calibration"),
               "--set", f"specimen.file={spec}"] + sum((["--set", x] for x in REDUCED), [])
        tc = time.time()
        r = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ, OMP_WAIT_POLICY="passive"))
        print(r.stdout)
        with open(os.path.join(a.out, "calibration", "calibration.json")) as f:
            cal = json.load(f)
        quantities.append(quantity("calibration: E of the best evaluation (reduced specimen)", "Pa", PAPER["E"], "001_*.txt",
                                   cal["best"]["youngs_modulus_Pa"], CAL_TOL, time.time() - tc))
        quantities.append(quantity("calibration: UCS of the best evaluation (reduced specimen)", "Pa", PAPER["UCS"], "001_*.txt",
                                   cal["best"]["ucs_Pa"], CAL_TOL, time.time() - tc))
        sets = [x for x in cal["best"]["overrides"]] + quiet
        rc, err, s, t = rockdem_run(a.build, SCENE, os.path.join(a.out, "paper_specimen"), sets)
        run_dir, judged_cal = os.path.join(a.out, "paper_specimen"), False
        notes.append(f"full: calibration {cal['stop_reason']} after {len(cal['evaluations'])} runs, best {cal['best']['overrides']}; "
                     "then the 100 x 100 x 200 mm specimen at 0.03 m/s")
    quantities.append(quantity("run completed (exit 0)", "-", 0, "expected outcome", rc, 0, t, error_kind="absolute"))
    if s is None:
        return write_result(a.out, "seed001_paper", "Seed 001 side by side with the paper", a.mode, t_case, [], quantities,
                            "; ".join(notes), error=err[-2000:])
    R = s["results"]
    src = "001_*.txt (papers/README.md)"
    quantities.append(quantity("Young's modulus E" + (" (calibrated)" if judged_cal else " (prediction on the paper's specimen)"),
                               "Pa", PAPER["E"], src, R["youngs_modulus_Pa"], CAL_TOL, t, judged=judged_cal))
    quantities.append(quantity("UCS" + (" (calibrated)" if judged_cal else " (prediction on the paper's specimen)"),
                               "Pa", PAPER["UCS"], src, R["ucs_Pa"], CAL_TOL, t, judged=judged_cal))
    pred = [("strain at peak", "-", PAPER["peak_strain"], R["peak_strain"]),
            ("end of the linear stage (strain)", "-", PAPER["linear_end"], R.get("linear_end_strain")),
            ("Poisson's ratio", "-", PAPER["nu"], R.get("poisson_ratio")),
            ("Poisson's ratio x", "-", PAPER["nu_x"], R.get("poisson_ratio_x")),
            ("Poisson's ratio y", "-", PAPER["nu_y"], R.get("poisson_ratio_y")),
            ("bond breaks (total)", "breaks", PAPER["breaks"], R["breaks_total"]),
            ("tensile share of breaks", "-", PAPER["tensile_share"], R["tensile_fraction"]),
            ("failure plane angle to the axis", "deg", PAPER["plane"], R.get("failure_plane_angle_deg")),
            ("tensile break orientation peak |angle|", "deg", PAPER["tensile_peak"],
             peak_abs_angle(R["orientation"]["bin_edges_deg"], R["orientation"]["tensile_normal"])),
            ("shear break orientation peak |angle|", "deg", PAPER["shear_peak"],
             peak_abs_angle(R["orientation"]["bin_edges_deg"], R["orientation"]["shear_force"]))]
    for name, unit, ref, meas in pred:
        quantities.append(quantity(name + " (prediction)", unit, ref, src, meas, None, t, judged=False))
    notes.append(f"{s['specimen']['particles']} particles, {s['specimen']['bonds']} bonds, porosity {s['specimen']['porosity']:.3f}; "
                 f"{s['performance']['steps']} steps in {s['performance']['wall_s']:.0f} s; breaks before the peak "
                 f"{R['breaks_before_peak']}; predictions are reported with their distance from the paper, not judged "
                 "(pass = null)")
    figures = plot(a.out, run_dir, R)
    return write_result(a.out, "seed001_paper", "Seed 001 side by side with the paper", a.mode, t_case, figures, quantities,
                        "; ".join(notes))


def plot(out, run_dir, R):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    with h5py.File(os.path.join(run_dir, "run.h5"), "r") as f:
        ser = f["series"][:]
    fig, axs = plt.subplots(1, 3, figsize=(14, 4))
    ax = axs[0]
    ax.plot(ser["strain"] * 1e3, ser["stress"] / 1e6, "b-", label="rockdem")
    ax.plot([PAPER["peak_strain"] * 1e3], [PAPER["UCS"] / 1e6], "k*", ms=12, label="paper: UCS 217.4 MPa at 5.2e-3")
    e = np.linspace(0, PAPER["linear_end"], 10)
    ax.plot(e * 1e3, PAPER["E"] * e / 1e6, "k--", label="paper: E 49.4 GPa, linear to 2.5e-3")
    ax2 = ax.twinx()
    ax2.plot(ser["strain"] * 1e3, ser["ae_count"], "r-", lw=0.8)
    ax2.set_ylabel("bond breaks", color="r")
    ax.set_xlabel("axial strain [1e-3]"); ax.set_ylabel("stress [MPa]"); ax.legend(fontsize=7, loc="upper left")
    ax = axs[1]
    m = ser["stress"] > 0.05 * R["ucs_Pa"]
    ax.plot(ser["strain"][m] * 1e3, ser["nu_x"][m], label="nu_x"); ax.plot(ser["strain"][m] * 1e3, ser["nu_y"][m], label="nu_y")
    ax.axhline(PAPER["nu"], color="k", ls="--", label="paper 0.223")
    ax.set_ylim(-0.2, 0.8); ax.set_xlabel("axial strain [1e-3]"); ax.set_ylabel("Poisson's ratio"); ax.legend(fontsize=7)
    ax = axs[2]
    ed = np.asarray(R["orientation"]["bin_edges_deg"]); mid = 0.5 * (ed[1:] + ed[:-1])
    ax.bar(mid - 2, R["orientation"]["tensile_normal"], width=4, label="tensile (normal)")
    ax.bar(mid + 2, R["orientation"]["shear_force"], width=4, label="shear (force)")
    for x in (-45, 45):
        ax.axvline(x, color="C0", ls=":")
    for x in (-30, 30):
        ax.axvline(x, color="C1", ls=":")
    ax.set_xlabel("angle to the horizontal plane [deg]"); ax.set_ylabel("breaks"); ax.legend(fontsize=7)
    ax.set_title("dotted: paper peaks (tensile +-45, shear +-30)", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "seed001_vs_paper.png"), dpi=90)
    plt.close(fig)
    return ["seed001_vs_paper.png"]


if __name__ == "__main__":
    sys.exit(main())
