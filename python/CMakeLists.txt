# The Python package `holotrack` in the build tree: build/python/holotrack/{__init__.py, _core*.so}.
# PYTHONPATH=<build>/python makes `import holotrack` work; tests/python runs under ctest with it.
# Debian's python3, whose packages (python3-numpy, python3-pytest) the set-up installs, unless told otherwise:
# a python3 earlier on PATH (a virtualenv, pyenv) may lack them.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 REQUIRED CONFIG)
set(HOLOTRACK_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the interpreter of the module and its tests")

set(HOLOTRACK_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
pybind11_add_module(holotrack_python bindings.cpp)
set_target_properties(holotrack_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${HOLOTRACK_PYTHON_DIR}/holotrack)
# The static library goes into a shared object: position-independent code, without the cost -fPIC has by default
# (GCC assumes any global function may be interposed and stops inlining across functions of one file).
set_target_properties(holotrack PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(holotrack PRIVATE -fno-semantic-interposition)
target_link_libraries(holotrack_python PRIVATE holotrack holotrack_warnings)
add_custom_command(TARGET holotrack_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/holotrack/__init__.py
    ${HOLOTRACK_PYTHON_DIR}/holotrack/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/holotrack/study.py
    ${HOLOTRACK_PYTHON_DIR}/holotrack/study.py)
# `holotrack study --scheduler` runs the Dask client of the package (holotrack/study.py) with this interpreter.
target_compile_definitions(holotrack_cli PRIVATE HOLOTRACK_STUDY_PYTHON="${Python3_EXECUTABLE}"
  HOLOTRACK_STUDY_PYTHONPATH="${HOLOTRACK_PYTHON_DIR}")
add_dependencies(holotrack_cli holotrack_python)

# Under the sanitizers the module cannot load into an uninstrumented python3 (the ASan runtime must come first).
if(HOLOTRACK_BUILD_TESTS AND NOT HOLOTRACK_SANITIZE)
  # -rs: each skip with its reason in the output, for .ci/skips.py.
  add_test(NAME python_tests
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
  set(python_test_environment PYTHONPATH=${HOLOTRACK_PYTHON_DIR} HOLOTRACK_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    HOLOTRACK_CLI=$<TARGET_FILE:holotrack_cli>)
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT "${python_test_environment}" TIMEOUT 900)
  # Robustness studies on a real Dask cluster on loopback (dask-scheduler + two dask-worker processes).
  add_test(NAME study_dask
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/study)
  set_tests_properties(study_dask PROPERTIES ENVIRONMENT "${python_test_environment}" TIMEOUT 900)
endif()
