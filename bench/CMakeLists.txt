# Google Benchmark programs; `./run bench` runs them all and records the tables in docs/bench/.
add_executable(core_bench core_bench.cpp)
target_link_libraries(core_bench PRIVATE rocklab_core benchmark::benchmark fmt::fmt)
rocklab_warnings(core_bench)
