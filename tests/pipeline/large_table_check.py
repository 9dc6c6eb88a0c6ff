#!/usr/bin/python3
"""A run's table over LARGEST_PLAIN_TABLE is committed gzipped (pipeline/campaign.py copy_files): the
same bytes on a second commit, the plain copy of an earlier commit removed, and read back by
paper_figures/common.py read_table as the table itself; a small table is copied as it is. Run by CTest."""
import filecmp
import os
import sys
import tempfile

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
sys.path.insert(0, os.path.join(root, "pipeline"))
sys.path.insert(0, os.path.join(root, "paper_figures"))
from campaign import LARGEST_PLAIN_TABLE, copy_files  # noqa: E402
from common import read_table  # noqa: E402

with tempfile.TemporaryDirectory() as scratch:
    run, first, second = (os.path.join(scratch, d) for d in ("run", "commit1", "commit2"))
    os.makedirs(run)
    with open(os.path.join(run, "map_yz.csv"), "w") as f:
        f.write("# units: y, z in D; vx in sqrt(gD)\ny,z,vx\n")
        k = 0
        while f.tell() <= LARGEST_PLAIN_TABLE:
            f.write(f"{k % 97 * 0.5},{k // 97 * 0.25},{(k * 7919) % 1000 / 1e3}\n")
            k += 1
    with open(os.path.join(run, "profile.csv"), "w") as f:
        f.write("# units: z in D\nz,phi\n0.5,0.6\n1.5,0.58\n")
    os.makedirs(first)
    open(os.path.join(first, "map_yz.csv"), "w").write("y,z,vx\n0,0,0\n")  # the plain copy of an older commit

    copy_files(run, first, ["map_yz.csv", "profile.csv", "absent.csv"])
    assert sorted(os.listdir(first)) == ["map_yz.csv.gz", "profile.csv"], os.listdir(first)
    assert os.path.getsize(os.path.join(first, "map_yz.csv.gz")) < LARGEST_PLAIN_TABLE
    assert filecmp.cmp(os.path.join(run, "profile.csv"), os.path.join(first, "profile.csv"), shallow=False)

    copy_files(run, second, ["map_yz.csv", "profile.csv"])
    assert filecmp.cmp(os.path.join(first, "map_yz.csv.gz"), os.path.join(second, "map_yz.csv.gz"), shallow=False), \
        "two commits of the same table differ"
    with open(os.path.join(first, "map_yz.csv.gz"), "rb") as f:
        assert f.read(8)[4:8] == bytes(4), "the gzip header holds a timestamp (MTIME, RFC 1952)"

    original, committed = read_table(os.path.join(run, "map_yz.csv")), read_table(os.path.join(first, "map_yz.csv"))
    assert committed.keys() == original.keys() and len(committed["vx"]) == k
    assert all((committed[c] == original[c]).all() for c in original)
    assert (read_table(os.path.join(first, "profile.csv"))["phi"] == [0.6, 0.58]).all()
print(f"a {k}-row table over {LARGEST_PLAIN_TABLE} bytes committed gzipped, the same bytes twice, read back as it was")
