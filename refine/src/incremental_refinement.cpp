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

namespace riemesh::refine {

using core::InputError;
using core::Point2;
using core::Tensor2;
using core::internal::undirectedEdgeKey;

namespace {

using cdt2::CDT;
using FH = CDT::Face_handle;
using VH = CDT::Vertex_handle;
using KP = cdt2::K::Point_2;

Point2 toPoint(const KP& p) { return {p.x(), p.y()}; }

/// Circumcentre, circumradius, radius-edge ratio and size figures of a triangle (Euclidean,
/// in mapped coordinates).
struct Figures {
    Point2 centre{0, 0};
    double radius = 0, ratio = 0, longest = 0, area = 0;  ///< area: mapped, units^2
    int shortest = 0;                                     ///< the shortest edge joins corners k and k + 1
    bool valid = false;
};

Figures figuresOf(const Point2& a, const Point2& b, const Point2& c) {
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
    Tensor2 map_, unmap_;  ///< A = M0^{1/2} and its inverse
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
    FH walk(FH f, const KP& to, CDT::Edge& crossed) const;
    void labelAroundSplit(VH v, VH v1, VH v2, int left, int right);
    IncrementalRefinementResult result(RefinementStop stop);
};

Refiner::Refiner(const core::Domain& d, const IncrementalRefinementOptions& o) : dom_(d), opt_(o) {
    if (!(o.maxRadiusEdge >= radiusEdgeForMinAngle(kMaxMinAngleDeg) - 1e-12))
        throw InputError("refinement: a radius-edge bound of " + std::to_string(o.maxRadiusEdge) +
                         " (min angle above " + std::to_string(int(kMaxMinAngleDeg)) + " degrees) cannot terminate");
    if (!(o.maxCircumradius > 0)) throw InputError("refinement: the size bound must be positive");
    if (!(o.maxEdgeLength > 0)) throw InputError("refinement: the edge length bound must be positive");
    if (o.maxPoints < 3) throw InputError("refinement: the point budget must be at least 3");
    if (!o.metric.isSPD()) throw InputError("refinement: the metric tensor is not SPD");
    map_ = o.metric.sqrt();
    unmap_ = map_.inverse();
    detMap_ = map_.det();
    // Ungor's off-centre: on the bisector of the shortest edge e at 0.475 cot(theta / 2) |e| from
    // its middle (Triangle's constant: the triangle on e then has its apex angle a little above theta).
    const double theta = std::asin(std::min(1.0, 0.5 / o.maxRadiusEdge));
    offConstant_ = o.offCentres ? 0.475 / std::tan(0.5 * theta) : 0.0;
    for (const Point2& p : d.vertices()) mapped_.push_back(map_.apply(p));
    buildAngles();
}

/// Small angles and shell ends, measured in M0 (in mapped coordinates).
void Refiner::buildAngles() {
    const auto& segs = dom_.segments();
    shellEnd_.assign(segs.size(), {0, 0});
    apex_.assign(dom_.vertices().size(), 0);
    for (const core::DomainAngle& a : dom_.angles()) {
        const int v = a.vertex;
        auto away = [&](int s) {
            return mapped_[std::size_t(segs[std::size_t(s)].a == v ? segs[std::size_t(s)].b : segs[std::size_t(s)].a)] -
                   mapped_[std::size_t(v)];
        };
        const Point2 f = away(a.from), t = away(a.to);
        double deg = std::atan2(f.x() * t.y() - f.y() * t.x(), f.dot(t)) * 180.0 / std::numbers::pi;
        if (deg <= 0) deg += 360;
        if (deg < opt_.shellAngleDeg)
            for (int s : {a.from, a.to}) shellEnd_[std::size_t(s)][segs[std::size_t(s)].a == v ? 0 : 1] = 1;
        if (deg < opt_.smallAngleDeg) {
            smallPairs_.insert(undirectedEdgeKey(a.from, a.to));
            apex_[std::size_t(v)] = 1;
        }
    }
}

int Refiner::addPoint(const MeshPoint& p) {
    points_.push_back(p);
    return int(points_.size()) - 1;
}

void Refiner::triangulateInput() {
    const auto& verts = dom_.vertices();
    std::vector<std::pair<KP, int>> input;
    input.reserve(verts.size());
    for (std::size_t v = 0; v < verts.size(); ++v) {
        addPoint(MeshPoint{verts[v], PointKind::Corner, int(v), 0});
        input.push_back({KP(mapped_[v].x(), mapped_[v].y()), int(v)});
    }
    cdt_.insert(input.begin(), input.end());
    std::vector<VH> handle(verts.size());
    for (auto v = cdt_.finite_vertices_begin(); v != cdt_.finite_vertices_end(); ++v)
        handle[std::size_t(v->info())] = v;
    std::vector<SubCurve> subs;
    for (std::size_t s = 0; s < dom_.segments().size(); ++s) {
        const auto& sg = dom_.segments()[s];
        cdt_.insert_constraint(handle[std::size_t(sg.a)], handle[std::size_t(sg.b)]);
        subs.push_back(SubCurve{int(s), sg.a, sg.b, 0, 1});
    }
    cdt2::markFaces(cdt_, dom_, subs, handle);
    for (auto e = cdt_.finite_edges_begin(); e != cdt_.finite_edges_end(); ++e)
        if (cdt_.is_constrained(*e))
            splits_.push_back({e->first->vertex(CDT::ccw(e->second)), e->first->vertex(CDT::cw(e->second)), false});
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f) {
        if (f->info() < 0) continue;
        const Figures g =
            figuresOf(toPoint(f->vertex(0)->point()), toPoint(f->vertex(1)->point()), toPoint(f->vertex(2)->point()));
        const double k = key(f, g, nullptr);
        if (k > 1) bad_.push({k, f->vertex(0), f->vertex(1), f->vertex(2)});
    }
}

/// max(R / U*, longest / L*, area / A*): above 1 the triangle breaks a size bound.
double Refiner::sizeKey(FH f, const Figures& g) const {
    const std::size_t face = std::size_t(f->info());
    double u = opt_.maxCircumradius;
    if (face < opt_.faceMaxCircumradius.size() && opt_.faceMaxCircumradius[face] > 0)
        u = std::min(u, opt_.faceMaxCircumradius[face]);
    double size = std::max(g.radius / u, g.longest / opt_.maxEdgeLength);
    if (face < opt_.faceMaxArea.size() && opt_.faceMaxArea[face] > 0)
        size = std::max(size, g.area / detMap_ / opt_.faceMaxArea[face]);
    return size;
}

/// max(rho / rho*, size key) when the triangle must be split, else 0: a triangle with a corner
/// at a small-angle apex is split for size only (`exempt` then tells when its angle is bad).
double Refiner::key(FH f, const Figures& g, bool* exemptOut) const {
    if (!g.valid) return 0;
    const double size = sizeKey(f, g), angle = g.ratio / opt_.maxRadiusEdge;
    if (size > 1) return std::max(size, angle);
    if (angle <= 1) return 0;
    if (touchesApex(f)) {
        if (exemptOut) *exemptOut = true;
        return 0;
    }
    return angle;
}

bool Refiner::touchesApex(FH f) const {
    if (smallPairs_.empty()) return false;
    for (int k = 0; k < 3; ++k) {
        const MeshPoint& p = points_[std::size_t(f->vertex(k)->info())];
        if (p.kind == PointKind::Corner && apex_[std::size_t(p.segment)]) return true;
    }
    return false;
}

/// True for a subsegment (v, x) from a small-angle apex v when every subsegment from v on a
/// segment that makes a small angle with this one is at least as long (within 0.1 %): the shells
/// of the apex are balanced there, and splitting it for an angle would only start the ping-pong
/// of splits toward the apex that the small angle causes (Shewchuk's "would only make things
/// worse"). Such a subsegment is split for size only.
bool Refiner::protectedSub(VH a, VH b) const {
    if (smallPairs_.empty()) return false;
    const MeshPoint& pa = points_[std::size_t(a->info())];
    const MeshPoint& pb = points_[std::size_t(b->info())];
    VH v = a, x = b;
    if (!(pa.kind == PointKind::Corner && apex_[std::size_t(pa.segment)])) {
        if (!(pb.kind == PointKind::Corner && apex_[std::size_t(pb.segment)])) return false;
        std::swap(v, x);
    }
    const int s = segmentOf(v, x);
    const double len = (toPoint(x->point()) - toPoint(v->point())).norm();
    bool paired = false;
    auto ec = cdt_.incident_edges(v), done = ec;
    do {
        if (!cdt_.is_constrained(*ec)) continue;
        const VH y = ec->first->vertex(CDT::ccw(ec->second)) == v ? ec->first->vertex(CDT::cw(ec->second))
                                                                  : ec->first->vertex(CDT::ccw(ec->second));
        if (y == x || cdt_.is_infinite(y)) continue;
        if (!smallPairs_.count(undirectedEdgeKey(s, segmentOf(v, y)))) continue;
        paired = true;
        if (1.001 * (toPoint(y->point()) - toPoint(v->point())).norm() < len) return false;
    } while (++ec != done);
    return paired;
}

void Refiner::enqueueAround(VH v) {
    auto fc = cdt_.incident_faces(v), done = fc;
    do {
        if (cdt_.is_infinite(fc) || fc->info() < 0) continue;
        const Figures g = figuresOf(toPoint(fc->vertex(0)->point()), toPoint(fc->vertex(1)->point()),
                                    toPoint(fc->vertex(2)->point()));
        const double k = key(fc, g, nullptr);
        if (k > 1) bad_.push({k, fc->vertex(0), fc->vertex(1), fc->vertex(2)});
    } while (++fc != done);
    stats_.queuePeak = std::max(stats_.queuePeak, bad_.size());
}

/// True when the apex of a domain triangle on either side of edge (f, i) lies strictly inside
/// the edge's diametral circle.
bool Refiner::encroachedNow(FH f, int i) const {
    const Point2 a = toPoint(f->vertex(CDT::ccw(i))->point()), b = toPoint(f->vertex(CDT::cw(i))->point());
    auto inside = [&](FH g, int j) {
        if (cdt_.is_infinite(g) || g->info() < 0) return false;
        const Point2 p = toPoint(g->vertex(j)->point());
        return (a - p).dot(b - p) < 0;
    };
    return inside(f, i) || inside(f->neighbor(i), cdt_.mirror_index(f, i));
}

/// Parameter of vertex v on segment s (its corner end, or its own parameter).
std::pair<int, double> Refiner::place(VH v, int s) const {
    const MeshPoint& p = points_[std::size_t(v->info())];
    if (p.kind == PointKind::Segment) return {s, p.t};
    return {s, dom_.segments()[std::size_t(s)].a == p.segment ? 0.0 : 1.0};
}

/// Input segment that the subsegment (a, b) lies on.
int Refiner::segmentOf(VH a, VH b) const {
    const MeshPoint& pa = points_[std::size_t(a->info())];
    const MeshPoint& pb = points_[std::size_t(b->info())];
    if (pa.kind == PointKind::Segment) return pa.segment;
    if (pb.kind == PointKind::Segment) return pb.segment;
    for (int s : dom_.segmentsAround(pa.segment)) {
        const auto& sg = dom_.segments()[std::size_t(s)];
        if ((sg.a == pa.segment && sg.b == pb.segment) || (sg.b == pa.segment && sg.a == pb.segment)) return s;
    }
    throw std::logic_error("incremental refinement: a constrained edge on no segment");
}

/// Gives the faces around v, inserted on the constrained edge (v1, v2), the domain faces of the
/// two sides: counter-clockwise around v from v1 to v2 is the right side of v1 -> v2.
void Refiner::labelAroundSplit(VH v, VH v1, VH v2, int left, int right) {
    auto fc = cdt_.incident_faces(v), done = fc;
    do {
        if (fc->vertex(CDT::ccw(fc->index(v))) == v1) break;
    } while (++fc != done);
    const auto start = fc;
    int info = right;
    do {
        const FH g = fc;
        g->info() = cdt_.is_infinite(g) ? -1 : info;
        if (g->vertex(CDT::cw(g->index(v))) == v2) info = left;
    } while (++fc != start);
}

/// Splits the subsegment (a, b) when it still exists (and, unless forced, is still encroached):
/// on the concentric shells of a shell end, else at its middle. False when nothing was split.
bool Refiner::splitSubsegment(const SplitEntry& e) {
    FH f;
    int i = 0;
    if (!cdt_.is_edge(e.a, e.b, f, i) || !f->is_constrained(i)) return false;
    if (!e.forced && (!encroachedNow(f, i) || protectedSub(e.a, e.b))) return false;
    const int s = segmentOf(e.a, e.b);
    double ta = place(e.a, s).second, tb = place(e.b, s).second;
    if (ta > tb) std::swap(ta, tb);
    const auto& sg = dom_.segments()[std::size_t(s)];
    const Point2 ma = mapped_[std::size_t(sg.a)], mb = mapped_[std::size_t(sg.b)];
    const double len = (mb - ma).norm();
    const bool shellA = shellEnd_[std::size_t(s)][0] && ta == 0, shellB = shellEnd_[std::size_t(s)][1] && tb == 1;
    double t = 0.5 * (ta + tb);
    if (shellA != shellB) {
        // The power of two p with 1.5 p <= |sub| < 3 p, measured from the shell end.
        const double p = std::exp2(std::floor(std::log2((tb - ta) * len / 1.5)));
        t = shellA ? ta + p / len : tb - p / len;
    }
    const Point2& pa = dom_.vertices()[std::size_t(sg.a)];
    const Point2& pb = dom_.vertices()[std::size_t(sg.b)];
    const Point2 q = ma + t * (mb - ma);
    if (!(t > ta && t < tb) || q == toPoint(e.a->point()) || q == toPoint(e.b->point())) return false;
    const VH v1 = f->vertex(CDT::ccw(i)), v2 = f->vertex(CDT::cw(i));
    const int left = f->info(), right = f->neighbor(i)->info();
    const VH v = cdt_.insert(KP(q.x(), q.y()), CDT::EDGE, f, i);
    v->info() = addPoint(MeshPoint{pa + t * (pb - pa), PointKind::Segment, s, t});
    labelAroundSplit(v, v1, v2, left, right);
    ++stats_.segmentSplits;
    splits_.push_back({v, v1, false});
    splits_.push_back({v, v2, false});
    auto fc = cdt_.incident_faces(v), done = fc;
    do {
        const int j = fc->index(v);
        if (fc->is_constrained(j) && !cdt_.is_infinite(fc))
            splits_.push_back({fc->vertex(CDT::ccw(j)), fc->vertex(CDT::cw(j)), false});
    } while (++fc != done);
    enqueueAround(v);
    return true;
}

/// Straight walk from the centroid of f toward `to`: the face holding `to`, or a null handle
/// with `crossed` = the first constrained edge on the way.
FH Refiner::walk(FH f, const KP& to, CDT::Edge& crossed) const {
    const auto& orient = cdt_.geom_traits().orientation_2_object();
    const KP from = CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
    for (int step = 0; step < 100000; ++step) {
        int exit = -1, fallback = -1;
        for (int i = 0; i < 3; ++i) {
            const KP& a = f->vertex(CDT::ccw(i))->point();
            const KP& b = f->vertex(CDT::cw(i))->point();
            if (orient(a, b, to) != CGAL::RIGHT_TURN) continue;
            if (fallback < 0) fallback = i;
            const auto oa = orient(from, to, a), ob = orient(from, to, b);
            if (oa != ob || oa == CGAL::COLLINEAR) {
                exit = i;
                break;
            }
        }
        if (exit < 0) exit = fallback;
        if (exit < 0) return f;
        if (f->is_constrained(exit)) {
            crossed = CDT::Edge(f, exit);
            return FH();
        }
        f = f->neighbor(exit);
        if (cdt_.is_infinite(f)) break;
    }
    crossed = CDT::Edge(FH(), 0);
    return FH();
}

/// Inserts the Steiner point of a bad triangle, or splits what it encroaches.
void Refiner::refineTriangle(const BadEntry& e, FH f) {
    const Figures g = figuresOf(toPoint(e.a->point()), toPoint(e.b->point()), toPoint(e.c->point()));
    if (key(f, g, nullptr) <= 1) return;
    const bool sizeBad = sizeKey(f, g) > 1;
    Point2 s = g.centre;
    if (offConstant_ > 0) {
        const VH p = f->vertex(g.shortest), q = f->vertex((g.shortest + 1) % 3);
        const Point2 pp = toPoint(p->point()), pq = toPoint(q->point());
        const Point2 m = 0.5 * (pp + pq);
        const double dc = (g.centre - m).norm(), h = offConstant_ * (pq - pp).norm();
        if (h < dc) {
            s = m + (h / dc) * (g.centre - m);
            ++stats_.offCentres;
        }
    }
    const KP sp(s.x(), s.y());
    CDT::Edge crossed;
    std::vector<SplitEntry> forced;
    const FH at = walk(f, sp, crossed);
    std::vector<FH> zone;
    std::vector<CDT::Edge> boundary;
    if (at == FH()) {
        if (crossed.first == FH()) return void(++stats_.skipped);
        forced.push_back(
            {crossed.first->vertex(CDT::ccw(crossed.second)), crossed.first->vertex(CDT::cw(crossed.second)), true});
    } else {
        CDT::Locate_type lt;
        int li = 0;
        const FH loc = cdt_.locate(sp, lt, li, at);
        if (lt == CDT::VERTEX) return void(++stats_.skipped);
        if (lt == CDT::EDGE && loc->is_constrained(li))
            forced.push_back({loc->vertex(CDT::ccw(li)), loc->vertex(CDT::cw(li)), true});
        else {
            cdt_.get_conflicts_and_boundary(sp, std::back_inserter(zone), std::back_inserter(boundary), loc);
            for (const CDT::Edge& b : boundary) {
                if (!b.first->is_constrained(b.second)) continue;
                const VH ea = b.first->vertex(CDT::ccw(b.second)), eb = b.first->vertex(CDT::cw(b.second));
                if (!sizeBad && protectedSub(ea, eb)) continue;
                const Point2 a = toPoint(b.first->vertex(CDT::ccw(b.second))->point());
                const Point2 c = toPoint(b.first->vertex(CDT::cw(b.second))->point());
                if ((a - s).dot(c - s) < 0)
                    forced.push_back({b.first->vertex(CDT::ccw(b.second)), b.first->vertex(CDT::cw(b.second)), true});
            }
        }
    }
    if (!forced.empty()) {
        ++stats_.rejected;
        bool any = false;
        for (const SplitEntry& x : forced) any = splitSubsegment(x) || any;
        if (any)
            bad_.push(e);
        else
            ++stats_.skipped;
        return;
    }
    const int region = f->info();
    const VH v = cdt_.star_hole(sp, boundary.begin(), boundary.end(), zone.begin(), zone.end());
    v->info() = addPoint(MeshPoint{unmap_.apply(s), PointKind::Interior, -1, 0});
    auto fc = cdt_.incident_faces(v), done = fc;
    do fc->info() = region;
    while (++fc != done);
    ++stats_.steinerPoints;
    enqueueAround(v);
}

IncrementalRefinementResult Refiner::run() {
    triangulateInput();
    RefinementStop stop = RefinementStop::QualityReached;
    while (true) {
        if (points_.size() >= opt_.maxPoints) {
            stop = RefinementStop::PointBudget;
            break;
        }
        if (!splits_.empty()) {
            const SplitEntry e = splits_.back();
            splits_.pop_back();
            splitSubsegment(e);
            continue;
        }
        if (bad_.empty()) break;
        const BadEntry e = bad_.top();
        bad_.pop();
        FH f;
        if (!cdt_.is_face(e.a, e.b, e.c, f)) continue;
        refineTriangle(e, f);
    }
    return result(stop);
}

IncrementalRefinementResult Refiner::result(RefinementStop stop) {
    IncrementalRefinementResult r;
    r.stats = stats_;
    core::TriMesh& m = r.mesh;
    m.vertices.reserve(points_.size());
    for (const MeshPoint& p : points_) m.vertices.push_back(p.position);
    const bool regions = !dom_.data().regions.empty();
    std::size_t left = 0;
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f) {
        if (f->info() < 0) continue;
        m.triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
        r.triangleFaces.push_back(f->info());
        if (regions) m.triangleAttributes.push_back(dom_.faceAttribute(f->info()));
        const Figures g =
            figuresOf(toPoint(f->vertex(0)->point()), toPoint(f->vertex(1)->point()), toPoint(f->vertex(2)->point()));
        bool ex = false;
        left += key(f, g, &ex) > 1;
        r.stats.exemptTriangles += ex;
        r.nearSmallAngle.push_back(touchesApex(f));
    }
    // Constrained edges in segment order, from the smaller parameter (as conformingTriangulation).
    std::vector<std::tuple<int, double, int, int>> subs;
    for (auto e = cdt_.finite_edges_begin(); e != cdt_.finite_edges_end(); ++e) {
        if (!cdt_.is_constrained(*e)) continue;
        VH a = e->first->vertex(CDT::ccw(e->second)), b = e->first->vertex(CDT::cw(e->second));
        const int s = segmentOf(a, b);
        if (place(a, s).second > place(b, s).second) std::swap(a, b);
        subs.emplace_back(s, place(a, s).second, a->info(), b->info());
    }
    std::sort(subs.begin(), subs.end());
    m.vertexMarkers.assign(points_.size(), 0);
    for (const auto& [s, t, a, b] : subs) {
        const int mk = dom_.segments()[std::size_t(s)].marker;
        const int marker = mk != 0 ? mk : 1;
        m.edges.push_back(core::ConstrainedEdge{a, b, marker});
        m.vertexMarkers[std::size_t(a)] = m.vertexMarkers[std::size_t(b)] = marker;
    }
    const auto& vm = dom_.data().vertexMarkers;
    for (std::size_t v = 0; v < vm.size() && v < points_.size(); ++v)
        if (vm[v] != 0) m.vertexMarkers[v] = vm[v];
    r.stop = stop == RefinementStop::QualityReached && left > 0 ? RefinementStop::Stalled : stop;
    r.points = std::move(points_);
    return r;
}

}  // namespace

IncrementalRefinementResult refineIncrementally(const core::Domain& domain,
                                                const IncrementalRefinementOptions& options) {
    Refiner r(domain, options);
    return r.run();
}

}  // namespace riemesh::refine
