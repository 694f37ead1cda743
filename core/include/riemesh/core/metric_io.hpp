#pragma once
/// \file metric_io.hpp
/// Metric files on meshes, chosen by extension (docs/formats.md):
///
/// | metric file  | mesh it belongs to | tensor storage |
/// | ------------ | ------------------ | -------------- |
/// | `NAME.sol`   | `NAME.mesh` beside it, or the mesh given | MEDIT `SolAtVertices`, one solution of type 3 (m11 m12 m22, MMG's order) or type 1 (a size h: M = Id / h^2) |
/// | `NAME.msh`   | itself             | gmsh `$NodeData` with 3 components (m11 m12 m22), or 1 (a size h) |
/// | `NAME.node`  | itself (`.node` + `.ele`) | 3 vertex attributes m11 m12 m22, or 1 (a size h) |
///
/// Writers put the tensors (always 3 components) in the same places; `.sol` holds only the
/// values, its mesh is written separately. Every tensor is checked positive definite, the
/// message naming the file, the line (`.sol`) and the vertex.

#include "riemesh/core/mesh_metric.hpp"

#include <istream>
#include <ostream>
#include <string>
#include <vector>

namespace riemesh::core {

/// True for the extensions above (`.sol`, `.msh`, `.node`, `.ele`).
bool isMeshMetricPath(const std::string& path);

/// Reads a metric on a mesh. For `.sol` the mesh is `meshPath`, or when empty `NAME.mesh`; for
/// `.msh` / `.node` the file carries its mesh, and `meshPath`, when given, must have as many vertices.
MeshMetric readMeshMetric(const std::string& path, const std::string& meshPath = "");
/// Writes `metric` atomically: a `.sol` of its tensors, or its mesh with the tensors as the
/// vertex attributes (`.msh`, `.node`/`.ele`).
void writeMeshMetric(const std::string& path, const MeshMetric& metric);

/// MEDIT `.sol` values for a mesh of `vertexCount` vertices.
std::vector<Tensor2> parseSol(std::istream& in, const std::string& source, std::size_t vertexCount);
/// MEDIT `.sol`: one symmetric tensor (type 3) per vertex.
void writeSol(std::ostream& out, const std::vector<Tensor2>& tensors);

/// The mesh with its metric as 3 vertex attributes (m11 m12 m22), replacing any attributes.
TriMesh withMetricAttributes(const MeshMetric& metric);
/// The tensors stored as vertex attributes (3: m11 m12 m22; 1: a size h), checked SPD.
std::vector<Tensor2> metricFromAttributes(const TriMesh& mesh, const std::string& source);

}  // namespace riemesh::core
