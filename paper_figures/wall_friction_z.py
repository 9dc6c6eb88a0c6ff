"""Fig. muW: friction coefficient profile on the side walls for each angle."""
from common import *


def setup(ax):
    ax.axvline(0.596, color="k", ls=":", lw=0.8)  # the microscopic grain-wall friction
    ax.set_ylim(0, 15)


per_angle(arguments(__doc__), "wall_z.csv", "wall_friction", "z", r"$\mu_W(z) = |f_t(z)| / |f_n(z)|$", "$z$  ($D$)",
          setup=setup)
