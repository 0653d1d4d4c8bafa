# The Google Benchmark programs (option AFM_BUILD_BENCHMARKS; run them with scripts/bench.sh).
# BareCgal.cpp holds the bare CGAL baseline, so CGAL is compiled in one benchmark source only.
add_executable(afm_terrain_bench TerrainBench.cpp BareCgal.cpp)
target_link_libraries(afm_terrain_bench PRIVATE afm::terrain afm::core benchmark::benchmark afm_warnings)
target_link_libraries(afm_terrain_bench PRIVATE CGAL::CGAL)

# The simulator: the appendix A mission length flown as the lawnmower baseline.
add_executable(afm_sim_bench SimBench.cpp)
target_link_libraries(afm_sim_bench PRIVATE afm::sim afm::sweep afm::terrain benchmark::benchmark afm_warnings)
target_compile_definitions(afm_sim_bench PRIVATE AFM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Navigation-bias estimation over an 8 h 20 min dead-reckoning log at 10 Hz.
add_executable(afm_navcorrection_bench NavCorrectionBench.cpp)
target_link_libraries(afm_navcorrection_bench PRIVATE afm::analysis benchmark::benchmark afm_warnings)

# afm sweep: N eight-hour trench_finder missions with 1 and 2 workers (the budget: 1 000 on 2 cores in 3 min).
add_executable(afm_sweep_bench SweepBench.cpp)
target_link_libraries(afm_sweep_bench PRIVATE afm::sweep afm::terrain benchmark::benchmark afm_warnings)
target_compile_definitions(afm_sweep_bench PRIVATE AFM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
