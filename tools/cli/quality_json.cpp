// JSON of quality reports and mesh checks (see quality_json.hpp).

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
    nlohmann::json j{{"valid", c.ok()}};
    for (const core::MeshProblem& p : c.problems()) j[p.key] = p.count;
    j["firstBadTriangles"] = c.firstBadTriangles;
    return j;
}

nlohmann::json problemsJson(const core::MeshCheck& c) {
    nlohmann::json j = nlohmann::json::object();
    for (const core::MeshProblem& p : c.problems()) {
        nlohmann::json& k = j[p.key];
        k["count"] = p.count;
        if (p.count == 0 || *p.listedAs == 0) continue;
        nlohmann::json listed = nlohmann::json::array();
        const bool pairs = std::string(p.listedAs) == "edges";
        for (std::size_t i = 0; i < p.listed.size(); i += pairs ? 2 : 1)
            listed.push_back(pairs ? nlohmann::json{p.listed[i], p.listed[i + 1]} : nlohmann::json(p.listed[i]));
        k[p.listedAs] = listed;
    }
    return j;
}

nlohmann::json qualityJson(const core::QualityReport& q, const core::MeshCheck& c) {
    return {{"valid", c.ok()},
            {"check", checkJson(c)},
            {"vertices", q.vertices},
            {"triangles", q.triangleCount},
            {"measuredTriangles", q.measuredTriangles},
            {"skippedTriangles", q.skippedTriangles},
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
