#pragma once
//! Choosing the next waypoint among the candidate cells (thesis §3.7.2, figures
//! 3-17..3-19 and A-1, eq. 4.1): a heading-independent lookup table (LOOKUP), a
//! heading-relative table (DIRECTIONAL) or a cost function (COST). Positions are the local
//! frame (north, east, metres), heading ψ clockwise from north (rad). Offsets are
//! (dRow, dCol) in cells: dRow > 0 is north, dCol > 0 is east.

#include <array>
#include <optional>
#include <string_view>

#include "afm/mapping/Candidates.hpp"
#include "afm/mapping/GridMaps.hpp"

namespace afm::mapping {

//! Waypoint search method (mission key waypoint_method).
enum class RankMethod { Lookup, Directional, Cost };

//! Parses "lookup", "directional", "cost"; throws afm::UsageError otherwise.
RankMethod parseRankMethod(std::string_view name);
//! The name parseRankMethod accepts for m.
const char* rankMethodName(RankMethod m);

//! A cell offset: dRow northward, dCol eastward.
struct CellOffset {
  int dRow = 0;
  int dCol = 0;
  friend bool operator==(const CellOffset&, const CellOffset&) = default;
};

//! The omnidirectional lookup table of figure 3-18, the ranks of the 5×5 block around
//! the vehicle's cell X (top row = north):
//!     15 23 10 18 14
//!     19  7  2  6 22
//!     12  4  X  3 11
//!     24  8  1  5 17
//!     16 20  9 21 13
//! as offsets in rank order (element 0 = rank 1 = the cell south of X).
inline constexpr std::array<CellOffset, 24> kLookupTable{{
    {-1, 0}, {1, 0}, {0, 1},  {0, -1},  {-1, 1}, {1, 1}, {1, -1}, {-1, -1},  // ranks 1–8
    {-2, 0}, {2, 0}, {0, 2},  {0, -2},  {-2, 2}, {2, 2}, {2, -2}, {-2, -2},  // ranks 9–16
    {-1, 2}, {2, 1}, {1, -2}, {-2, -1}, {-2, 1}, {1, 2}, {2, -1}, {-1, -2},  // ranks 17–24
}};

//! The directional table for heading north (ψ = 0), rank order:
//!  radius 1: ahead (1,0); ahead-right (1,1); ahead-left (1,−1); right (0,1); left (0,−1);
//!            behind-right (−1,1); behind-left (−1,−1); behind (−1,0);
//!  radius 2: ahead (2,0); (2,1); (2,−1); (2,2); (2,−2); (1,2); (1,−2); (0,2); (0,−2);
//!            (−1,2); (−1,−2); (−2,2); (−2,−2); (−2,1); (−2,−1); behind (−2,0)
//! i.e. ring by ring, by increasing angle off the bow, right (starboard) before left.
//! As ranks in the 5×5 block (top row = ahead):
//!     13  11   9  10  12
//!     15   3   1   2  14
//!     17   5   X   4  16
//!     19   7   8   6  18
//!     21  23  24  22  20
inline constexpr std::array<CellOffset, 24> kDirectionalNorthTable{{
    {1, 0},  {1, 1}, {1, -1}, {0, 1}, {0, -1}, {-1, 1}, {-1, -1}, {-1, 0}, {2, 0},   {2, 1},  {2, -1},  {2, 2},
    {2, -2}, {1, 2}, {1, -2}, {0, 2}, {0, -2}, {-1, 2}, {-1, -2}, {-2, 2}, {-2, -2}, {-2, 1}, {-2, -1}, {-2, 0},
}};

//! The heading octant k = round(wrapTwoPi(ψ) / 45°) mod 8 (0 = N, 1 = NE, 2 = E, …, 7 =
//! NW; exact half-way headings such as 22.5° round up, to the next octant clockwise).
int headingOctant(double headingRad);

//! Rotates an offset clockwise by k·45° about the centre cell by walking its Chebyshev
//! ring: the ring of radius r = max(|dRow|,|dCol|) has 8r cells and one octant is r steps
//! along it, clockwise. For r = 1 this is the exact 45° rotation of the 8 neighbours; for
//! r = 2 (north, 2) goes to (2, 2) at k = 1, (0, 2) at k = 2, and (2, 1) to (1, 2) at k = 1.
CellOffset rotateOffset(CellOffset o, int octant);

//! kDirectionalNorthTable with every offset rotated by headingOctant(headingRad): element 0
//! is the cell straight ahead at the heading quantised to 45°.
std::array<CellOffset, 24> directionalTable(double headingRad);

//! The candidate to go to next, nullopt when `candidates` is empty. The vehicle is at
//! (north, east) m with heading headingRad; its cell is maps.spec().cellAtUnbounded(north,
//! east) (so it may lie outside the grid).
//!  - Lookup: the first offset of kLookupTable, relative to the vehicle's cell, that is a
//!    candidate.
//!  - Directional: the same with directionalTable(headingRad).
//!    For both, when none of the 24 cells is a candidate: the candidate whose centre is
//!    nearest the centre of the vehicle's cell (Euclidean), ties to the first row-major.
//!  - Cost: the candidate minimising W = α·d² + β·|Δψ| with α = costAlpha (1/m²), β =
//!    costBeta (1/rad), d the distance (m) from (north, east) to the cell centre and |Δψ|
//!    ∈ [0, π] the turn from headingRad to the bearing of that centre (0 if d = 0); ties
//!    to the first row-major.
//! Cost is O(n) in the candidates; the tables O(24 + n) at worst.
std::optional<Cell> chooseCandidate(const CandidateSet& candidates, const GridMaps& maps, RankMethod method,
                                    double north, double east, double headingRad, double costAlpha, double costBeta);

//! The nearest-candidate fallback on its own: the candidate whose centre is nearest the
//! centre of `from` (ties row-major); nullopt when empty.
std::optional<Cell> nearestCandidate(const CandidateSet& candidates, const GridMaps& maps, Cell from);

}  // namespace afm::mapping
