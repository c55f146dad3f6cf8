MeshVersionFormatted 2

Dimension 3

SolAtVertices
4
1 1
nan
nan
nan
nan

End
