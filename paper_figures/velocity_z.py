"""Fig. vprofileZ: height profile of the velocity along x in the central part of the flow."""
from common import *

per_angle(arguments(__doc__), "profile_z.csv", "vx_centre", "z", r"$v_x$ in the central third of the width  ($\sqrt{gD}$)",
          "$z$  ($D$)", setup=lambda ax: ax.set_ylim(0, 15))
