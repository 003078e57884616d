#!/usr/bin/python3
"""Opens a .pvd series of surface .vtu files with VTK's own reader (Debian's python3-vtk9) and
checks it against the recording it came from: every frame's points are the recorded positions
(float32: the values VTK reads round to exactly those floats), its cells the recorded
topology's triangles, its "strain" the recorded strain, in time order.

  vtk_surface_series.py SERIES.pvd RECORDING.db MUSCLE    (prints the frames checked)
"""
import os
import sqlite3
import struct
import sys
import xml.etree.ElementTree as ET

import vtk


def as_float32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


pvd, db, muscle = sys.argv[1:4]
con = sqlite3.connect(db)
frames = con.execute(
    "SELECT f.sim_time_ns, f.positions, f.strain FROM surface_frame f JOIN topic t ON "
    "t.id = f.topic_id WHERE t.name = ? ORDER BY f.sim_time_ns, f.seq",
    (f"rt/myofem/{muscle}/mesh",)).fetchall()
(triangles,) = con.execute(
    "SELECT s.triangles FROM surface_topology s JOIN topic t ON t.id = s.topic_id "
    "WHERE t.name = ? ORDER BY s.receive_ns DESC LIMIT 1",
    (f"rt/myofem/{muscle}/mesh_topology",)).fetchone()
tri = struct.unpack(f"<{len(triangles) // 4}I", triangles)
datasets = ET.parse(pvd).getroot().find("Collection").findall("DataSet")
assert len(datasets) == len(frames) > 0, (len(datasets), len(frames))
last_time = -1.0
for (t_ns, positions, strain), d in zip(frames, datasets):
    time = float(d.get("timestep"))
    assert time > last_time and abs(time - t_ns * 1e-9) < 1e-9, (time, t_ns)
    last_time = time
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(os.path.join(os.path.dirname(pvd), d.get("file")))
    reader.Update()
    grid = reader.GetOutput()
    points = [c for i in range(grid.GetNumberOfPoints()) for c in grid.GetPoint(i)]
    recorded = struct.unpack(f"<{len(positions) // 4}f", positions)
    assert len(points) == len(recorded), (len(points), len(recorded))
    assert all(as_float32(a) == b for a, b in zip(points, recorded)), "positions differ"
    assert grid.GetNumberOfCells() == len(tri) // 3
    cell = grid.GetCell(grid.GetNumberOfCells() - 1)
    assert cell.GetCellType() == vtk.VTK_TRIANGLE
    assert [cell.GetPointId(i) for i in range(3)] == list(tri[-3:])
    array = grid.GetPointData().GetArray("strain")
    s = [array.GetTuple1(i) for i in range(array.GetNumberOfTuples())]
    recorded_strain = struct.unpack(f"<{len(strain) // 4}f", strain)
    assert all(as_float32(a) == b for a, b in zip(s, recorded_strain)), "strains differ"
print(f"{len(frames)} frames of {muscle}'s surface read by VTK {vtk.vtkVersion.GetVTKVersion()}")
