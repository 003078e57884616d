// A tetrahedral mesh of the left biceps brachii of the real arm (biceps_wrapped.stl, mm: the raw
// segmentation repaired by CGAL's alpha wrapping; see README.md). The wrap's facets are
// remeshed as one smooth patch, then filled with Delaunay tetrahedra and optimised, as the
// bundled biceps is (data/muscles/biceps/biceps.geo). Run by scripts/mesh-arm (target edge in
// mm: -setnumber size 8).
Merge "biceps_wrapped.stl";
DefineConstant[ size = 8 ];
ClassifySurfaces{180 * Pi / 180, 1, 1, 180 * Pi / 180};
CreateGeometry;
Surface Loop(1) = Surface{:};
Volume(1) = {1};
Physical Volume("muscle") = {1};
Mesh.MeshSizeMax = size;
Mesh.MeshSizeMin = size / 4;
Mesh.Algorithm = 6;    // Frontal-Delaunay 2D
Mesh.Algorithm3D = 1;  // Delaunay
Mesh.Optimize = 1;
