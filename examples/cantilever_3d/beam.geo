// A 1 m × 0.1 m × 0.1 m cantilever along x, meshed with structured tetrahedra: n × n cells
// across, `layers` (10 n unless given) along, six tetrahedra a cell. The meshes and how they are
// made: scripts/mesh_examples_3d.sh.
If (!Exists(n))
  n = 2;
EndIf
If (!Exists(layers))
  layers = 10 * n;
EndIf
L = 1.0;
h = 0.1;
Point(1) = {0, 0, 0};
Point(2) = {0, h, 0};
Point(3) = {0, h, h};
Point(4) = {0, 0, h};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Curve {1, 2, 3, 4} = n + 1;
Transfinite Surface {1};
out[] = Extrude {L, 0, 0} { Surface{1}; Layers{layers}; };
Physical Surface("clamp") = {1};
Physical Surface("tip") = {out[0]};
Physical Volume("beam") = {out[1]};
