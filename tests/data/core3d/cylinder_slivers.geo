// A cylinder (radius 0.5, height 1), meshed coarsely by Gmsh's default 3D Delaunay with its
// optimizer off, so that the slivers Delaunay leaves stay in the mesh (the input of a
// sliver-removal test with a curved boundary). Written as Msh 2.2:
//     gmsh -3 cylinder_slivers.geo -o cylinder_slivers.msh
SetFactory("OpenCASCADE");
Cylinder(1) = {0, 0, 0, 0, 0, 1, 0.5};
Mesh.CharacteristicLengthMax = 0.2;
Physical Surface("wall", 1) = {1};
Physical Surface("top", 2) = {2};
Physical Surface("bottom", 3) = {3};
Physical Volume("cylinder", 10) = {1};
Mesh.Algorithm3D = 1;      // Delaunay (the default)
Mesh.Optimize = 0;         // keep Delaunay's slivers
Mesh.MshFileVersion = 2.2;
