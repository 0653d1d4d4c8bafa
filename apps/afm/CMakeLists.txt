add_executable(afm
  main.cpp
  commands/Command.cpp
  commands/ContourCommand.cpp
  commands/ContourCompareCommand.cpp
  commands/CorrectNavCommand.cpp
  commands/ExportGeoTiffCommand.cpp
  commands/ExportVectorCommand.cpp
  commands/ImportCommand.cpp
  commands/ImportLogCommand.cpp
  commands/InfoCommand.cpp
  commands/MetricsCommand.cpp
  commands/PlotCommand.cpp
  commands/SimulateCommand.cpp
  commands/SweepCommand.cpp
  commands/SynthCommand.cpp)
target_include_directories(afm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(afm PRIVATE afm::sweep afm::sim afm::analysis afm::io afm::terrain afm::geo afm::core CLI11::CLI11 nlohmann_json::nlohmann_json afm_warnings)
target_link_libraries(afm PRIVATE afm::plot)
# --debug names the functions of its stack trace: they must be in the dynamic symbol table.
set_target_properties(afm PROPERTIES ENABLE_EXPORTS ON)
# The commands are compiled together, a few a translation unit: each includes CLI11 and the
# library headers, whose parsing dominated their compile time (about 10 s of CPU each).
set_target_properties(afm PROPERTIES UNITY_BUILD ${AFM_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)
