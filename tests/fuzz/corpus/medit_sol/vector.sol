MeshVersionFormatted 2

Dimension 3

SolAtVertices
4
1 2
0 0 0.5
1 -1 0.5
2 -2 0.5
3 -3 0.5

End
