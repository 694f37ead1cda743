#include "incremental_refiner.hpp"

namespace riemesh::refine::incremental {

Refiner::Refiner(const core::Domain& d, const IncrementalRefinementOptions& o) : dom_(d), opt_(o) {
    if (!(o.maxRadiusEdge >= radiusEdgeForMinAngle(kMaxMinAngleDeg) - 1e-12))
        throw InputError("refinement: a radius-edge bound of " + std::to_string(o.maxRadiusEdge) +
                         " (min angle above " + std::to_string(int(kMaxMinAngleDeg)) + " degrees) cannot terminate");
    if (!(o.maxCircumradius > 0)) throw InputError("refinement: the size bound must be positive");
    if (!(o.maxEdgeLength > 0)) throw InputError("refinement: the edge length bound must be positive");
    if (o.maxPoints < 3) throw InputError("refinement: the point budget must be at least 3");
    field_ = o.field;
    Tensor2 m0 = o.metric;
    if (field_) {
        double s11 = 0, s12 = 0, s22 = 0;
        for (const Tensor2& t : field_->tensors().data()) s11 += t.m11, s12 += t.m12, s22 += t.m22;
        const double n = double(field_->tensors().data().size());
        m0 = Tensor2(s11 / n, s12 / n, s22 / n);
    }
    if (!m0.isSPD()) throw InputError("refinement: the metric tensor is not SPD");
    map_ = m0.sqrt();
    unmap_ = map_.inverse();
    detMap_ = map_.det();
    // Ungor's off-centre: on the bisector of the shortest edge e at 0.475 cot(theta / 2) |e| from
    // its middle (Triangle's constant: the triangle on e then has its apex angle a little above theta).
    const double theta = std::asin(std::min(1.0, 0.5 / o.maxRadiusEdge));
    offConstant_ = o.offCentres ? 0.475 / std::tan(0.5 * theta) : 0.0;
    for (const Point2& p : d.vertices()) mapped_.push_back(map_.apply(p));
    if (field_) {
        // Far below any size a metric asks for: a guard against a cascade into round-off.
        const core::Box2 box = d.bounds();
        tiny_ = 1e-9 * (map_.apply(box.max) - map_.apply(box.min)).norm();
    }
    buildAngles();
}

/// The field's tensor at a physical point, in mapped coordinates: |U x|_M for x mapped, U = A^{-1}
/// (symmetric).
Tensor2 Refiner::mappedTensor(const Point2& p) const {
    const Tensor2 m = field_->at(p);
    const Point2 u1(unmap_.m11, unmap_.m12), u2(unmap_.m12, unmap_.m22);
    return Tensor2(m.quad(u1), m.dot(u1, u2), m.quad(u2));
}

/// Small angles and shell ends, measured in M0 (in mapped coordinates; with a field, in the
/// field's tensor at the apex: a right angle of the domain can be acute in the metric).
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
        const Cholesky r = field_ ? Cholesky(mappedTensor(dom_.vertices()[std::size_t(v)])) : Cholesky();
        const Point2 f = r.apply(away(a.from)), t = r.apply(away(a.to));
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
    if (field_) tensor_.push_back(mappedTensor(p.position));
    return int(points_.size()) - 1;
}

/// The figures of triangle (a, b, c) in mapped coordinates: Euclidean without a field, else in
/// the mean of the corner tensors (measured after the map by its Cholesky factor).
Figures Refiner::measure(VH a, VH b, VH c) const {
    const Point2 pa = toPoint(a->point()), pb = toPoint(b->point()), pc = toPoint(c->point());
    if (!field_) return figuresOf(pa, pb, pc);
    const Tensor2 t = (tensorOf(a) + tensorOf(b) + tensorOf(c)) * (1.0 / 3);
    const Cholesky r(t);
    Figures g = figuresOf(r.apply(pa), r.apply(pb), r.apply(pc));
    g.tensor = t;
    g.centre = r.invert(g.centre);
    g.area /= r.det();
    g.local = r;
    return g;
}

/// True when p lies strictly inside the diametral circle of (a, b) (with a field: the diametral
/// ellipse in the mean of the two end tensors).
bool Refiner::inDiametral(VH a, VH b, const Point2& p) const {
    const Point2 u = toPoint(a->point()) - p, w = toPoint(b->point()) - p;
    if (!field_) return u.dot(w) < 0;
    return (tensorOf(a) + tensorOf(b)).dot(u, w) < 0;
}

