riemesh_test(imaging_field_picture_test field_picture_test.cpp LIBS riemesh::imaging opencv_imgproc)
riemesh_test(imaging_image_io_test image_io_test.cpp LIBS riemesh::imaging opencv_imgcodecs)
