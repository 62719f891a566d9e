# The Python module `sloshdock`: a C++ core `_sloshdock` (pybind11) over the task, eval and rl
# libraries, and a thin pure-Python package around it (python/sloshdock/*.py: make, the spaces,
# the vector environment). The package is assembled in build/python/sloshdock, so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import sloshdock"
# works from the source folder (Debian's interpreter: the one with numpy).
file(GLOB sloshdock_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
pybind11_add_module(_sloshdock MODULE ${sloshdock_python_sources})
target_link_libraries(_sloshdock PRIVATE sloshdock::eval)
# The shipped data (models/, configs/) of a build tree: the default of SLOSHDOCK_DATA_DIR.
target_compile_definitions(_sloshdock PRIVATE SLOSHDOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set(sloshdock_python_package ${CMAKE_CURRENT_BINARY_DIR}/sloshdock)
set_target_properties(_sloshdock PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${sloshdock_python_package})
# The pure-Python files, copied beside the extension (re-copied when they change).
file(GLOB sloshdock_python_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sloshdock/*.py)
foreach(file ${sloshdock_python_files})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${sloshdock_python_package}/${name} COPYONLY)
endforeach()
# `cmake --install build` puts the package into the interpreter's site-packages for local
# installs (Debian: /usr/local/lib/python3.11/dist-packages, not dpkg's /usr/lib/python3).
if(NOT SLOSHDOCK_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(SLOSHDOCK_PYTHON_INSTALL_DIR ${platlib} CACHE PATH "Where `cmake --install` puts the Python package")
endif()
install(TARGETS _sloshdock LIBRARY DESTINATION ${SLOSHDOCK_PYTHON_INSTALL_DIR}/sloshdock)
install(FILES ${sloshdock_python_files} DESTINATION ${SLOSHDOCK_PYTHON_INSTALL_DIR}/sloshdock)
