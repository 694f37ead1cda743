# riemesh::imaging: image I/O, pictures for people, image metrics and approximations (OpenCV inside).
add_library(riemesh_imaging SHARED
  src/field_picture.cpp
  src/quality_picture.cpp
  src/image_io.cpp
  src/image_header.cpp
  src/image_values.cpp
  src/image_quality.cpp
  src/image_metric.cpp
  src/metric_picture.cpp
  src/pixel_map.cpp
  src/approximation.cpp
  src/render.cpp
  src/grid_mesh.cpp
  src/pixel_mesh.cpp
  src/pixel_fit.cpp
  src/pixel_relocate.cpp
  src/pixel_order.cpp
  src/data_dependent.cpp
  src/planar_delaunay.cpp
  src/image_approximation.cpp
  src/quality_stage.cpp
  src/decimate.cpp
  src/rmz_range_coder.cpp src/rmz_delaunay.cpp src/rmz_greedy.cpp src/rmz_relocate.cpp src/rmz_format.cpp src/rmz_codec.cpp
  src/terrain.cpp src/terrain_mesher.cpp src/terrain_decimate.cpp src/terrain_output.cpp
)
riemesh_library(riemesh_imaging imaging)
# cv::Mat is in the public headers; image codecs are not linked here (see codecs/codecs_plugin.cpp).
target_link_libraries(riemesh_imaging PUBLIC riemesh::core opencv_core
                      PRIVATE riemesh::refine opencv_imgproc ZLIB::ZLIB ${CMAKE_DL_LIBS} $<BUILD_INTERFACE:riemesh::warnings>
                              $<BUILD_INTERFACE:riemesh::core_internal>)

# Plain PNGs (8/16-bit grey, RGB, RGBA) are decoded and encoded with libpng directly, without the plugin.
find_package(PNG)
if(PNG_FOUND)
  target_sources(riemesh_imaging PRIVATE src/png_read.cpp src/png_write.cpp)
  target_link_libraries(riemesh_imaging PRIVATE PNG::PNG)
  target_compile_definitions(riemesh_imaging PRIVATE RIEMESH_HAVE_LIBPNG)
endif()

# The codecs plugin, loaded with dlopen on the first image read or write. It sits next to the
# riemesh_imaging library in the build tree and in the install tree; image_io.cpp looks there.
add_library(riemesh_codecs MODULE codecs/codecs_plugin.cpp)
set_target_properties(riemesh_codecs PROPERTIES PREFIX "" OUTPUT_NAME riemesh_codecs
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(riemesh_codecs PRIVATE opencv_core opencv_imgcodecs $<BUILD_INTERFACE:riemesh::warnings>)
# Whatever links riemesh_imaging gets the plugin built with it.
add_dependencies(riemesh_imaging riemesh_codecs)
install(TARGETS riemesh_codecs LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime)
