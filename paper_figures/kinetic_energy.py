"""Fig. KineticEnergy: translational kinetic energy vs distance travelled by the grains."""
from common import *


def setup(ax):
    # The experimental chute of Louge & Keast is 3 m long: 3000 mm / 2.968 mm ≈ 1011 D.
    ax.axvline(3000 / 2.968, color="k", ls="--", lw=0.8)
    ax.set_yscale("log")
    # A flow that stops falls to 10⁻⁸ mgD: it leaves the plot through its bottom, the threshold below
    # which a run is labelled stopped (ten decades would leave no room for the flows' own).
    bottom, top = ax.get_ylim()
    ax.set_ylim(max(bottom, 1e-3), top)
    readable_log(ax.yaxis)


per_angle(arguments(__doc__), "energy.csv", "distance", "kinetic_energy", "mean distance travelled along x  ($D$)",
          "translational kinetic energy per grain  ($mgD$)", size=(4.5, 3.2), legend_columns=2, setup=setup,
          draw_stopped=True)
