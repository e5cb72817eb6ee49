# The Python package eyecatch: build/<preset>/python/eyecatch (add build/<preset>/python to PYTHONPATH),
# installed to P/lib/python3/dist-packages/eyecatch. Debian's /usr/bin/python3 with pybind11-dev.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the interpreter the module is built for")
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 REQUIRED CONFIG)

set(_py_dir ${CMAKE_BINARY_DIR}/python/eyecatch)
# NO_EXTRAS: no LTO or strip step (the libraries are not LTO objects; a 2-core machine builds it).
pybind11_add_module(eyecatch_python MODULE NO_EXTRAS eyecatch_module.cc timeline_arrays.cc)
target_link_libraries(eyecatch_python PRIVATE eyecatch::sim eyecatch::flags)
# Glue around the optimised libraries: compiled at -O1 (cmake/EyecatchFlags.cmake).
eyecatch_fast_compile(eyecatch_python)
set_target_properties(eyecatch_python PROPERTIES OUTPUT_NAME _eyecatch LIBRARY_OUTPUT_DIRECTORY ${_py_dir})
# The package's Python files, copied next to the module (and again whenever they change).
set(EYECATCH_PYTHON_FILES eyecatch/__init__.py eyecatch/torch.py)
foreach(_f IN LISTS EYECATCH_PYTHON_FILES)
  get_filename_component(_name ${_f} NAME)
  configure_file(${_f} ${_py_dir}/${_name} COPYONLY)
endforeach()

set(EYECATCH_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE PATH "where the Python package goes under the prefix")
install(TARGETS eyecatch_python LIBRARY DESTINATION ${EYECATCH_PYTHON_INSTALL_DIR}/eyecatch)
install(FILES ${EYECATCH_PYTHON_FILES} DESTINATION ${EYECATCH_PYTHON_INSTALL_DIR}/eyecatch)
