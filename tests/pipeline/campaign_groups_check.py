#!/usr/bin/python3
"""`make campaign GROUPS=a,b` runs only those groups' runs, in preset order, and refuses a group the
preset does not have, naming the ones it has. Run by CTest on the smoke preset's manifest."""
import os
import sys
import types

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "pipeline"))
import campaign  # noqa: E402

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
preset = campaign.Preset(types.SimpleNamespace(preset="smoke", build="build", work=None, data=os.path.join(root, "data")))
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
print(f"GROUPS: {bumpy} of the bumpy group, {both} of two, an unknown group refused")
