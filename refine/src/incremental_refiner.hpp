#pragma once
/// \file incremental_refiner.hpp
/// The state of one incremental refinement run (refineIncrementally()), private to the refine
/// module: incremental_refinement.cpp holds the input, the queues, the segment splits and the
/// Steiner points; incremental_field.cpp the varying-metric parts (the metric cavity, Lawson's
/// insertion and the metric flips).

#include "riemesh/refine/incremental_refinement.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/core/internal/predicates.hpp"

#include "cdt_faces.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <queue>
#include <string>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace riemesh::refine::incremental {

using core::InputError;
using core::Point2;
using core::Tensor2;
using core::internal::undirectedEdgeKey;

using cdt2::CDT;
using FH = CDT::Face_handle;
using VH = CDT::Vertex_handle;
using KP = cdt2::K::Point_2;

inline Point2 toPoint(const KP& p) { return {p.x(), p.y()}; }

/// The upper Cholesky factor R of an SPD tensor T (R^T R = T, det R > 0): Euclidean lengths
/// after the map by R are T-lengths, and orientations are kept. Default: the identity.
struct Cholesky {
    double r11 = 1, r12 = 0, r22 = 1;
    Cholesky() = default;
    explicit Cholesky(const Tensor2& t) : r11(std::sqrt(t.m11)), r12(t.m12 / r11), r22(std::sqrt(t.m22 - r12 * r12)) {}
    Point2 apply(const Point2& p) const { return {r11 * p.x() + r12 * p.y(), r22 * p.y()}; }
    Point2 invert(const Point2& q) const {
        const double y = q.y() / r22;
        return {(q.x() - r12 * y) / r11, y};
    }
    double det() const { return r11 * r22; }
};

/// Circumcentre, circumradius, radius-edge ratio and size figures of a triangle (Euclidean in
/// the coordinates of `local`; centre and area are given back in mapped coordinates).
struct Figures {
    Point2 centre{0, 0};
    double radius = 0, ratio = 0, longest = 0, area = 0;  ///< area: mapped, units^2
    int shortest = 0;                                     ///< the shortest edge joins corners k and k + 1
    int longestEdge = 0;                                  ///< the longest edge joins corners k and k + 1
    Cholesky local;                                       ///< the triangle's metric in mapped coordinates
    Tensor2 tensor;                                       ///< ... as a tensor (identity without a field)
    bool valid = false;
};

inline Figures figuresOf(const Point2& a, const Point2& b, const Point2& c) {
    Figures f;
    const Point2 u = b - a, v = c - a;
    const double det = u.x() * v.y() - u.y() * v.x();
    if (!(det > 0)) return f;
    const double ru = 0.5 * u.squaredNorm(), rv = 0.5 * v.squaredNorm();
    const Point2 x((ru * v.y() - rv * u.y()) / det, (u.x() * rv - v.x() * ru) / det);
    f.centre = a + x;
    f.radius = x.norm();
    const double l[3] = {u.norm(), (c - b).norm(), v.norm()};  // edges ab, bc, ca
    const int k = l[0] <= l[1] ? (l[0] <= l[2] ? 0 : 2) : (l[1] <= l[2] ? 1 : 2);
    f.shortest = k;
    f.longestEdge = l[0] >= l[1] ? (l[0] >= l[2] ? 0 : 2) : (l[1] >= l[2] ? 1 : 2);
    f.ratio = f.radius / l[k];
    f.longest = std::max({l[0], l[1], l[2]});
    f.area = 0.5 * det;
    f.valid = std::isfinite(f.ratio);
    return f;
}

/// A queued bad triangle, identified by its vertices (faces are recycled by the triangulation).
struct BadEntry {
    double key = 0;
    VH a, b, c;
    int tries = 0;  ///< times its Steiner point was rejected and the triangle survived the splits
    bool operator<(const BadEntry& o) const { return key < o.key; }
};

/// A queued subsegment split; `forced`: split without testing encroachment again (a rejected
/// Steiner point encroached it).
struct SplitEntry {
    VH a, b;
    bool forced = false;
};

class Refiner {
public:
    Refiner(const core::Domain& d, const IncrementalRefinementOptions& o);
    IncrementalRefinementResult run();

private:
    const core::Domain& dom_;
    const IncrementalRefinementOptions& opt_;
    Tensor2 map_, unmap_;  ///< A = M0^{1/2} (with a field: Mbar^{1/2}) and its inverse
    const core::MetricField* field_ = nullptr;
    double tiny_ = 0;              ///< with a field: triangles with a mapped edge below this are left alone
    std::vector<Tensor2> tensor_;  ///< with a field: per point, its tensor in mapped coordinates
    double detMap_ = 1;
    double offConstant_ = 0;
    CDT cdt_;
    std::vector<MeshPoint> points_;
    std::vector<Point2> mapped_;                    ///< mapped input vertices
    std::vector<std::array<char, 2>> shellEnd_;     ///< per segment: end a / b on concentric shells
    std::unordered_set<std::uint64_t> smallPairs_;  ///< segment pairs bounding a small angle
    std::vector<char> apex_;                        ///< per input vertex: apex of a small angle
    std::priority_queue<BadEntry> bad_;
    std::vector<SplitEntry> splits_;
    IncrementalRefinementStats stats_;

    void buildAngles();
    void triangulateInput();
    int addPoint(const MeshPoint& p);
    Tensor2 mappedTensor(const Point2& p) const;
    Figures measure(VH a, VH b, VH c) const;
    Figures measure(FH f) const { return measure(f->vertex(0), f->vertex(1), f->vertex(2)); }
    Tensor2 tensorOf(VH v) const { return tensor_[std::size_t(v->info())]; }
    bool inDiametral(VH a, VH b, const Point2& p) const;
    double metricMiddle(VH a, VH b, double ta, double tb) const;
    Point2 steinerPoint(FH f, const Figures& g);
    bool wantsFlip(FH f, int i) const;
    void metricFlips();
    double sizeKey(FH f, const Figures& g) const;
    double key(FH f, const Figures& g, bool* exempt) const;
    bool touchesApex(FH f) const;
    bool protectedSub(VH a, VH b) const;
    void enqueueAround(VH v);
    bool encroachedNow(FH f, int i) const;
    std::pair<int, double> place(VH v, int segment) const;
    int segmentOf(VH a, VH b) const;
    bool splitSubsegment(const SplitEntry& e);
    void refineTriangle(const BadEntry& e, FH f);
    void refineTriangleInField(const BadEntry& e, FH f, const Figures& g);
    void reject(const BadEntry& e, const std::vector<SplitEntry>& forced);
    void requeue(const BadEntry& e);
    std::vector<FH> metricCavity(const Point2& s, FH start, const Tensor2& m) const;
    bool splitsEdge(FH f, int i, const KP& s) const;
    void legalize(VH v);
    FH walk(FH f, const KP& to, CDT::Edge& crossed);
    void labelAroundSplit(VH v, VH v1, VH v2, int left, int right);
    IncrementalRefinementResult result(RefinementStop stop);
};

}  // namespace riemesh::refine::incremental