/// The parameter of the middle of the subsegment from a (at ta) to b (at tb > ta): with a field, where half
/// its metric length lies on either side, the length density taken linear between its ends
/// (clamped to the middle half); without one, (ta + tb) / 2.
double Refiner::metricMiddle(VH a, VH b, double ta, double tb) const {
    if (!field_) return 0.5 * (ta + tb);
    const Point2 d = toPoint(b->point()) - toPoint(a->point());
    const double la = std::sqrt(tensorOf(a).quad(d)), lb = std::sqrt(tensorOf(b).quad(d));
    double w = 0.5;
    if (std::abs(lb - la) > 1e-9 * (la + lb)) w = (std::sqrt(0.5 * (la * la + lb * lb)) - la) / (lb - la);
    return ta + std::clamp(w, 0.25, 0.75) * (tb - ta);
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
    if (field_) metricFlips();
    for (auto e = cdt_.finite_edges_begin(); e != cdt_.finite_edges_end(); ++e)
        if (cdt_.is_constrained(*e))
            splits_.push_back({e->first->vertex(CDT::ccw(e->second)), e->first->vertex(CDT::cw(e->second)), false});
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f) {
        if (f->info() < 0) continue;
        const Figures g = measure(f);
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
    const Cholesky r = field_ ? Cholesky(tensorOf(v)) : Cholesky();
    const double len = r.apply(toPoint(x->point()) - toPoint(v->point())).norm();
    bool paired = false;
    auto ec = cdt_.incident_edges(v), done = ec;
    do {
        if (!cdt_.is_constrained(*ec)) continue;
        const VH y = ec->first->vertex(CDT::ccw(ec->second)) == v ? ec->first->vertex(CDT::cw(ec->second))
                                                                  : ec->first->vertex(CDT::ccw(ec->second));
        if (y == x || cdt_.is_infinite(y)) continue;
        if (!smallPairs_.count(undirectedEdgeKey(s, segmentOf(v, y)))) continue;
        paired = true;
        if (1.001 * r.apply(toPoint(y->point()) - toPoint(v->point())).norm() < len) return false;
    } while (++ec != done);
    return paired;
}

void Refiner::enqueueAround(VH v) {
    auto fc = cdt_.incident_faces(v), done = fc;
    do {
        if (cdt_.is_infinite(fc) || fc->info() < 0) continue;
        const Figures g = measure(fc);
        const double k = key(fc, g, nullptr);
        if (k > 1) bad_.push({k, fc->vertex(0), fc->vertex(1), fc->vertex(2)});
    } while (++fc != done);
    stats_.queuePeak = std::max(stats_.queuePeak, bad_.size());
}

