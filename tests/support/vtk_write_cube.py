#!/usr/bin/python3
"""Writes a unit cube (m) split into 6 positively oriented tetrahedra around its diagonal, with
an Int32 cell array "region" (1, 1, 1, 2, 2, 2), as VTK's own XML writer writes it (Debian's
python3-vtk9): the .vtu files that ParaView and VTK pipelines save.

  vtk_write_cube.py OUT.vtu ascii|binary
"""
import sys

import vtk

out, mode = sys.argv[1], sys.argv[2]
points = vtk.vtkPoints()
for z in (0, 1):
    for y in (0, 1):
        for x in (0, 1):
            points.InsertNextPoint(x, y, z)
grid = vtk.vtkUnstructuredGrid()
grid.SetPoints(points)
# Corner index x + 2y + 4z; the six tets of the cube around its diagonal 0-7.
for a, b in ((1, 3), (3, 2), (2, 6), (6, 4), (4, 5), (5, 1)):
    tet = vtk.vtkTetra()
    for i, p in enumerate((0, a, b, 7)):
        tet.GetPointIds().SetId(i, p)
    grid.InsertNextCell(tet.GetCellType(), tet.GetPointIds())
region = vtk.vtkIntArray()
region.SetName("region")
for r in (1, 1, 1, 2, 2, 2):
    region.InsertNextValue(r)
grid.GetCellData().AddArray(region)
writer = vtk.vtkXMLUnstructuredGridWriter()
writer.SetFileName(out)
writer.SetInputData(grid)
if mode == "ascii":
    writer.SetDataModeToAscii()
writer.Write()
