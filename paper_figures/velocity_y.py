"""Fig. vprofileY: transverse velocity profile, smoothed over ±2.5D in y, averaged over z."""
from common import *

per_angle(arguments(__doc__), "profile_y.csv", "y", "vx", "$y$  ($D$)", r"$v_x$ averaged over $z$  ($\sqrt{gD}$)",
          size=(4.5, 3.2), legend_columns=2)
