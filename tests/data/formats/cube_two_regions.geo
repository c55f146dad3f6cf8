// Two boxes sharing the face x = 1, meshed coarsely: regions 1 and 2 (named "left" and
// "right"), boundary groups 10 (x = 0, "inlet"), 20 (x = 2, "outlet") and 30 (the rest).
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Box(2) = {1, 0, 0, 1, 1, 1};
Coherence;
Mesh.MeshSizeMin = 0.5;
Mesh.MeshSizeMax = 0.5;
Physical Volume("left", 1) = {1};
Physical Volume("right", 2) = {2};
inlet() = Surface In BoundingBox{-0.1, -0.1, -0.1, 0.1, 1.1, 1.1};
outlet() = Surface In BoundingBox{1.9, -0.1, -0.1, 2.1, 1.1, 1.1};
all() = Abs(Boundary{ Volume{1, 2}; });
Physical Surface("inlet", 10) = inlet();
Physical Surface("outlet", 20) = outlet();
Physical Surface("walls", 30) = all();
Physical Surface("walls", 30) -= {inlet(), outlet()};
