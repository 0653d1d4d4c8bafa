#pragma once
#include <string>

#include "Command.hpp"

namespace afm::cli {

//! afm export-geotiff: one map layer of a run, or a TIN rasterised, as a GeoTIFF.
class ExportGeoTiffCommand final : public Command {
 public:
  [[nodiscard]] const char* name() const override { return "export-geotiff"; }
  [[nodiscard]] const char* description() const override {
    return "Write a map layer of a run, or a TIN's depths, as a GeoTIFF";
  }
  void setup(CLI::App& app) override;
  int run() override;

 private:
  std::string input_;
  std::string output_;
  std::string layer_;
  double cellSizeM_ = 0;
  CLI::Option* cellSizeOption_ = nullptr;
  bool cog_ = false;
};

}  // namespace afm::cli
