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
  src/envs_bindings.cpp
  src/certify_bindings.cpp)
set(GDCBF_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/gdcbf)
set_target_properties(gdcbf_python PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON OUTPUT_NAME _gdcbf LIBRARY_OUTPUT_DIRECTORY ${GDCBF_PYTHON_PACKAGE_DIR})
target_link_libraries(gdcbf_python PRIVATE gdcbf::tabular gdcbf::experiments fmt::fmt gdcbf_warnings)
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
  set(environment "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};GDCBF_BINARY=$<TARGET_FILE:gdcbf>;PYTHONDONTWRITEBYTECODE=1")
  # A sanitizer build (the debug preset): the module needs the sanitizers' runtimes, which must come
  # first in an interpreter that was not built with them; the interpreter's own allocations that live
  # to the end are not leaks of ours.
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
    target_link_options(gdcbf_python PRIVATE -fsanitize=address,undefined)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE ubsan OUTPUT_STRIP_TRAILING_WHITESPACE)
    string(APPEND environment ";LD_PRELOAD=${asan}:${ubsan};ASAN_OPTIONS=detect_leaks=0")
  endif()
  add_test(NAME python_package COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_package PROPERTIES ENVIRONMENT "${environment}" COST 135)  # long: start it early (tests/CMakeLists.txt)
  # The teaching examples run as written (a short training for the second).
  add_test(NAME example_python_safe_sets COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/safe_sets.py
           ${PROJECT_SOURCE_DIR}/examples/gridworld/rooms.map ${CMAKE_CURRENT_BINARY_DIR}/rooms-safe-sets.png)
  add_test(NAME example_python_train COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/train_from_dict.py 300
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example_python_safe_sets example_python_train PROPERTIES ENVIRONMENT "${environment}")
  set_tests_properties(example_python_safe_sets PROPERTIES PASS_REGULAR_EXPRESSION
    "smooth: 42 of 55 states learnt safe; exact 25; learnt safe but doomed 17.*additive: 54 of 55")
  set_tests_properties(example_python_train PROPERTIES PASS_REGULAR_EXPRESSION "Q_h <= 0 on [0-9.]+% of pairs")
  # The installed package (tests/'s consumer_install puts the project under consumer-prefix) imports
  # and solves outside the build tree.
  add_test(NAME python_installed COMMAND ${Python_EXECUTABLE} -c
           "import gdcbf, os; assert os.path.dirname(gdcbf.__file__).startswith(os.environ['PREFIX']); print(gdcbf.solve('gen:corridor:4'))"
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/tests)  # not here: the build tree's gdcbf/ would come first
  string(REPLACE "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "PYTHONPATH=${CMAKE_BINARY_DIR}/tests/consumer-prefix/${GDCBF_PYTHON_INSTALL_DIR}/.."
         installed_environment "${environment}")
  set_tests_properties(python_installed PROPERTIES FIXTURES_REQUIRED gdcbf_installed
    ENVIRONMENT "${installed_environment};PREFIX=${CMAKE_BINARY_DIR}/tests/consumer-prefix"
    PASS_REGULAR_EXPRESSION "converged after 2 sweeps")
endif()
