# SPDX-License-Identifier: GPL-3.0-or-later
# fix sorter/camera: a unit test of its centroid error, linked from the same library as the launcher,
# and scene tests through the real launcher (see check_camera.py for what each asserts).
sorter_add_catch_test(test_camera_units SOURCES test_centroid_error.cpp LIBS sorter_liggghts_plugin)

# Plays the tracker's side of the lock-step with the real exchange library; a test driver only.
add_executable(camera_test_responder camera_test_responder.cpp)
target_link_libraries(camera_test_responder PRIVATE sorter::exchange)
sorter_target_warnings(camera_test_responder)

set(_check ${SORTER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_camera.py)
set(_common --launcher ${SORTER_LIGGGHTS} --mpiexec ${MPIEXEC_EXECUTABLE}
            --responder $<TARGET_FILE:camera_test_responder>)

foreach(scene frames parallel noise clumps unfix timeout errors)
  add_test(NAME plugin.camera.${scene}
           COMMAND ${_check} ${scene} ${_common} --work ${CMAKE_CURRENT_BINARY_DIR}/${scene})
endforeach()
add_test(NAME plugin.camera.clumps_np2
         COMMAND ${_check} clumps --np 2 ${_common} --work ${CMAKE_CURRENT_BINARY_DIR}/clumps_np2)
foreach(np 1 2)
  add_test(NAME plugin.camera.lockstep_np${np}
           COMMAND ${_check} lockstep --np ${np} ${_common} --work ${CMAKE_CURRENT_BINARY_DIR}/lockstep_np${np})
endforeach()

add_test(NAME plugin.camera.example
         COMMAND ${_check} example ${_common} --example ${PROJECT_SOURCE_DIR}/liggghts-plugin/examples/camera
                 --work ${CMAKE_CURRENT_BINARY_DIR}/example)

get_property(_camera_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${_camera_tests} PROPERTIES LABELS "plugin;scene" TIMEOUT 120)
set_tests_properties(plugin.camera.parallel plugin.camera.noise plugin.camera.clumps_np2 plugin.camera.lockstep_np2
                     PROPERTIES PROCESSORS 2)
