MeshVersionFormatted 2
Dimension 2
SolAtVertices
3
1 3
1 0 1
2 0 2
1 5 1
End
