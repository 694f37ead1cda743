# riemesh::core: points, tensors, grids, metric fields, domains, meshes, file formats.
add_library(riemesh_core
  src/tensor.cpp
  src/metric_field.cpp
  src/trimesh.cpp
)
add_library(riemesh::core ALIAS riemesh_core)
target_include_directories(riemesh_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(riemesh_core PUBLIC Eigen3::Eigen PRIVATE riemesh::warnings)
target_compile_definitions(riemesh_core PUBLIC RIEMESH_VERSION="${PROJECT_VERSION}")
