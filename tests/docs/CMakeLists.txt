# SPDX-License-Identifier: GPL-3.0-or-later
# Every committed file cites only what the repository holds (docs pages, links, anchors), and
# the checker itself reports each kind of broken reference.
add_test(NAME docs_references
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check-references --root ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_references PROPERTIES LABELS "unit" ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
add_test(NAME docs_references_checker COMMAND /usr/bin/python3 -m unittest -v test_check_references
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(docs_references_checker PROPERTIES LABELS "unit" ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
