# The `riemesh` command line. One file per subcommand (cmd_*.cpp). The executable holds the
# commands that need no OpenCV; the image commands and the pictures live in the module
# riemesh_cli_imaging.so, loaded only when needed (imaging_plugin.hpp).

# Code both halves use, linked into each.
add_library(riemesh_cli_common STATIC
  stage.cpp
  suggest.cpp
  metric_spec.cpp
  outputs.cpp
  batch.cpp
  metric_design.cpp
  optimize_steps.cpp
  quality_json.cpp
)
set_target_properties(riemesh_cli_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(riemesh_cli_common PUBLIC riemesh::core riemesh::fastmarch riemesh::refine CLI11::CLI11
                      nlohmann_json::nlohmann_json PRIVATE riemesh::warnings)

file(RELATIVE_PATH _lib_from_bin /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})

add_executable(riemesh
  main.cpp
  imaging_plugin.cpp
  cmd_check.cpp
  cmd_distance.cpp
  cmd_convert.cpp
  cmd_quality.cpp
  cmd_optimize.cpp
  cmd_domain.cpp
  cmd_sample.cpp
  cmd_adapt.cpp
)
# The picture option structs only (picture_options.hpp): the executable never links OpenCV.
target_include_directories(riemesh PRIVATE ${PROJECT_SOURCE_DIR}/imaging/include)
target_compile_definitions(riemesh PRIVATE RIEMESH_CLI_LIB_FROM_BIN="${_lib_from_bin}")
target_link_libraries(riemesh PRIVATE riemesh_cli_common ${CMAKE_DL_LIBS} riemesh::warnings)
# Installed as bin/riemesh, finding the libraries and the imaging module in lib/.
set_target_properties(riemesh PROPERTIES INSTALL_RPATH "$ORIGIN/${_lib_from_bin}")
install(TARGETS riemesh RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)

add_library(riemesh_cli_imaging MODULE
  imaging_commands.cpp
  image_input.cpp
  cmd_metric.cpp
  cmd_image.cpp
  cmd_terrain.cpp
  cmd_codec.cpp
)
set_target_properties(riemesh_cli_imaging PROPERTIES PREFIX "" OUTPUT_NAME riemesh_cli_imaging
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON INSTALL_RPATH "$ORIGIN")
target_link_libraries(riemesh_cli_imaging PRIVATE riemesh_cli_common riemesh::imaging riemesh::warnings)
# Building the command line builds both halves.
add_dependencies(riemesh riemesh_cli_imaging)
install(TARGETS riemesh_cli_imaging LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime)
