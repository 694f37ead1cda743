# Numbered samples (C++ programs and Python scripts) for the three uses of riemesh, each run by
# ctest as a smoke test in a scratch directory, checking that its outputs exist and are non-empty.
set(RIEMESH_SAMPLES 01_distance_voronoi 02_mesh_poly 03_image 04_adapt)
set(_check ${CMAKE_CURRENT_SOURCE_DIR}/run_sample.cmake)
# Pictures (and files) each sample must leave in its scratch directory.
set(_out_01_distance_voronoi_cpp 01_distance_voronoi.png)
set(_out_01_distance_voronoi_py 01_distance_voronoi.png)
set(_out_02_mesh_poly_cpp "02_mesh_poly.svg;02_mesh_poly.node;02_mesh_poly.ele")
set(_out_02_mesh_poly_py "02_mesh_poly.svg;02_mesh_poly_aniso.svg")
set(_out_03_image_cpp "03_image.png;03_image.svg")
set(_out_03_image_py "03_image.png;03_image.svg")
set(_out_04_adapt_py "04_adapt_mesh.svg;04_adapt_error.svg")
foreach(s ${RIEMESH_SAMPLES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${s}.cpp)
    add_executable(sample_${s} ${s}.cpp)
    target_link_libraries(sample_${s} PRIVATE riemesh::core riemesh::fastmarch riemesh::refine riemesh::imaging
                          riemesh::warnings)
    target_compile_definitions(sample_${s} PRIVATE RIEMESH_SAMPLES_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    if(RIEMESH_TESTS)
      add_test(NAME sample_${s}_cpp COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:sample_${s}>
               -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/scratch_${s}_cpp "-DOUTPUTS=${_out_${s}_cpp}" -P ${_check})
      set_tests_properties(sample_${s}_cpp PROPERTIES LABELS samples)
    endif()
  endif()
  if(RIEMESH_TESTS AND TARGET riemesh_python AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${s}.py)
    add_test(NAME sample_${s}_py COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${RIEMESH_PYTHON_EXE};${CMAKE_CURRENT_SOURCE_DIR}/${s}.py"
             -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/scratch_${s}_py "-DOUTPUTS=${_out_${s}_py}" -P ${_check})
    set_tests_properties(sample_${s}_py PROPERTIES LABELS "samples;python" ENVIRONMENT "PYTHONPATH=${RIEMESH_PYTHON_DIR}")
  endif()
endforeach()
