#pragma once
//! Whether a truth TIN given to `afm metrics`, `afm plot` or `afm contour-compare` is the one
//! a run was simulated over: summary.json records the terrain's hash, CRS and origin.

#include <filesystem>
#include <optional>
#include <string>

#include "afm/io/RunDirectory.hpp"
#include "afm/terrain/Tin.hpp"

namespace afm::analysis {

//! How `tin` (read from `tinPath`) differs from the terrain recorded in `run`'s summary.json:
//! its CRS, then its origin, then its file hash (terrain.hash); nullopt when it matches. A
//! summary without a terrain hash is judged by CRS and origin alone; a run imported from a
//! vehicle log (afm import-log), flown over no TIN, by its CRS alone (a reference survey). The text completes the
//! sentence "the truth … is not the TIN the run was simulated over: …".
std::optional<std::string> truthMismatch(const io::RunDirectory& run, const std::filesystem::path& tinPath,
                                         const terrain::Tin& tin);

//! The same for a file of isobaths reconstructed from a run (`afm contour RUN_DIR` records
//! the run's terrain hash in its layer's description): nullopt when it matches or when the
//! file records no terrain hash.
std::optional<std::string> reconTruthMismatch(const std::string& reconSpec, const std::filesystem::path& tinPath);

//! The terrain hash `afm contour RUN_DIR` records in a layer description, or "" when none.
std::string terrainHashInDescription(const std::string& description);
//! The layer description `afm contour RUN_DIR` writes for a run over the terrain `hash`.
std::string describeRunTerrain(const std::string& runDir, const std::string& hash);

//! Refuses a mismatch: with `allowOther` false, throws afm::UsageError (exit 2) "--truth
//! 'PATH' is not the TIN the run RUN was simulated over: WHY; give that TIN, or
//! --allow-other-truth to use this one anyway"; with it true, returns that sentence (without
//! the advice) as a warning for standard error. Returns "" when `mismatch` is empty.
std::string refuseOtherTruth(const std::optional<std::string>& mismatch, const std::string& truthPath,
                             const std::string& runName, bool allowOther);

}  // namespace afm::analysis
