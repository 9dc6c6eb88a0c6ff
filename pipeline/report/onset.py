"""θ_min from a sweep of runs: the angle where flow starts, or the bound on it the sweep gives.

A sweep brackets θ_min when it has a stopped run below a flowing one: θ_min is then the smallest
flowing angle above the largest stopped one. A sweep whose runs all stopped says only θ_min > the
largest angle run; one whose runs all flow says only θ_min ≤ the smallest angle run. Both bounds are
results: a bound that leaves the paper's range (± its tolerance) contradicts the paper.
"""
from dataclasses import dataclass


@dataclass(frozen=True)
class Onset:
    kind: str     # "at" (bracketed), "above" (θ_min > angle: all stopped), "at_most" (θ_min ≤ angle: all flow)
    angle: float  # degrees

    def text(self):
        return {"at": f"{self.angle:g}", "above": f"> {self.angle:g}", "at_most": f"≤ {self.angle:g}"}[self.kind]

    def deciding_run(self):
        """The run that would turn this bound into a bracket."""
        return {"above": f"a run above {self.angle:g}° that flows",
                "at_most": f"a run below {self.angle:g}° that stops"}.get(self.kind)

    def verdict(self, low, high, tolerance):
        """True: within the paper's [low, high] ± tolerance; False: contradicts it; None: a bound that
        does not decide (it overlaps the range)."""
        if self.kind == "at":
            return low - tolerance <= self.angle <= high + tolerance
        if self.kind == "above":
            return False if self.angle >= high + tolerance else None
        return False if self.angle < low - tolerance else None


def onset(angles_flowing):
    """angles_flowing: [(angle in degrees, True when the run flows)]; None when there are no runs."""
    if not angles_flowing:
        return None
    stopped = [a for a, f in angles_flowing if not f]
    flowing = [a for a, f in angles_flowing if f]
    if not stopped:
        return Onset("at_most", min(flowing))
    above = [a for a in flowing if a > max(stopped)]
    return Onset("at", min(above)) if above else Onset("above", max(stopped))
