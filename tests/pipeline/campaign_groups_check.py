#!/usr/bin/python3
"""`make campaign GROUPS=a,b` runs only those groups' runs, and refuses a group the preset does not have,
naming the ones it has; the campaign starts the longest runs first by the cost model. Run by CTest on
the smoke preset's manifest."""
import os
import tempfile
import types

from pipeline.campaign import cost
from pipeline.campaign.local import longest_first
from pipeline.campaign.preset import Preset, selected_runs

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
work = tempfile.mkdtemp()  # no run simulated yet: each has its whole predicted time left
preset = Preset(types.SimpleNamespace(preset="smoke", build="build", work=work, data=os.path.join(root, "data")))
assert selected_runs(preset, None) == preset.runs
bumpy = selected_runs(preset, "bumpy")
assert bumpy == preset.group_runs["bumpy"] and bumpy, bumpy
both = selected_runs(preset, "periodic_y,bumpy")
assert both == [r for r in preset.runs if r in preset.group_runs["bumpy"] + preset.group_runs["periodic_y"]], both
try:
    selected_runs(preset, "bumpy,nope")
    raise AssertionError("an unknown group was accepted")
except SystemExit as e:
    assert "no group nope" in str(e) and "bumpy" in str(e), e
# Longest first by the cost model: no run is predicted longer than the one before it.
order = longest_first(preset, preset.runs)
hours = {r[0]: r[4] for r in cost.predictions("smoke", cost.references_of(*cost.REFERENCES))}
assert sorted(order) == sorted(preset.runs)
assert all(hours[a] >= hours[b] for a, b in zip(order, order[1:])), [(r, hours[r]) for r in order]
print(f"GROUPS: {bumpy} of the bumpy group, {both} of two, an unknown group refused; longest first: {order}")
os.rmdir(work)
