# SPDX-License-Identifier: GPL-3.0-or-later
# Benchmark (a program, not a test): see docs/benchmarks.md, section "Drag update". The drag law
# is plain numbers, so the program compiles it in and needs no LIGGGHTS.
add_executable(sorter-bench-drag bench_drag.cpp ../../src/drag_law.cpp)
target_include_directories(sorter-bench-drag PRIVATE ../../src ${PROJECT_SOURCE_DIR}/tests/plugin/nozzlebar)
sorter_target_warnings(sorter-bench-drag)
