#include "incremental_refiner.hpp"

namespace riemesh::refine::incremental {

/// With a field: the faces around s whose circumellipse in metric m holds s (a search from
/// `start` across unconstrained edges, at most 256 faces), the anisotropic cavity of s. It decides
/// which subsegments s encroaches and which vertices it would crowd; the insertion itself is
/// Lawson's (legalize()), which keeps the triangulation valid whatever the metric.
std::vector<FH> Refiner::metricCavity(const Point2& s, FH start, const Tensor2& m) const {
    std::vector<FH> faces{start};
    for (std::size_t k = 0; k < faces.size() && faces.size() < 256; ++k)
        for (int j = 0; j < 3; ++j) {
            const FH n = faces[k]->neighbor(j);
            if (faces[k]->is_constrained(j) || cdt_.is_infinite(n) || n->info() < 0) continue;
            if (std::find(faces.begin(), faces.end(), n) != faces.end()) continue;
            const Point2 a = toPoint(n->vertex(0)->point()), b = toPoint(n->vertex(1)->point());
            const Point2 c = toPoint(n->vertex(2)->point());
            if (core::internal::metricInCircle(a, b, c, s, m).sign() == core::internal::Sign::Positive)
                faces.push_back(n);
        }
    return faces;
}

/// refineTriangle with a field (see the file comment): the Steiner point in the triangle's
/// metric, or the middle of its longest edge when it was rejected before or would crowd a vertex.
void Refiner::refineTriangleInField(const BadEntry& e, FH f, const Figures& g) {
    {
        const Point2 p0 = toPoint(f->vertex(0)->point()), p1 = toPoint(f->vertex(1)->point());
        const Point2 p2 = toPoint(f->vertex(2)->point());
        if (std::min({(p1 - p0).norm(), (p2 - p1).norm(), (p0 - p2).norm()}) < tiny_) return void(++stats_.skipped);
    }
    const bool sizeBad = sizeKey(f, g) > 1;
    const VH p = f->vertex(g.longestEdge), q = f->vertex((g.longestEdge + 1) % 3);
    const bool longestConstrained = f->is_constrained((g.longestEdge + 2) % 3);
    bool bisect = e.tries > 0;
    std::vector<SplitEntry> forced;
    if (bisect && longestConstrained) return reject(e, {{p, q, true}});
    Point2 s = bisect ? 0.5 * (toPoint(p->point()) + toPoint(q->point())) : steinerPoint(f, g);
    const int across = (g.longestEdge + 2) % 3;  // f's corner opposite (p, q)
    while (true) {
        const KP sp(s.x(), s.y());
        CDT::Locate_type lt = CDT::EDGE;
        int li = across;
        FH loc = f;
        // The middle of (p, q) splits that edge even where rounding puts it a hair off it (see splitsEdge).
        if (!bisect || !splitsEdge(f, across, sp)) {
            CDT::Edge crossed;
            const FH at = walk(f, sp, crossed);
            if (at == FH()) {
                if (crossed.first == FH()) return void(++stats_.skipped);
                return reject(e, {{crossed.first->vertex(CDT::ccw(crossed.second)),
                                   crossed.first->vertex(CDT::cw(crossed.second)), true}});
            }
            loc = cdt_.locate(sp, lt, li, at);
            if (lt == CDT::VERTEX) return void(++stats_.skipped);
            if (lt == CDT::EDGE && loc->is_constrained(li))
                return reject(e, {{loc->vertex(CDT::ccw(li)), loc->vertex(CDT::cw(li)), true}});
        }
        const std::vector<FH> cavity = metricCavity(s, loc, g.tensor);
        bool crowd = false;
        const double own = std::min({g.local.apply(toPoint(f->vertex(0)->point()) - s).norm(),
                                     g.local.apply(toPoint(f->vertex(1)->point()) - s).norm(),
                                     g.local.apply(toPoint(f->vertex(2)->point()) - s).norm()});
        for (const FH c : cavity)
            for (int j = 0; j < 3; ++j) {
                crowd = crowd || g.local.apply(toPoint(c->vertex(j)->point()) - s).norm() < 0.5 * own;
                if (!c->is_constrained(j)) continue;
                const VH ea = c->vertex(CDT::ccw(j)), eb = c->vertex(CDT::cw(j));
                if ((sizeBad || !protectedSub(ea, eb)) && inDiametral(ea, eb, s)) forced.push_back({ea, eb, true});
            }
        if (!forced.empty()) return reject(e, forced);
        if (crowd && !bisect) {
            ++stats_.edgeSplits;
            bisect = true;
            if (longestConstrained) return reject(e, {{p, q, true}});
            s = 0.5 * (toPoint(p->point()) + toPoint(q->point()));
            continue;
        }
        const int region = f->info();
        const VH v = cdt_.Ctr::insert(sp, lt, loc, li);
        v->info() = addPoint(MeshPoint{unmap_.apply(s), PointKind::Interior, -1, 0});
        auto fc = cdt_.incident_faces(v), done = fc;
        do fc->info() = region;
        while (++fc != done);
        legalize(v);
        ++stats_.steinerPoints;
        enqueueAround(v);
        // Lawson's insertion destroys only what the flips reach: a triangle that survives its own
        // Steiner point is bisected next time.
        FH same;
        if (cdt_.is_face(e.a, e.b, e.c, same)) requeue(e);
        return;
    }
}

/// True when s, inserted on the unconstrained edge i of f, leaves four counter-clockwise triangles
/// (decided exactly): s lies on the edge up to rounding and strictly between its ends. The middle of
/// an edge is inserted so: located in a face, where rounding puts it a hair off the edge, it made a
/// triangle (a, b, s) flat below the predicates' relative 1e-12, which no metric flip removes (the
/// in-circle test is Zero); its radius-edge ratio (about 1e15) kept it first in the queue, and its
/// Steiner points, crowding, fell back to more middles on the same line: a growing stack of flat
/// triangles that every later walk crossed.
bool Refiner::splitsEdge(FH f, int i, const KP& s) const {
    const FH n = f->neighbor(i);
    if (f->is_constrained(i) || cdt_.is_infinite(n)) return false;
    const auto& orient = cdt_.geom_traits().orientation_2_object();
    const KP& a = f->vertex(CDT::ccw(i))->point();
    const KP& b = f->vertex(CDT::cw(i))->point();
    const KP& x = f->vertex(i)->point();
    const KP& y = n->vertex(cdt_.mirror_index(f, i))->point();
    return orient(a, s, x) == CGAL::LEFT_TURN && orient(s, b, x) == CGAL::LEFT_TURN &&
           orient(b, s, y) == CGAL::LEFT_TURN && orient(s, a, y) == CGAL::LEFT_TURN;
}

/// Lawson flips toward the metric Delaunay criterion of the edges opposite a new vertex v (at
/// most 64): each flip makes two new edges opposite v to test.
void Refiner::legalize(VH v) {
    std::vector<FH> stack;
    auto fc = cdt_.incident_faces(v), done = fc;
    do stack.push_back(fc);
    while (++fc != done);
    for (int flips = 0; !stack.empty() && flips < 64;) {
        FH f = stack.back();
        stack.pop_back();
        if (!f->has_vertex(v)) continue;
        const int i = f->index(v);
        if (!wantsFlip(f, i)) continue;
        const FH n = f->neighbor(i);
        cdt_.flip(f, i);
        ++flips;
        ++stats_.flips;
        stack.push_back(f);
        stack.push_back(n);
    }
}

/// The edge opposite corner i of f flips toward the metric Delaunay criterion: an unconstrained
/// edge inside the domain whose quad is strictly convex, the fourth vertex strictly inside the
/// circumellipse of f in the mean of the four vertex tensors.
bool Refiner::wantsFlip(FH f, int i) const {
    const FH n = f->neighbor(i);
    if (f->info() < 0 || cdt_.is_infinite(f) || cdt_.is_infinite(n) || n->info() < 0 || f->is_constrained(i))
        return false;
    const VH va = f->vertex(i), vb = f->vertex(CDT::ccw(i)), vc = f->vertex(CDT::cw(i));
    const VH vd = n->vertex(cdt_.mirror_index(f, i));
    const Point2 a = toPoint(va->point()), b = toPoint(vb->point()), c = toPoint(vc->point()), d = toPoint(vd->point());
    // the quadrilateral must be strictly convex, decided exactly (a flip of a non-convex one
    // would fold the triangulation)
    const auto& orient = cdt_.geom_traits().orientation_2_object();
    if (orient(va->point(), vb->point(), vd->point()) != CGAL::LEFT_TURN ||
        orient(vd->point(), vc->point(), va->point()) != CGAL::LEFT_TURN)
        return false;
    const Tensor2 m = (tensorOf(va) + tensorOf(vb) + tensorOf(vc) + tensorOf(vd)) * 0.25;
    return core::internal::metricInCircle(a, b, c, d, m).sign() == core::internal::Sign::Positive;
}

/// Lawson flips of the output toward the metric Delaunay criterion, at most
/// maxFlipsPerTriangle per triangle (a varying metric has no Delaunay triangulation to reach).
void Refiner::metricFlips() {
    std::vector<std::pair<FH, int>> stack;
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f)
        if (f->info() >= 0)
            for (int i = 0; i < 3; ++i) stack.push_back({f, i});
    const double budget = opt_.maxFlipsPerTriangle * double(stack.size() / 3);
    for (double flips = 0; !stack.empty() && flips < budget;) {
        auto [f, i] = stack.back();
        stack.pop_back();
        if (!wantsFlip(f, i)) continue;
        FH n = f->neighbor(i);
        cdt_.flip(f, i);
        ++stats_.flips;
        ++flips;
        for (int k = 0; k < 3; ++k) stack.insert(stack.end(), {{f, k}, {n, k}});
    }
}

}  // namespace riemesh::refine::incremental
