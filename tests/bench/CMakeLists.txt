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
