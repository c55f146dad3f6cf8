MeshVersionFormatted 2
Dimension 3
SolAtVertices
1
2147483647 1
0
End
