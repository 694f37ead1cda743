# Driver of the install_package test (see CMakeLists.txt beside this file). Arguments (-D):
# BUILD_DIR, SCRATCH, CONSUMER (source of the outside project), SAMPLES, VERSION, CXX, LIBDIR, CCACHE
# (may be empty), CONSUMER_FLAGS (compile and link flags of the outside project, e.g. the
# sanitizers; may be empty), PYTHON and PYTHON_DIR (empty when the Python module is not built).
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${SCRATCH})
set(prefix ${SCRATCH}/prefix)
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

foreach(f include/riemesh/core/domain.hpp include/riemesh/imaging/image_io.hpp bin/riemesh
          ${LIBDIR}/riemesh_codecs.so ${LIBDIR}/riemesh_cli_imaging.so ${LIBDIR}/cmake/riemesh/riemeshConfig.cmake
          ${LIBDIR}/cmake/riemesh/riemeshConfigVersion.cmake ${LIBDIR}/cmake/riemesh/riemeshTargets.cmake)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${prefix}/${f}")
  endif()
endforeach()
file(READ ${prefix}/${LIBDIR}/cmake/riemesh/riemeshTargets.cmake targets)
foreach(private warnings CGAL Boost ${BUILD_DIR})
  string(FIND "${targets}" "${private}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "the exported targets mention ${private}")
  endif()
endforeach()

set(launcher)
if(CCACHE)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${CCACHE})
endif()
run("configuring the outside project" ${CMAKE_COMMAND} -S ${CONSUMER} -B ${SCRATCH}/consumer
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX} ${launcher} -DCMAKE_PREFIX_PATH=${prefix}
    -DRIEMESH_EXPECTED_PREFIX=${prefix} -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON
    "-DCMAKE_CXX_FLAGS=${CONSUMER_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CONSUMER_FLAGS}")
run("building the outside project" ${CMAKE_COMMAND} --build ${SCRATCH}/consumer)
run("running the outside project" ${SCRATCH}/consumer/consumer ${SCRATCH})

run("installed riemesh --version" ${prefix}/bin/riemesh --version)
if(NOT run_output MATCHES "riemesh ${VERSION}")
  message(FATAL_ERROR "installed riemesh --version printed '${run_output}'")
endif()
# The installed binary finds its libraries and the codecs plugin in the prefix: it writes a picture.
run("installed riemesh domain --png" ${prefix}/bin/riemesh domain ${SAMPLES}/key.poly
    --min-angle 20 -o ${SCRATCH}/key.msh --png ${SCRATCH}/key.png)
if(NOT EXISTS ${SCRATCH}/key.png)
  message(FATAL_ERROR "installed riemesh domain wrote no picture")
endif()

if(PYTHON)
  set(code "import riemesh, numpy, sys
assert riemesh.__file__.startswith(sys.argv[1]), riemesh.__file__
a = numpy.arange(12 * 5, dtype=numpy.uint16).reshape(12, 5) * 1000
riemesh.write_image(sys.argv[2], a)
assert (riemesh.read_image(sys.argv[2]) == a).all()
print('installed python module', riemesh.__file__)")
  run("import riemesh (installed)" ${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${PYTHON_DIR}
      ${PYTHON} -c "${code}" ${prefix}/${PYTHON_DIR} ${SCRATCH}/py.png)
endif()
file(REMOVE_RECURSE ${SCRATCH})
