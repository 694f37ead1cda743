#pragma once
/// \file quality_json.hpp
/// JSON form of a mesh quality report and a mesh check, shared by `riemesh quality` and
/// `riemesh optimize`.

#include "riemesh/core/mesh_quality.hpp"
#include "riemesh/core/trimesh.hpp"

#include <nlohmann/json.hpp>

namespace riemesh::cli {

/// {min, max, mean, p05, p50, p95, histogram: {lo, hi, counts}}.
nlohmann::json distributionJson(const core::Distribution& d);

/// Counts of every problem kind, "valid", and the first bad triangles.
nlohmann::json checkJson(const core::MeshCheck& c);

/// One entry per problem kind (core::MeshCheck::problems()): {"count": n, <listedAs>: [first
/// indices]}, vertex pairs [a, b] for edges; kinds with count 0 hold only the count.
nlohmann::json problemsJson(const core::MeshCheck& c);

/// vertices, triangles, measuredTriangles, skippedTriangles, edges, interiorVertices, shareEdgesNearTarget, the distributions of
/// q, minAngleDeg, maxAngleDeg, radiusEdge, edgeLength, valence, and "check".
nlohmann::json qualityJson(const core::QualityReport& q, const core::MeshCheck& c);

}  // namespace riemesh::cli
