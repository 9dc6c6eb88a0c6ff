"""Fig. temperatureY: transverse profile of the granular temperature at the flat base, smoothed over ±2.5D."""
from common import *

per_angle(arguments(__doc__), "profile_y.csv", "y", "temperature_base", "$y$  ($D$)", "basal-layer temperature $T$  ($gD$)",
          size=(4.5, 3.2), legend_columns=2, setup=lambda ax: (ax.set_yscale("log"), readable_log(ax.yaxis)))
