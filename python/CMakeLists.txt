# The gdcbf Python module (pybind11): the exact engine, the theorem checks, the trainer and the tasks
# from numpy. The compiled part (_gdcbf) is built into <build>/python/gdcbf beside copies of the
# package's Python files, so that PYTHONPATH=<build>/python imports it from the build tree; `cmake
# --install` puts the package in lib/python3/dist-packages under the prefix (Debian's layout).
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)

# NO_EXTRAS: no link-time optimisation (a slow serial link for nothing measurable here); hidden
# symbols as pybind11 recommends are set below.
pybind11_add_module(gdcbf_python MODULE NO_EXTRAS
  src/module.cpp
  src/tabular_bindings.cpp
  src/neural_bindings.cpp
  src/envs_bindings.cpp)
set(GDCBF_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/gdcbf)
set_target_properties(gdcbf_python PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON OUTPUT_NAME _gdcbf LIBRARY_OUTPUT_DIRECTORY ${GDCBF_PYTHON_PACKAGE_DIR})
target_link_libraries(gdcbf_python PRIVATE gdcbf::tabular gdcbf::experiments gdcbf_train_options fmt::fmt gdcbf_warnings)
gdcbf_precompile(gdcbf_python <pybind11/pybind11.h> <pybind11/numpy.h> <pybind11/stl.h> <fmt/format.h>)

# The package's Python files, copied next to the module at build time.
set(GDCBF_PYTHON_SOURCES gdcbf/__init__.py gdcbf/envs.py)
foreach(file ${GDCBF_PYTHON_SOURCES})
  add_custom_command(TARGET gdcbf_python POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${file} ${CMAKE_CURRENT_BINARY_DIR}/${file})
endforeach()

set(GDCBF_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/gdcbf CACHE STRING
  "Where cmake --install puts the Python package, relative to the prefix")
install(TARGETS gdcbf_python LIBRARY DESTINATION ${GDCBF_PYTHON_INSTALL_DIR})
install(FILES ${GDCBF_PYTHON_SOURCES} DESTINATION ${GDCBF_PYTHON_INSTALL_DIR})

# The package's tests (pytest), against the command line on the same inputs.
if(GDCBF_BUILD_TESTS)
  add_test(NAME python_package COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_package PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};GDCBF_BINARY=$<TARGET_FILE:gdcbf>;PYTHONDONTWRITEBYTECODE=1")
endif()
