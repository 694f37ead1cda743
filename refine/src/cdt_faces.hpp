#pragma once
// The constrained Delaunay triangulation type of the refine module's CGAL code and the marking of
// its faces with the domain faces they lie in (internal to refine).

#include "riemesh/core/domain.hpp"
#include "riemesh/refine/boundary_sampling.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <array>
#include <deque>
#include <utility>
#include <vector>

namespace riemesh::refine::cdt2 {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<int, K>;  // domain face, -1 outside
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

/// Domain face of every triangulation face (-1 outside): each constrained edge (a sub-curve)
/// seeds the faces on its two sides with the domain faces on the two sides of its segment;
/// the seeds flood across unconstrained edges.
inline void markFaces(CDT& cdt, const core::Domain& domain, const std::vector<SubCurve>& subCurves,
                      const std::vector<CDT::Vertex_handle>& handle) {
    constexpr int kUnknown = -2;
    for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = cdt.is_infinite(f) ? -1 : kUnknown;
    std::deque<CDT::Face_handle> q;
    for (const SubCurve& c : subCurves) {
        const CDT::Vertex_handle a = handle[std::size_t(c.a)], b = handle[std::size_t(c.b)];
        CDT::Face_handle f;
        int i = 0;
        if (a == CDT::Vertex_handle() || b == CDT::Vertex_handle() || !cdt.is_edge(a, b, f, i)) continue;
        // f lies left of its edge from vertex ccw(i) to vertex cw(i); the sub-curve runs from a to
        // b in the direction of its segment.
        const std::array<int, 2> sides = domain.segmentFaces(std::size_t(c.segment));
        const bool sameWay = f->vertex(CDT::ccw(i)) == a;
        for (auto [g, face] : {std::pair{f, sides[sameWay ? 0 : 1]}, std::pair{f->neighbor(i), sides[sameWay ? 1 : 0]}})
            if (g->info() == kUnknown) {
                g->info() = face;
                q.push_back(g);
            }
    }
    while (!q.empty()) {
        const CDT::Face_handle f = q.front();
        q.pop_front();
        for (int i = 0; i < 3; ++i) {
            const CDT::Face_handle n = f->neighbor(i);
            if (n->info() != kUnknown || cdt.is_constrained(CDT::Edge(f, i))) continue;
            n->info() = f->info();
            q.push_back(n);
        }
    }
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
        if (f->info() == kUnknown) f->info() = -1;
}

}  // namespace riemesh::refine::cdt2
