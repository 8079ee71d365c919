#!/usr/bin/python3
"""Figures of one rockdem run (matplotlib, Debian's python3-matplotlib and python3-h5py).

Usage: /usr/bin/python3 scripts/plot_run.py RUN_DIR
Reads RUN_DIR/run.h5 (layout: dem/io/run_writer.h) and writes PNG files into RUN_DIR:
  stress_strain_ae.png   stress and cumulative AE count against axial strain (seed 000 Fig. 2b, seed 001 Fig. 2)
  poisson.png            Poisson's ratio nu, nu_x, nu_y against axial strain (seed 001 Fig. 4)
  orientation.png        orientation histograms of tensile and shear breaks (seed 001 Fig. 5)
  broken_specimen.png    the specimen at the last snapshot, coloured by broken bonds (seed 001 Fig. 3)
  cycles.png             stress and AE count against time (cyclic runs only)
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def column(f, table, name):
    """A column of a table: a compound dataset (rockdem's RunWriter) or a group of 1-D datasets."""
    if table not in f:
        return None
    t = f[table]
    if isinstance(t, h5py.Dataset):
        return np.asarray(t[name]) if t.dtype.names and name in t.dtype.names else None
    return np.asarray(t[name]) if name in t else None


def series(f, name):
    return column(f, "series", name)


def plot_stress_strain(f, out):
    e = series(f, "strain")
    s = series(f, "stress")
    ae = series(f, "ae_count")
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.plot(e * 1e3, s / 1e6, color="tab:blue", label="axial stress")
    ax.set_xlabel("axial strain (10$^{-3}$)")
    ax.set_ylabel("axial stress (MPa)", color="tab:blue")
    if ae is not None:
        ax2 = ax.twinx()
        ax2.plot(e * 1e3, ae, color="tab:red", label="AE count (broken bonds)")
        ax2.set_ylabel("cumulative AE count", color="tab:red")
    ax.set_title("Stress and AE count versus strain")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "stress_strain_ae.png"), dpi=120)
    plt.close(fig)


def plot_poisson(f, out):
    e = series(f, "strain")
    nu = series(f, "nu")
    if nu is None:
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    mask = e > 0
    for name, style in (("nu", "-k"), ("nu_x", "--"), ("nu_y", ":")):
        v = series(f, name)
        if v is not None:
            ax.plot(e[mask] * 1e3, v[mask], style, label=name.replace("nu", "ν"))
    ax.set_ylim(-0.2, 0.8)
    ax.set_xlabel("axial strain (10$^{-3}$)")
    ax.set_ylabel("Poisson's ratio")
    ax.set_title("Poisson's ratio from measurement particles")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "poisson.png"), dpi=120)
    plt.close(fig)


def plot_orientation(f, out):
    mode = column(f, "events", "mode")
    if mode is None or len(mode) == 0:
        return
    an = column(f, "events", "angle_normal_deg")
    asf = column(f, "events", "angle_shear_deg")
    bins = np.arange(-90, 91, 10)
    fig, axs = plt.subplots(1, 2, figsize=(9, 3.8), sharey=False)
    axs[0].hist(an[mode == 0], bins=bins, color="tab:orange", edgecolor="k")
    axs[0].set_title(f"tensile breaks ({int((mode == 0).sum())}): normal")
    axs[1].hist(asf[mode == 1], bins=bins, color="tab:green", edgecolor="k")
    axs[1].set_title(f"shear breaks ({int((mode == 1).sum())}): shear force")
    for ax in axs:
        ax.set_xlabel("angle to the horizontal plane (°)")
        ax.set_xticks(range(-90, 91, 30))
        ax.grid(alpha=0.3)
    axs[0].set_ylabel("count")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "orientation.png"), dpi=120)
    plt.close(fig)


def plot_broken(f, out):
    if "snapshots/position" not in f or f["snapshots/position"].shape[0] == 0:
        return
    x = np.asarray(f["snapshots/position"][-1])
    broken = np.asarray(f["snapshots/broken_bonds"][-1]) if "snapshots/broken_bonds" in f else np.zeros(len(x))
    fig = plt.figure(figsize=(8, 5))
    for k, (i, j, label) in enumerate(((0, 2, "x"), (1, 2, "y"))):
        ax = fig.add_subplot(1, 2, k + 1)
        order = np.argsort(broken)
        sc = ax.scatter(x[order, i] * 1e3, x[order, j] * 1e3, c=broken[order], s=4, cmap="inferno_r",
                        vmin=0, vmax=max(1, np.percentile(broken, 99)))
        ax.set_aspect("equal")
        ax.set_xlabel(f"{label} (mm)")
        ax.set_ylabel("z (mm)")
        ax.set_title(f"projection on {label}-z")
    fig.colorbar(sc, ax=fig.axes, label="broken bonds per particle")
    fig.suptitle("Broken specimen (last snapshot)")
    fig.savefig(os.path.join(out, "broken_specimen.png"), dpi=120)
    plt.close(fig)


def plot_cycles(f, out):
    cyc = series(f, "cycle")
    if cyc is None or cyc.max() < 1:
        return
    t = series(f, "time")
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t * 1e3, series(f, "stress") / 1e6, color="tab:blue")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("axial stress (MPa)", color="tab:blue")
    ax2 = ax.twinx()
    ax2.plot(t * 1e3, series(f, "ae_count"), color="tab:red")
    ax2.set_ylabel("cumulative AE count", color="tab:red")
    ax.set_title("Load cycles: stress and AE (Kaiser effect)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "cycles.png"), dpi=120)
    plt.close(fig)


def main(argv):
    if len(argv) != 2:
        print(__doc__)
        return 2
    out = argv[1]
    with h5py.File(os.path.join(out, "run.h5"), "r") as f:
        plot_stress_strain(f, out)
        plot_poisson(f, out)
        plot_orientation(f, out)
        plot_broken(f, out)
        plot_cycles(f, out)
    made = sorted(p for p in os.listdir(out) if p.endswith(".png"))
    print(json.dumps({"figures": made}))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
