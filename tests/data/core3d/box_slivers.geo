// The unit box, meshed coarsely by Gmsh's default 3D Delaunay with its optimizer off, so that the
// slivers Delaunay leaves stay in the mesh (the input of the sliver-removal test). Written as Msh 4.1:
//     gmsh -3 box_slivers.geo -o box_slivers.msh
h = 0.2;
Point(1) = {0, 0, 0, h}; Point(2) = {1, 0, 0, h}; Point(3) = {1, 1, 0, h}; Point(4) = {0, 1, 0, h};
Point(5) = {0, 0, 1, h}; Point(6) = {1, 0, 1, h}; Point(7) = {1, 1, 1, h}; Point(8) = {0, 1, 1, h};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Line(5) = {5, 6}; Line(6) = {6, 7}; Line(7) = {7, 8}; Line(8) = {8, 5};
Line(9) = {1, 5}; Line(10) = {2, 6}; Line(11) = {3, 7}; Line(12) = {4, 8};
Curve Loop(1) = {1, 2, 3, 4};    Plane Surface(1) = {1};   // z = 0
Curve Loop(2) = {5, 6, 7, 8};    Plane Surface(2) = {2};   // z = 1
Curve Loop(3) = {1, 10, -5, -9}; Plane Surface(3) = {3};   // y = 0
Curve Loop(4) = {3, 12, -7, -11}; Plane Surface(4) = {4};  // y = 1
Curve Loop(5) = {4, 9, -8, -12}; Plane Surface(5) = {5};   // x = 0
Curve Loop(6) = {2, 11, -6, -10}; Plane Surface(6) = {6};  // x = 1
Surface Loop(1) = {1, 2, 3, 4, 5, 6};
Volume(1) = {1};
Physical Surface("x0", 1) = {5};
Physical Surface("x1", 2) = {6};
Physical Surface("walls", 3) = {1, 2, 3, 4};
Physical Volume("box", 10) = {1};
Mesh.Algorithm3D = 1;      // Delaunay (the default)
Mesh.Optimize = 0;         // keep Delaunay's slivers
Mesh.MshFileVersion = 4.1;
