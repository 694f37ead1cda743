#pragma once
// Private helpers shared by the mesh readers and writers.

#include "riemesh/core/trimesh.hpp"

#include <string>

namespace riemesh::core::detail {

/// Throws InputError unless indices, attribute and marker counts are consistent (writers need this).
void requireWritable(const TriMesh& m, const std::string& what);
/// Throws InputError "source: invalid mesh: ..." unless checkMesh passes (unused vertices allowed).
void checkReadMesh(const TriMesh& m, const std::string& source);

}  // namespace riemesh::core::detail
