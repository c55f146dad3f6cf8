MeshVersionFormatted 2
Dimension 3
SolAtVertices
2147483647
1 3
0 0 0
End
