talus_add_bench(bench_engine SOURCES bench_engine.cpp LIBS talus_engine)
# Speed against accuracy and the stability map (CSV + PNG); not a Google Benchmark: run it by hand.
add_executable(engine_accuracy accuracy.cpp)
target_link_libraries(engine_accuracy PRIVATE talus_engine talus_io)
# Bitwise fingerprint of a few runs (A/B of changes that must keep results); run it by hand.
add_executable(engine_state_check state_check.cpp)
target_link_libraries(engine_state_check PRIVATE talus_engine)
# Accuracy against cost of the normal-margin tolerance on cut masses (CSV + PNG); run it by hand.
add_executable(engine_margin_sweep margin_sweep.cpp)
target_link_libraries(engine_margin_sweep PRIVATE talus_engine talus_io)
# Diagnosis of one case relaxation (worst block and its sub-contacts); run it by hand.
add_executable(engine_case_probe case_probe.cpp)
target_link_libraries(engine_case_probe PRIVATE talus_app)
