# Google Benchmark of steplab's QP solvers: Maros–Meszaros small problems
# (tests/data) and random QPs; run with --benchmark_format=json.
add_executable(bench_qp bench_qp.cc)
target_link_libraries(bench_qp PRIVATE steplab::qp steplab::mat_io benchmark::benchmark benchmark::benchmark_main)
target_include_directories(bench_qp PRIVATE ${PROJECT_SOURCE_DIR}/tests/qp)
target_compile_options(bench_qp PRIVATE ${STEPLAB_WARNINGS})
target_compile_definitions(bench_qp PRIVATE STEPLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
