// Domain validation: references, repeated vertices, degenerate and repeated segments, vertex
// degrees, and crossing / overlapping / touching segments. Crossings use CGAL's box
// intersection (O(n log^2 n + k) for k overlapping boxes) and exact orientation predicates.

#include "riemesh/core/domain.hpp"
#include "riemesh/core/error.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace riemesh::core::detail {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P = K::Point_2;
using S = K::Segment_2;

std::string pointText(const Point2& p) {
    std::ostringstream s;
    s.precision(10);
    s << "(" << p.x() << ", " << p.y() << ")";
    return s.str();
}

long vnum(const PolyData& d, std::size_t i) { return long(i) + d.firstIndex; }

[[noreturn]] void failRecord(const PolyData& d, char kind, std::size_t i, const std::string& what) {
    throw InputError(polyWhere(d.lines, kind, i) + ": " + what);
}

void checkCountsAndFinite(const PolyData& d) {
    const std::size_t n = d.vertices.size();
    if (d.attributeCount < 0 || d.vertexAttributes.size() != n * std::size_t(d.attributeCount))
        failRecord(d, 'x', 0, "vertex attributes: expected " + std::to_string(d.attributeCount) + " per vertex");
    if (!d.vertexMarkers.empty() && d.vertexMarkers.size() != n)
        failRecord(d, 'x', 0, "vertex markers: expected one per vertex");
    for (std::size_t i = 0; i < n; ++i)
        if (!d.vertices[i].allFinite()) failRecord(d, 'v', i, "vertex " + std::to_string(vnum(d, i)) + " is not finite");
    for (std::size_t i = 0; i < d.holes.size(); ++i)
        if (!d.holes[i].allFinite()) failRecord(d, 'h', i, "hole " + std::to_string(i) + " is not finite");
    for (std::size_t i = 0; i < d.regions.size(); ++i)
        if (!d.regions[i].point.allFinite() || !std::isfinite(d.regions[i].attribute) ||
            std::isnan(d.regions[i].maxArea))
            failRecord(d, 'r', i, "region " + std::to_string(i) + " is not finite");
    if (d.segments.empty()) failRecord(d, 'x', 0, "the domain has no segments");
    for (std::size_t s = 0; s < d.segments.size(); ++s) {
        const DomainSegment& g = d.segments[s];
        for (int v : {g.a, g.b})
            if (v < 0 || std::size_t(v) >= n)
                failRecord(d, 's', s, "segment " + std::to_string(vnum(d, s)) + " uses vertex " +
                                          std::to_string(long(v) + d.firstIndex) + "; the domain has " +
                                          std::to_string(n) + " vertices");
        if (g.a == g.b)
            failRecord(d, 's', s, "segment " + std::to_string(vnum(d, s)) + " is degenerate: both ends are vertex " +
                                      std::to_string(vnum(d, std::size_t(g.a))));
    }
}

void checkRepeatedVertices(const PolyData& d) {
    std::vector<std::size_t> order(d.vertices.size());
    std::iota(order.begin(), order.end(), 0);
    auto less = [&](std::size_t i, std::size_t j) {
        const Point2 &p = d.vertices[i], &q = d.vertices[j];
        return p.x() != q.x() ? p.x() < q.x() : (p.y() != q.y() ? p.y() < q.y() : i < j);
    };
    std::sort(order.begin(), order.end(), less);
    for (std::size_t k = 1; k < order.size(); ++k) {
        const std::size_t i = order[k - 1], j = order[k];
        if (d.vertices[i] == d.vertices[j])
            failRecord(d, 'v', j, "vertex " + std::to_string(vnum(d, j)) + " repeats vertex " +
                                      std::to_string(vnum(d, i)) + " at " + pointText(d.vertices[j]));
    }
}

void checkRepeatedSegments(const PolyData& d) {
    std::vector<std::size_t> order(d.segments.size());
    std::iota(order.begin(), order.end(), 0);
    auto key = [&](std::size_t s) {
        const auto& g = d.segments[s];
        return std::pair(std::min(g.a, g.b), std::max(g.a, g.b));
    };
    std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
        return key(i) != key(j) ? key(i) < key(j) : i < j;
    });
    for (std::size_t k = 1; k < order.size(); ++k)
        if (key(order[k - 1]) == key(order[k]))
            failRecord(d, 's', order[k], "segment " + std::to_string(vnum(d, order[k])) + " repeats segment " +
                                             std::to_string(vnum(d, order[k - 1])));
}

