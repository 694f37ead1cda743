# riemesh::refine: farthest point sampling, triangulation of samples, refinement, Lloyd, optimisation.
# CGAL stays private (exact predicates inside a few .cpp files); public headers use std/Eigen/core/fastmarch.
add_library(riemesh_refine SHARED
  src/farthest_point_sampling.cpp
  src/dual_check.cpp
  src/triangulation.cpp
  src/mesh_topology.cpp
  src/mesh_edit.cpp
  src/mesh_renumber.cpp
  src/smoothing.cpp
  src/edge_flips.cpp
  src/remeshing.cpp
  src/angle_bounds.cpp
  src/boundary_sampling.cpp
  src/conforming_triangulation.cpp
  src/domain_canvas.cpp
  src/delaunay_refinement.cpp
  src/geodesic_lloyd.cpp
  src/domain_budget.cpp
  src/domain_mesher.cpp
  src/domain_incremental.cpp
  src/incremental_refinement.cpp
  src/incremental_field.cpp
  src/domain_steps.cpp
  src/mesh_optimization.cpp
  src/reference_mesher.cpp
  src/adapt.cpp
)
riemesh_library(riemesh_refine refine)
target_link_libraries(riemesh_refine PUBLIC riemesh::core riemesh::fastmarch
                      PRIVATE CGAL::CGAL $<BUILD_INTERFACE:riemesh::warnings> $<BUILD_INTERFACE:riemesh::core_internal>)
