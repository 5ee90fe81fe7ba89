// A 1 m × 0.1 m × 0.1 m cantilever along x, meshed with structured tetrahedra: n cells across,
// 10 n along. gmsh -3 -format msh22 -setnumber n 2 beam3d.geo -o beam_n2.msh
If (!Exists(n))
  n = 2;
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
out[] = Extrude {L, 0, 0} { Surface{1}; Layers{10 * n}; };
Physical Surface("clamp") = {1};
Physical Surface("tip") = {out[0]};
Physical Volume("beam") = {out[1]};
