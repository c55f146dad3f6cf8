MeshVersionFormatted 2

Dimension 3

SolAtVertices
4
3 1 2 3
0 1 2 3 2 0 2 0 0 2
1 1 2 3 2 0 2 0 0 2
2 1 2 3 2 0 2 0 0 2
3 1 2 3 2 0 2 0 0 2

End
