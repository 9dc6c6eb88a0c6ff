"""Fig. temperatureZ: vertical profile of the granular temperature averaged over y, with the basal points."""
from common import *

args = arguments(__doc__)


def basal_point(ax, run, angle, colour):
    # The basal layer's T, drawn at the height of its grains' centres (about D/2).
    t = summary(args, run)["basal_temperature"]
    ax.errorbar([t[0]], [0.5], xerr=[t[1]], fmt="o", ms=4, color=colour)


def setup(ax):
    ax.set_xscale("log")
    readable_log(ax.xaxis)
    ax.set_ylim(0, 13)


# Only where the flow is (ν above flatchute-analyze's 0.05): the few ballistic grains above it have
# temperatures of no profile.
per_angle(args, "profile_z.csv", "temperature", "z", "granular temperature $T$  ($gD$)", "$z$  ($D$)", setup=setup,
          each=basal_point, keep=lambda t: t["packing_fraction"] > 0.05)
