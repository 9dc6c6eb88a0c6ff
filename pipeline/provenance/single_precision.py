#!/usr/bin/python3
"""The committed copy of an averages.h5: its grids in single precision, deflated, checksummed.

    single_precision.py SOURCE TARGET

Every 2-D double-precision dataset of more than 1,000 values (the (y, z) grids of the moment sums) is
stored as float32 (7 significant digits: the maps and profiles drawn from it agree with the full file
to far better than their error bars); every other dataset and every attribute is copied as it is. The
file says so in its root attribute `committed_copy`. flatchute-analyze reads it like the original (HDF5
converts on reading). Written through a temporary file and a rename, without object timestamps, so
the same source gives the same bytes.
"""
import os
import sys

import h5py
import numpy as np

# Part of every committed averages.h5 (its bytes, which `committed.py adopt` compares): the path is
# the one the module had when the first copies were committed.
NOTE = ("grids in single precision (pipeline/single_precision.py); the analysis tables beside it were "
        "computed from the run's full-precision file")


def untimed_group(parent, name):
    """A group without the creation and modification times HDF5 stores by default."""
    plist = h5py.h5p.create(h5py.h5p.GROUP_CREATE)
    plist.set_obj_track_times(False)
    return h5py.Group(h5py.h5g.create(parent.id, name.encode(), gcpl=plist))


def write_single_precision(source, target):
    temporary = target + ".tmp"
    create = h5py.h5p.create(h5py.h5p.FILE_CREATE)
    create.set_obj_track_times(False)  # the root group's too
    access = h5py.h5p.create(h5py.h5p.FILE_ACCESS)
    access.set_libver_bounds(h5py.h5f.LIBVER_V110, h5py.h5f.LIBVER_V110)
    new_file = h5py.h5f.create(temporary.encode(), h5py.h5f.ACC_TRUNC, fcpl=create, fapl=access)
    with h5py.File(source, "r") as a, h5py.File(new_file) as b:
        for key, value in a.attrs.items():
            b.attrs[key] = value
        b.attrs["committed_copy"] = NOTE

        def copy(group_in, group_out):
            for name, item in group_in.items():
                if isinstance(item, h5py.Group):
                    sub = untimed_group(group_out, name)
                    for key, value in item.attrs.items():
                        sub.attrs[key] = value
                    copy(item, sub)
                    continue
                data = item[()]
                if data.dtype == np.float64 and data.ndim == 2 and data.size > 1000:
                    data = data.astype(np.float32)
                compressed = dict(chunks=item.chunks, compression="gzip", compression_opts=6, shuffle=True,
                                  fletcher32=True) if data.ndim > 0 else {}
                d = group_out.create_dataset(name, data=data, track_times=False, **compressed)
                for key, value in item.attrs.items():
                    d.attrs[key] = value
        copy(a, b)
    os.replace(temporary, target)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    write_single_precision(sys.argv[1], sys.argv[2])
