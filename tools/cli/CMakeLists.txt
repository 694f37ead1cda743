# The `riemesh` command line. One file per subcommand (cmd_*.cpp), registered in main.cpp.
add_executable(riemesh
  main.cpp
  stage.cpp
  suggest.cpp
  metric_spec.cpp
  outputs.cpp
  image_input.cpp
  cmd_check.cpp
  cmd_distance.cpp
  cmd_convert.cpp
  cmd_metric.cpp
  metric_design.cpp
  cmd_adapt.cpp
  cmd_image.cpp
  cmd_quality.cpp
  optimize_steps.cpp
  cmd_optimize.cpp
  cmd_domain.cpp
  cmd_sample.cpp
  cmd_terrain.cpp
  quality_json.cpp
)
target_link_libraries(riemesh PRIVATE riemesh::core riemesh::fastmarch riemesh::imaging riemesh::refine CLI11::CLI11 nlohmann_json::nlohmann_json riemesh::warnings)
# Installed as bin/riemesh, finding the libraries (and through them the codecs plugin) in lib/.
file(RELATIVE_PATH _lib_from_bin /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
set_target_properties(riemesh PROPERTIES INSTALL_RPATH "$ORIGIN/${_lib_from_bin}")
install(TARGETS riemesh RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
