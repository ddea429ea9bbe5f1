// The box [0,2]^3 with a spherical hole of radius 0.5 at its centre, as a surface: `gmsh -2
// sphere_hole.geo -o sphere_hole.msh` (and `-format stl` for sphere_hole.stl) gives the triangles
// that `evomesh mesh sphere_hole.msh` tetrahedralizes (tests/apps/cli_test.cpp); sphere_hole.stl is
// `gmsh -2 sphere_hole.geo -format stl -bin -o sphere_hole.stl`.
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 2, 2, 2};
Sphere(2) = {1, 1, 1, 0.5};
BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
Mesh.MeshSizeMin = 0.25; Mesh.MeshSizeMax = 0.25;
Physical Surface("box", 1) = {1:6};
Physical Surface("sphere", 2) = {7};
