#pragma once
/// \file grid_mesh.hpp
/// A regular triangulation of an image's pixel-centre rectangle: the baseline mesh
/// ("uniform grid") and a mesh with known structure for tests.

#include "riemesh/core/trimesh.hpp"

namespace riemesh::imaging {

/// cols x rows vertices evenly spaced over [0, width-1] x [0, height-1] (pixel centres), each
/// cell split into two counter-clockwise triangles along alternating diagonals. Throws
/// core::InputError unless cols, rows >= 2 and width, height >= 2.
core::TriMesh rectangleGridMesh(int width, int height, int cols, int rows);

/// The grid with about `vertices` vertices whose cells are closest to square.
core::TriMesh rectangleGridMeshWithBudget(int width, int height, int vertices);

}  // namespace riemesh::imaging
