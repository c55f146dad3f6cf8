MeshVersionFormatted 2

Dimension 3

SolAtVertices
4
1 3
1 0 1 0 0 1
1 0 1 0 0 2
1 0 1 0 0 3
1 0 1 0 0 4

End
