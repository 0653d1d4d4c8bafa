afm_module(mapping
  SOURCES
    src/Candidates.cpp
    src/Detector.cpp
    src/GridMaps.cpp
    src/LevelCrossings.cpp
    src/PingMapper.cpp
    src/Ranking.cpp
    src/Unmapped.cpp
  PUBLIC_DEPS afm::core)
