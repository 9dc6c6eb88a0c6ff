"""Fig. Pbase: normalised pressure from each contact with the base, smoothed over ±1D in y."""
from common import *

per_angle(arguments(__doc__), "profile_y.csv", "base_y", "base_pressure", "$y$  ($D$)",
          r"$P_B(y)$, mean normalised to $\tilde H$", size=(4.5, 3.2), legend_columns=2)
