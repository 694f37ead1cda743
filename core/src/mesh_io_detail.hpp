#pragma once
// Private helpers shared by the mesh readers and writers.

#include "riemesh/core/mesh_io.hpp"
#include "riemesh/core/trimesh.hpp"

#include <string>

namespace riemesh::core::detail {

/// Throws InputError unless indices, attribute and marker counts are consistent (writers need this).
void requireWritable(const TriMesh& m, const std::string& what);
/// With options.validate, throws InputError "source: invalid mesh: ..." (one line) unless
/// checkMesh passes (unused vertices allowed).
void checkReadMesh(const TriMesh& m, const std::string& source, const MeshReadOptions& options);

}  // namespace riemesh::core::detail
