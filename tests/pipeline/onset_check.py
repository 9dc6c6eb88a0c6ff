#!/usr/bin/python3
"""θ_min from a sweep (pipeline/report/onset.py): bracketed, or the bound a one-sided sweep gives, and the
verdict against a paper range: a bound outside the range ± tolerance contradicts it, one overlapping
it decides nothing. Run by CTest."""

from pipeline.report.onset import Onset, onset

# The paper's side-wall sweep shape: stopped at 13°, flowing from 14°.
assert onset([(13, False), (14, True), (15, True)]) == Onset("at", 14)
assert onset([(13, False), (14, True)]).verdict(14, 14, 0.5) is True
assert onset([(13, False), (15, True)]).verdict(14, 14, 0.5) is False
# A run flowing below a stopped one does not lower θ_min: the flow above the largest stopped angle counts.
assert onset([(12, True), (13, False), (15, True)]) == Onset("at", 15)
# Periodic y, all stopped from 5° to 9°: θ_min > 9°, outside 6–7° ± 0.5°.
stopped = onset([(a, False) for a in (5, 6, 7, 8, 9)])
assert stopped == Onset("above", 9) and stopped.text() == "> 9"
assert stopped.verdict(6, 7, 0.5) is False
# All stopped at 5–7°: θ_min > 7° is still inside 6–7° ± 0.5°: undecided.
assert onset([(a, False) for a in (5, 6, 7)]).verdict(6, 7, 0.5) is None
# Bumpy base, all flowing from 21°: θ_min ≤ 21°, which 22° ± 1° still allows; from 20°, it does not.
bumpy = onset([(21, True), (22, True)])
assert bumpy.verdict(22, 22, 1) is None and bumpy.deciding_run() == "a run below 21° that stops"
flows = onset([(20, True), (21, True)])
assert flows.text() == "≤ 20" and flows.verdict(22, 22, 1) is False
assert onset([]) is None
assert Onset("at", 14).deciding_run() is None
print("onset: bracketed, above and at-most bounds, and their verdicts, as stated")
