#!/usr/bin/python3
"""`make campaign GROUPS=a,b` runs only those groups' runs, and refuses a group the preset does not have,
naming the ones it has; the campaign starts the longest runs first by the cost model. Run by CTest on
the smoke preset's manifest."""
import os
import sys
import tempfile
import types

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "pipeline"))
import campaign  # noqa: E402

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
work = tempfile.mkdtemp()  # no run simulated yet: each has its whole predicted time left
preset = campaign.Preset(types.SimpleNamespace(preset="smoke", build="build", work=work, data=os.path.join(root, "data")))
assert campaign.selected_runs(preset, None) == preset.runs
bumpy = campaign.selected_runs(preset, "bumpy")
assert bumpy == preset.group_runs["bumpy"] and bumpy, bumpy
both = campaign.selected_runs(preset, "periodic_y,bumpy")
assert both == [r for r in preset.runs if r in preset.group_runs["bumpy"] + preset.group_runs["periodic_y"]], both
try:
    campaign.selected_runs(preset, "bumpy,nope")
    raise AssertionError("an unknown group was accepted")
except SystemExit as e:
    assert "no group nope" in str(e) and "bumpy" in str(e), e
# Longest first by the cost model: no run is predicted longer than the one before it.
order = campaign.longest_first(preset, preset.runs)
hours = {r[0]: r[4] for r in campaign.campaign_estimate.predictions("smoke", campaign.campaign_estimate.references_of(
    campaign.campaign_estimate.REFERENCE))}
assert sorted(order) == sorted(preset.runs)
assert all(hours[a] >= hours[b] for a, b in zip(order, order[1:])), [(r, hours[r]) for r in order]
print(f"GROUPS: {bumpy} of the bumpy group, {both} of two, an unknown group refused; longest first: {order}")
os.rmdir(work)
