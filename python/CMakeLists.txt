# The Python binding: the ffr._core extension (module.cpp, policy.cpp) beside the ffr package
# (ffr/__init__.py), both in <build>/python/ffr, so PYTHONPATH=<build>/python imports it.
# NO_EXTRAS: no link-time optimisation (its link-time warnings would escape -Werror) and no stripping.
pybind11_add_module(ffr_python NO_EXTRAS module.cpp policy.cpp)
set_target_properties(ffr_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/ffr)
target_link_libraries(ffr_python PRIVATE ffr_learn ffr_render)
ffr_project_target(ffr_python)
ffr_use_torch_pch(ffr_python)
# The extension is a shared object, so the static libraries it links are built position-independent.
set_target_properties(ffr_core ffr_env ffr_learn ffr_render PROPERTIES POSITION_INDEPENDENT_CODE ON)
configure_file(ffr/__init__.py ${CMAKE_BINARY_DIR}/python/ffr/__init__.py COPYONLY)

