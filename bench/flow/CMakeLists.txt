talus_add_bench(bench_flow SOURCES bench_flow.cpp LIBS talus_flow)
# The studies behind docs/performance/flow.md: scaling (time and memory against unknowns) and convergence
# (error against unknowns and against solve time, mesh and graph). Writes CSV + PNG into the current folder.
add_executable(flow_study flow_study.cpp)
target_link_libraries(flow_study PRIVATE talus_flow talus_io)
