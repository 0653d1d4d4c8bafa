# Ground truth and run metrics of a simulated mapping mission.
afm_module(analysis
  SOURCES
    src/ContourCompare.cpp
    src/ContourFiles.cpp
    src/ContourRecon.cpp
    src/LogImport.cpp
    src/Metrics.cpp
    src/NavCorrection.cpp
    src/RunEvaluation.cpp
    src/RunJudge.cpp
    src/RunNavCorrection.cpp
    src/RunProducts.cpp
    src/TruthCells.cpp
    src/TruthCheck.cpp
    src/ZoneContour.cpp
  PUBLIC_DEPS afm::core afm::geo afm::terrain afm::mapping afm::io afm::mission nlohmann_json::nlohmann_json
  PRIVATE_DEPS Eigen3::Eigen Ceres::ceres)
