"""Fig. I(z): vertical profile of the inertial number I(z) = |<γ̇>(z)| D / sqrt(P(z)/ρ_g)."""
from common import *

args = arguments(__doc__)


def mean_line(ax, run, angle, colour):
    ax.axvline(summary(args, run)["mean_inertial_number"][0], color=colour, ls=":", lw=0.7)


def setup(ax):
    ax.axhspan(1.5, 6.5, color="0.9", zorder=0)  # where <I> is averaged
    ax.set_ylim(0, 12)
    ax.set_xlim(left=0)


per_angle(args, "profile_z.csv", "inertial_number", "z", "inertial number $I$", "$z$  ($D$)", setup=setup, each=mean_line)
