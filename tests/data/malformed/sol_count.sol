MeshVersionFormatted 2
Dimension 2
SolAtVertices
4
1 3
