// A tetrahedral mesh of the left biceps brachii surface (biceps_full.stl, mm; see README.md).
// The STL's facets are remeshed first (one smooth patch: feature angles of 60 degrees or less
// fail on this surface), then filled with Delaunay tetrahedra and optimised.
// Run by scripts/mesh-biceps (target edge in mm: -setnumber size 8).
Merge "biceps_full.stl";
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

