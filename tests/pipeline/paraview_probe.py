"""Run by pvbatch (ParaView's Python; paraview_check.py starts it): opens an XDMF file with ParaView's
default reader (OpenDataFile: Xdmf3ReaderS for XDMF 3) and with the legacy XDMFReader, and writes, per
reader, its time steps and, at the last, every leaf block's points, cells and point arrays, as JSON.
Usage: pvbatch paraview_probe.py FILE.xdmf OUT.json"""
import json, sys
from paraview.simple import OpenDataFile, XDMFReader
from paraview import servermanager as sm
path, out = sys.argv[1], sys.argv[2]
result = {}
for name, make in (("default", lambda: OpenDataFile(path)), ("legacy", lambda: XDMFReader(FileNames=[path]))):
    r = make()
    times = list(r.TimestepValues)
    r.UpdatePipeline(times[-1])
    data = sm.Fetch(r)
    blocks = []
    it = data.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        o = it.GetCurrentDataObject()
        info = it.GetCurrentMetaData()
        blocks.append({"name": info.Get(data.NAME()) if info and info.Has(data.NAME()) else None,
                       "points": o.GetNumberOfPoints(), "cells": o.GetNumberOfCells(),
                       "arrays": sorted(o.GetPointData().GetArrayName(i) for i in range(o.GetPointData().GetNumberOfArrays()))})
        it.GoToNextItem()
    result[name] = {"reader": r.GetXMLName(), "times": times, "blocks": blocks}
json.dump(result, open(out, "w"), indent=1)
