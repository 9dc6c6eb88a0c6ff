"""Fig. PackingFractionZ: packing fraction (smoothed over ±0.5D in z) for each angle."""
from common import *

per_angle(arguments(__doc__), "profile_z.csv", "packing_fraction_smoothed", "z", r"packing fraction $\nu$", "$z$  ($D$)",
          setup=lambda ax: ax.set_ylim(0, 15))