void checkDegrees(const PolyData& d) {
    std::vector<int> degree(d.vertices.size(), 0);
    for (const auto& g : d.segments) {
        ++degree[std::size_t(g.a)];
        ++degree[std::size_t(g.b)];
    }
    for (std::size_t v = 0; v < degree.size(); ++v) {
        if (degree[v] == 0)
            failRecord(d, 'v', v, "vertex " + std::to_string(vnum(d, v)) + " is dangling: no segment uses it");
        if (degree[v] != 2)
            failRecord(d, 'v', v, "unclosed boundary: vertex " + std::to_string(vnum(d, v)) + " is used by " +
                                      std::to_string(degree[v]) + " segments; a closed boundary needs exactly 2");
    }
}

P toP(const Point2& p) { return P(p.x(), p.y()); }

/// For two segments that share exactly one endpoint: do they overlap along a line?
bool sharedEndOverlap(const P& shared, const P& a, const P& b) {
    if (CGAL::orientation(shared, a, b) != CGAL::COLLINEAR) return false;
    // Collinear: they overlap unless they point in opposite directions from `shared`.
    return CGAL::collinear_are_ordered_along_line(shared, a, b) ||
           CGAL::collinear_are_ordered_along_line(shared, b, a);
}

}  // namespace

std::string polyWhere(const PolySourceLines& l, char kind, std::size_t i) {
    const std::vector<long>* lines = kind == 'v' ? &l.vertices : kind == 's' ? &l.segments
                                   : kind == 'h' ? &l.holes    : kind == 'r' ? &l.regions : nullptr;
    const std::string& src = (kind == 'v' && !l.vertexSource.empty()) ? l.vertexSource : l.source;
    if (lines && i < lines->size()) return src + ":" + std::to_string((*lines)[i]);
    return src;
}

void validatePolyTopology(const PolyData& d) {
    checkCountsAndFinite(d);
    checkRepeatedVertices(d);
    checkRepeatedSegments(d);
    checkDegrees(d);
}

void validatePolyCrossings(const PolyData& d) {
    using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t>;
    std::vector<Box> boxes;
    boxes.reserve(d.segments.size());
    for (std::size_t s = 0; s < d.segments.size(); ++s) {
        const Point2 &a = d.vertices[std::size_t(d.segments[s].a)], &b = d.vertices[std::size_t(d.segments[s].b)];
        double lo[2] = {std::min(a.x(), b.x()), std::min(a.y(), b.y())};
        double hi[2] = {std::max(a.x(), b.x()), std::max(a.y(), b.y())};
        boxes.emplace_back(lo, hi, s);
    }
    // Report the pair with the smallest (later index, earlier index) for a stable message.
    std::size_t bestI = SIZE_MAX, bestJ = SIZE_MAX;
    const char* bestWhat = "";
    auto report = [&](const Box& x, const Box& y) {
        std::size_t i = x.info(), j = y.info();
        if (i < j) std::swap(i, j);  // i is the later segment
        if (i > bestI || (i == bestI && j >= bestJ)) return;
        const DomainSegment &gi = d.segments[i], &gj = d.segments[j];
        const P ia = toP(d.vertices[std::size_t(gi.a)]), ib = toP(d.vertices[std::size_t(gi.b)]);
        const P ja = toP(d.vertices[std::size_t(gj.a)]), jb = toP(d.vertices[std::size_t(gj.b)]);
        const char* what = nullptr;
        const int shared = int(gi.a == gj.a) + int(gi.a == gj.b) + int(gi.b == gj.a) + int(gi.b == gj.b);
        if (shared == 1) {
            const P s = (gi.a == gj.a || gi.a == gj.b) ? ia : ib;
            const P oi = (s == ia) ? ib : ia;
            const P oj = (gj.a == gi.a || gj.a == gi.b) ? jb : ja;
            if (sharedEndOverlap(s, oi, oj)) what = "overlaps";
        } else if (CGAL::do_intersect(S(ia, ib), S(ja, jb))) {
            const bool collinear = CGAL::orientation(ia, ib, ja) == CGAL::COLLINEAR &&
                                   CGAL::orientation(ia, ib, jb) == CGAL::COLLINEAR;
            what = collinear ? "overlaps" : "crosses or touches";
        }
        if (what) {
            bestI = i;
            bestJ = j;
            bestWhat = what;
        }
    };
    CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), report);
    if (bestI != SIZE_MAX)
        failRecord(d, 's', bestI, "segment " + std::to_string(vnum(d, bestI)) + " " + bestWhat + " segment " +
                                      std::to_string(vnum(d, bestJ)) + " (" + polyWhere(d.lines, 's', bestJ) + ")");
}

}  // namespace riemesh::core::detail
