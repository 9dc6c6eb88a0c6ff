#!/usr/bin/python3
"""No committed file over LARGEST_COMMITTED_FILE (pipeline/campaign). A run's table over it is
committed gzipped (copy_files): the same bytes on a second commit, the plain copy of an earlier commit
removed, and read back by paper_figures/common.py read_table as the table itself; a small table is
copied as it is. Averages whose single-precision copy is over it are left out with a note saying why
(commit_grids, which names the copy as its source: averages.h5 or window.h5); small ones are committed, and an earlier note removed. Run by CTest."""
import filecmp
import os
import tempfile

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
import h5py  # noqa: E402
import numpy as np  # noqa: E402
from pipeline.campaign.commit import LARGEST_COMMITTED_FILE, commit_grids, copy_files  # noqa: E402
from paper_figures.common import read_table  # noqa: E402

with tempfile.TemporaryDirectory() as scratch:
    run, first, second = (os.path.join(scratch, d) for d in ("run", "commit1", "commit2"))
    os.makedirs(run)
    with open(os.path.join(run, "map_yz.csv"), "w") as f:
        f.write("# units: y, z in D; vx in sqrt(gD)\ny,z,vx\n")
        k = 0
        while f.tell() <= LARGEST_COMMITTED_FILE:
            f.write(f"{k % 97 * 0.5},{k // 97 * 0.25},{(k * 7919) % 1000 / 1e3}\n")
            k += 1
    with open(os.path.join(run, "profile.csv"), "w") as f:
        f.write("# units: z in D\nz,phi\n0.5,0.6\n1.5,0.58\n")
    os.makedirs(first)
    open(os.path.join(first, "map_yz.csv"), "w").write("y,z,vx\n0,0,0\n")  # the plain copy of an older commit

    copy_files(run, first, ["map_yz.csv", "profile.csv", "absent.csv"])
    assert sorted(os.listdir(first)) == ["map_yz.csv.gz", "profile.csv"], os.listdir(first)
    assert os.path.getsize(os.path.join(first, "map_yz.csv.gz")) < LARGEST_COMMITTED_FILE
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

    # Averages: grids of noise (as a run's mantissas are), 1.2 million values (4.8 MB in single precision),
    # and 2,000 (small).
    for name, values in (("large", 1200 * 1000), ("small", 2000)):
        os.makedirs(os.path.join(scratch, name))
        with h5py.File(os.path.join(scratch, name, "averages.h5"), "w") as f:
            f.attrs["format"] = "flatchute-averages"
            f["blocks/000/all/volume"] = np.random.default_rng(1).random((values // 1000, 1000))
    commit_grids(os.path.join(scratch, "large", "averages.h5"), first)
    assert not os.path.exists(os.path.join(first, "averages.h5"))
    note = open(os.path.join(first, "averages.txt")).read()
    assert "not committed" in note and str(LARGEST_COMMITTED_FILE) in note, note
    commit_grids(os.path.join(scratch, "small", "averages.h5"), first)
    assert not os.path.exists(os.path.join(first, "averages.txt")), "the note outlived the averages it was about"
    with h5py.File(os.path.join(first, "averages.h5")) as f:
        assert f["blocks/000/all/volume"].dtype == np.float32 and f.attrs["format"] == "flatchute-averages"
print(f"a {k}-row table over {LARGEST_COMMITTED_FILE} bytes committed gzipped, the same bytes twice, read back as it was; averages over it left out with a note")
