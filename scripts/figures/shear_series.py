#!/usr/bin/python3
"""The shear series from gouge-shear's CSV against the shear strain: friction
tau / sigma_n, porosity (of the gap, and of the free particles when the CSV has it),
and the layer thickness. Columns are read by name, so CSVs with extra columns work.
"""
import gouge_figures as gf
import matplotlib.pyplot as plt


def main():
    p = gf.parser(__doc__)
    p.add_argument("csv", help="gouge-shear's time series (shear.csv)")
    p.add_argument("--out", required=True, help="the PNG to write")
    p.add_argument("--title", help="the figure's title (default: 'Shear: <CSV file stem>')")
    p.add_argument("--quiet", action="store_true", help="no line per file written")
    args = p.parse_args()
    s = gf.Series(args.csv)
    s.require("shear_strain", "friction", "porosity_gap", "thickness")
    g = s["shear_strain"]

    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True, constrained_layout=True)
    fig.suptitle(args.title or f"Shear: {gf.stem(args.csv)}", fontsize=11)
    ax[0].plot(g, s["friction"], color="tab:red", lw=1.2)
    ax[0].set_ylabel("friction tau / sigma_n [1]")
    ax[1].plot(g, s["porosity_gap"], color="tab:blue", lw=1.2, label="gap (between the plates)")
    if s.has("porosity_free_particles"):
        ax[1].plot(g, s["porosity_free_particles"], color="tab:cyan", lw=1.2,
                   label="free particles only (1 - V_free / V_gap)")
    ax[1].set_ylabel("porosity [1]")
    ax[1].legend(loc="best", fontsize=8)
    ax[2].plot(g, s["thickness"] * 1e3, color="tab:green", lw=1.2)
    ax[2].set_ylabel("thickness [mm]")
    ax[2].set_xlabel("shear strain [1]")
    for a in ax:
        a.grid(alpha=0.3)
    gf.save(fig, args.out, args.quiet)


if __name__ == "__main__":
    gf.run(main)
