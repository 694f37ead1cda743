riemesh_test(core_tensor_test tensor_test.cpp LIBS riemesh::core)
riemesh_test(core_metric_field_test metric_field_test.cpp LIBS riemesh::core)
riemesh_test(core_trimesh_test trimesh_test.cpp LIBS riemesh::core)
