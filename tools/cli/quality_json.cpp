#include "quality_json.hpp"

namespace riemesh::cli {

nlohmann::json distributionJson(const core::Distribution& d) {
    return {{"min", d.min},
            {"max", d.max},
            {"mean", d.mean},
            {"p05", d.p05},
            {"p50", d.p50},
            {"p95", d.p95},
            {"histogram", {{"lo", d.histLo}, {"hi", d.histHi}, {"counts", d.histogram}}}};
}

nlohmann::json checkJson(const core::MeshCheck& c) {
    return {{"valid", c.ok()},
            {"outOfRange", c.outOfRange},
            {"repeatedVertex", c.repeatedVertex},
            {"inverted", c.inverted},
            {"degenerate", c.degenerate},
            {"nonManifoldEdges", c.nonManifoldEdges},
            {"unreferenced", c.unreferenced},
            {"badAttributes", c.badAttributes},
            {"badEdges", c.badEdges},
            {"firstBadTriangles", c.firstBadTriangles}};
}

nlohmann::json qualityJson(const core::QualityReport& q, const core::MeshCheck& c) {
    return {{"valid", c.ok()},
            {"check", checkJson(c)},
            {"vertices", q.vertices},
            {"triangles", q.triangleCount},
            {"edges", q.edges},
            {"interiorVertices", q.interiorVertices},
            {"shareEdgesNearTarget", q.shareEdgesNearTarget},
            {"q", distributionJson(q.q)},
            {"minAngleDeg", distributionJson(q.minAngleDeg)},
            {"maxAngleDeg", distributionJson(q.maxAngleDeg)},
            {"radiusEdge", distributionJson(q.radiusEdge)},
            {"edgeLength", distributionJson(q.edgeLength)},
            {"valence", distributionJson(q.valence)}};
}

}  // namespace riemesh::cli