/// True when the apex of a domain triangle on either side of edge (f, i) lies strictly inside
/// the edge's diametral circle.
bool Refiner::encroachedNow(FH f, int i) const {
    const VH a = f->vertex(CDT::ccw(i)), b = f->vertex(CDT::cw(i));
    auto inside = [&](FH g, int j) {
        if (cdt_.is_infinite(g) || g->info() < 0) return false;
        return inDiametral(a, b, toPoint(g->vertex(j)->point()));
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
    VH lo = e.a, hi = e.b;
    if (place(lo, s).second > place(hi, s).second) std::swap(lo, hi);
    const double ta = place(lo, s).second, tb = place(hi, s).second;
    const auto& sg = dom_.segments()[std::size_t(s)];
    const Point2 ma = mapped_[std::size_t(sg.a)], mb = mapped_[std::size_t(sg.b)];
    const double len = (mb - ma).norm();
    const bool shellA = shellEnd_[std::size_t(s)][0] && ta == 0, shellB = shellEnd_[std::size_t(s)][1] && tb == 1;
    double t = metricMiddle(lo, hi, ta, tb);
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
    const KP kq(q.x(), q.y());
    const VH v = field_ ? cdt_.Ctr::insert(kq, CDT::EDGE, f, i) : cdt_.insert(kq, CDT::EDGE, f, i);
    v->info() = addPoint(MeshPoint{pa + t * (pb - pa), PointKind::Segment, s, t});
    labelAroundSplit(v, v1, v2, left, right);
    if (field_) legalize(v);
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
/// with `crossed` = the first constrained edge on the way. Each step crosses the edge that the
/// segment crosses, so the walk moves along the segment and ends in any triangulation (metric
/// flips make this one non-Delaunay, where a visibility walk can cycle). Where the segment runs
/// through a vertex, the walk steps over an edge that has `to` beyond it and starts a new
/// segment from the centroid of the face it enters.
FH Refiner::walk(FH f, const KP& to, CDT::Edge& crossed) {
    ++stats_.walks;
    const auto& orient = cdt_.geom_traits().orientation_2_object();
    KP from = CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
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
        const bool restart = exit < 0;
        if (restart) exit = fallback;
        if (exit < 0) return f;
        if (f->is_constrained(exit)) {
            crossed = CDT::Edge(f, exit);
            return FH();
        }
        f = f->neighbor(exit);
        ++stats_.walkSteps;
        if (cdt_.is_infinite(f)) break;
        if (restart) from = CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
    }
    crossed = CDT::Edge(FH(), 0);
    return FH();
}

/// The Steiner point of bad triangle f (mapped coordinates): its circumcentre, or the off-centre
/// on the bisector of its shortest edge when that is nearer to the edge (both in its metric).
Point2 Refiner::steinerPoint(FH f, const Figures& g) {
    if (!(offConstant_ > 0)) return g.centre;
    const Cholesky& r = g.local;
    const Point2 pp = r.apply(toPoint(f->vertex(g.shortest)->point()));
    const Point2 pq = r.apply(toPoint(f->vertex((g.shortest + 1) % 3)->point()));
    const Point2 m = 0.5 * (pp + pq), c = r.apply(g.centre);
    const double dc = (c - m).norm(), h = offConstant_ * (pq - pp).norm();
    if (!(h < dc)) return g.centre;
    ++stats_.offCentres;
    return r.invert(m + (h / dc) * (c - m));
}

/// Rejects a Steiner point (splits what it encroaches) and queues its triangle again when
/// something was split (with a field at most 4 times; then the triangle is dropped).
void Refiner::reject(const BadEntry& e, const std::vector<SplitEntry>& forced) {
    ++stats_.rejected;
    bool any = false;
    for (const SplitEntry& x : forced) any = splitSubsegment(x) || any;
    if (any)
        requeue(e);
    else
        ++stats_.skipped;
}

/// Queues a triangle again, one try more (with a field at most 4 tries; then it is dropped).
void Refiner::requeue(const BadEntry& e) {
    BadEntry again = e;
    ++again.tries;
    if (!field_ || again.tries <= 4)
        bad_.push(again);
    else
        ++stats_.skipped;
}

/// Inserts the Steiner point of a bad triangle, or splits what it encroaches (constant metric:
/// the CDT is Delaunay in it, and its conflict zone is the cavity).
void Refiner::refineTriangle(const BadEntry& e, FH f) {
    const Figures g = measure(f);
    if (key(f, g, nullptr) <= 1) return;
    if (field_) return refineTriangleInField(e, f, g);
    const bool sizeBad = sizeKey(f, g) > 1;
    const Point2 s = steinerPoint(f, g);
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
                if (inDiametral(ea, eb, s)) forced.push_back({ea, eb, true});
            }
        }
    }
    if (!forced.empty()) return reject(e, forced);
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
    std::size_t nextProgress = std::max<std::size_t>(opt_.progressEvery, 1);
    while (true) {
        if (points_.size() >= opt_.maxPoints) {
            stop = RefinementStop::PointBudget;
            break;
        }
        if (opt_.progress && points_.size() >= nextProgress) {
            opt_.progress(points_.size(), cdt_.number_of_faces());
            nextProgress = points_.size() + std::max<std::size_t>(opt_.progressEvery, 1);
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
    // The bounds are judged on the refined triangulation, before the flips change it.
    std::size_t left = 0;
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f)
        if (f->info() >= 0) left += key(f, measure(f), nullptr) > 1;
    if (field_) metricFlips();
    IncrementalRefinementResult r;
    r.stats = stats_;
    core::TriMesh& m = r.mesh;
    m.vertices.reserve(points_.size());
    for (const MeshPoint& p : points_) m.vertices.push_back(p.position);
    const bool regions = !dom_.data().regions.empty();
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f) {
        if (f->info() < 0) continue;
        m.triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
        r.triangleFaces.push_back(f->info());
        if (regions) m.triangleAttributes.push_back(dom_.faceAttribute(f->info()));
        bool ex = false;
        key(f, measure(f), &ex);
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

}  // namespace riemesh::refine::incremental

namespace riemesh::refine {

IncrementalRefinementResult refineIncrementally(const core::Domain& domain,
                                                const IncrementalRefinementOptions& options) {
    incremental::Refiner r(domain, options);
    return r.run();
}

}  // namespace riemesh::refine
