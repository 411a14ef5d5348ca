# SPDX-License-Identifier: GPL-3.0-or-later
# openfoam-case/: the export on analytic fields, and real OpenFOAM runs of the case.
# Python is Debian's (numpy, scipy, matplotlib); OpenFOAM v1912 from /usr/bin.
set(SORTER_PYTHON /usr/bin/python3)
set(openfoam_env "WM_PROJECT_DIR=/usr/share/openfoam")

add_test(NAME openfoam_export_analytic
         COMMAND ${SORTER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_export.py)
set_tests_properties(openfoam_export_analytic PROPERTIES LABELS "openfoam;unit" TIMEOUT 120
                     ENVIRONMENT "${openfoam_env}")

add_test(NAME openfoam_coarsen
         COMMAND ${SORTER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_coarsen.py)
set_tests_properties(openfoam_coarsen PROPERTIES LABELS "openfoam;unit" TIMEOUT 60)

# CI: the quick mesh on 2 ranks, converged (the export checks it) and within the stated
# tolerance of the committed (fine) field; see docs/openfoam-case.md for the measured error.
add_test(NAME openfoam_quick_case
         COMMAND ${SORTER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_case_run.py
                 --work ${CMAKE_CURRENT_BINARY_DIR}/quick-case --mesh quick --np 2
                 --l2-tolerance 0.10 --axis-tolerance 0.03)
set_tests_properties(openfoam_quick_case PROPERTIES LABELS "openfoam" TIMEOUT 600
                     ENVIRONMENT "${openfoam_env}")

# Long: the production mesh, serial as committed, must reproduce the committed field.
add_test(NAME openfoam_fine_case
         COMMAND ${SORTER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_case_run.py
                 --work ${CMAKE_CURRENT_BINARY_DIR}/fine-case --mesh fine --np 1
                 --l2-tolerance 1e-4 --axis-tolerance 1e-4)
set_tests_properties(openfoam_fine_case PROPERTIES LABELS "openfoam;long" TIMEOUT 7200
                     ENVIRONMENT "${openfoam_env}")
