# holotrack as other projects use it (tests/package/package_test.py): the CMake package installed into a fresh
# prefix, a downstream project (examples/cpp) and every public header built against that prefix alone, and the
# Python package pip-installed into a fresh venv. Not under the sanitizers: the installed static library carries
# ASan's instrumentation but not its link flags, and the module cannot load into an uninstrumented python3.
set(HOLOTRACK_PACKAGE_WORK ${PROJECT_BINARY_DIR}/package-test)
set(HOLOTRACK_PACKAGE_ARGS --source ${PROJECT_SOURCE_DIR} --build ${PROJECT_BINARY_DIR} --work ${HOLOTRACK_PACKAGE_WORK}
    --cmake ${CMAKE_COMMAND} --cli $<TARGET_FILE:holotrack_cli> --python ${HOLOTRACK_PYTHON_EXECUTABLE})
set(HOLOTRACK_PACKAGE_TEST ${HOLOTRACK_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/package_test.py)

add_test(NAME package_install COMMAND ${HOLOTRACK_PACKAGE_TEST} install ${HOLOTRACK_PACKAGE_ARGS})
set_tests_properties(package_install PROPERTIES FIXTURES_SETUP holotrack_installed TIMEOUT 300)
foreach(mode downstream headers)
  add_test(NAME package_${mode} COMMAND ${HOLOTRACK_PACKAGE_TEST} ${mode} ${HOLOTRACK_PACKAGE_ARGS})
  set_tests_properties(package_${mode} PROPERTIES FIXTURES_REQUIRED holotrack_installed TIMEOUT 900 COST 120)
endforeach()
add_test(NAME package_python_venv COMMAND ${HOLOTRACK_PACKAGE_TEST} venv ${HOLOTRACK_PACKAGE_ARGS})
set_tests_properties(package_python_venv PROPERTIES TIMEOUT 900)
# catkin_make of a workspace holding this repository, when Debian's catkin and roslaunch are there (the ROS
# nodes' packages, scripts/debian-packages.txt).
find_program(HOLOTRACK_CATKIN_MAKE catkin_make)
find_program(HOLOTRACK_ROSLAUNCH roslaunch)
if(TARGET holotrack_ros AND HOLOTRACK_CATKIN_MAKE AND HOLOTRACK_ROSLAUNCH)
  add_test(NAME package_catkin_workspace COMMAND ${HOLOTRACK_PACKAGE_TEST} catkin ${HOLOTRACK_PACKAGE_ARGS})
  # COST: ctest -j starts the costliest tests first (about 280 s and 120 s in CI), so they overlap the suite
  # instead of being its last minutes.
  set_tests_properties(package_catkin_workspace PROPERTIES TIMEOUT 1800 COST 280)
elseif(TARGET holotrack_ros)
  message(WARNING "ROS nodes built but catkin_make or roslaunch not found: no catkin workspace test")
endif()
