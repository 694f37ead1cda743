# riemesh::core: points, tensors, grids, metric fields, domains, meshes, file formats.
add_library(riemesh_core SHARED
  src/tensor.cpp
  src/metric_field.cpp
  src/trimesh.cpp
  src/mesh_quality.cpp
  src/atomic_file.cpp
  src/text_records.cpp
  src/domain.cpp
  src/domain_validate.cpp
  src/poly_io.cpp
  src/svg.cpp
  src/mesh_io.cpp
  src/gmsh_io.cpp
  src/mesh_writers.cpp
  src/medit_io.cpp
  src/mesh_metric.cpp
  src/metric_io.cpp
  src/metric_ops.cpp
  src/npy.cpp
  src/surface_io.cpp
)
riemesh_library(riemesh_core core)
target_link_libraries(riemesh_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:riemesh::warnings> CGAL::CGAL)
target_compile_definitions(riemesh_core PUBLIC RIEMESH_VERSION="${PROJECT_VERSION}")

# riemesh::core_internal: private headers shared by the modules (predicates, edge keys); never
# installed or exported, linked PRIVATE (BUILD_INTERFACE) by core, fastmarch, refine and imaging.
add_library(riemesh_core_internal INTERFACE)
add_library(riemesh::core_internal ALIAS riemesh_core_internal)
target_include_directories(riemesh_core_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/internal)
target_link_libraries(riemesh_core PRIVATE $<BUILD_INTERFACE:riemesh::core_internal>)
