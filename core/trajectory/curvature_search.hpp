#pragma once
// The fallback for a vehicle whose candidate paths all enter a lethal radius: a search of
// the plane for a flyable path (lines and arcs of radius >= R = v_max / psi_dot_max) that
// keeps clear of every lethal radius, stays in the field and reaches the target without an
// early pass through its capture radius. The result is a FlownPath like any candidate's, so
// coordination takes it as one more candidate.
//
// Method: hybrid A*. States are continuous (x, y, heading); the closed set is a lattice of
// square cells times heading bins, one state per lattice key. From a state the motion
// primitives are a straight step and left / right arcs of radius R and 2R, each long enough
// to leave its cell or change its heading bin, and each checked exactly (the grid's exact
// distance from the segment to every threat, the field's rectangle). From every expanded
// state it tries the analytic shot to the target (a turn of radius R, then straight), and
// accepts the first that is clear; the shot from the start is tried first (the direct path).
// The lattice path is then straightened: from each of its states, the farthest later state
// that a clear, cheaper turn-line-turn (Dubins CSC, radius R) reaches replaces the primitives
// between them. Consecutive collinear lines and arcs of one circle are merged, and the whole
// path is checked once more as a whole before it is returned.
//
// When the first lattice is exhausted, it is searched once more, seeded with every pose on it
// within 2R + 2 cells of the start that a clear turn-line-turn (Dubins CSC at R) reaches:
// with a turn radius near the threat spacing the primitives alone missed paths that a lattice
// of Dubins links finds. Only then come the finer lattices, which cost four times more each.
//
// Completeness: when the open list runs empty (report.exhausted) every lattice key reachable
// from the start through primitives (and those links) was expanded at that resolution, one
// continuous state per key. That is the claim, not more: a path that needs two different states within one key, or
// manoeuvres finer than the primitives, can be missed (finer cells find more of them, which is
// what `refinements` are for).
#include <cstddef>
#include <functional>
#include <limits>
#include <string>

#include "core/model/geometry.hpp"
#include "core/trajectory/flown_path.hpp"
#include "core/trajectory/segment_exposure_cache.hpp"

namespace cti {

// The expansion budget of a search whose max_expansions is 0 (automatic).
inline constexpr std::size_t kAutomaticSearchExpansions = 300000;

struct CurvatureSearchOptions {
  double radius = 0.0;            // m: smallest turn radius R (v_max / psi_dot_max); every arc has this radius or more
  double clearance_margin = 0.0;  // m: the path keeps this far outside every lethal radius (0: only forbids entering)
  // m: lattice cell; 0 = automatic: half the typical free gap between threats,
  // (a - 2 (mean lethal radius + margin)) / 2 with a = sqrt(area / threats) the mean spacing
  // over the searched region (at least a / 16), at most 1/16 of the region's diagonal, and
  // never so fine that the first lattice holds more than max_lattice_states (cells x
  // headings; refinements go finer, bounded by max_expansions). The turn radius does not
  // enter: a small R turns within a cell, and a large R cannot use a finer cell than the gaps need.
  double cell = 0.0;
  int headings = 16;              // heading bins (>= 4)
  int refinements = 2;            // when the lattice is exhausted without a path, halve the cell and search again, this many times
  double w_L = 1.0, w_T = 0.0;    // the search ranks paths by w_L * length + w_T * exposure (SegmentExposureCache)
  // The exposures the search ranks by may leave out far threats to this share of a value
  // (a private cache with this tail_tol; 0: the caller's cache). With every threat summed,
  // each primitive costs a pass over the whole field: on 2,000 threats at w_T ~ 1 that made
  // searches of 1-8 s; the returned path's exposure is always the caller's cache's.
  double ranking_tail_tol = 0.1;
  double capture_radius = 0.0;    // the path must not pass within this of the target before its end (remaining_at_first_capture)
  bool keep_in_field = true;      // every segment inside the field rectangle; false: inside the field's box
                                  // with the start and target, grown by 2 R + 10% of its diagonal
  std::size_t max_expansions = 0; // over all resolutions; 0: automatic (300,000: about 1-2 s on 2,000 threats); past it the search stops
  std::size_t max_lattice_states = 400000;  // bound on an automatic cell's finest lattice (see cell)
  // m: the path's length must lie in [min_length, max_length] (0 and infinity: any length).
  // With a window the lattice keys carry the length too (bins of 1.5 cells), the open list
  // ranks states by how far their straight way on falls short of min_length (then by cost),
  // and a found
  // path is returned as the lattice flew it where straightening would make it too short:
  // a vehicle that must arrive later than its shortest path allows gets a longer one.
  double min_length = 0.0;
  double max_length = std::numeric_limits<double>::infinity();
  std::function<void()> interrupt;  // called every 256 expansions; an exception it throws ends the search (and propagates)

  bool IsValid(std::string* why) const;  // names the wrong value
};

struct CurvatureSearchReport {
  bool found = false;
  bool exhausted = false;   // every reachable lattice key was expanded at the finest resolution tried: "no path" is then a claim at that resolution
  double exhausted_cell = 0.0;  // finest cell whose lattice was exhausted (0: none), also when a finer one then ran out of budget
  std::size_t expansions = 0;  // over every resolution searched
  double cell = 0.0;        // finest cell searched, m
  int headings = 0;
  double radius = 0.0;      // turn radius R, m
  int searches = 0;         // lattices searched (the first, the first seeded with the start's links, then each refinement used)
  double ms = 0.0;          // wall time of the whole call
  std::string resolution() const;  // e.g. "cells of 2.5 m, 16 headings, turn radius 7.5 m"
};

struct CurvatureSearchResult {
  FlownPath path;           // when found: flyable, clearance >= margin, inside the field (keep_in_field)
  CurvatureSearchReport report;
};

// Throws std::invalid_argument for invalid options or non-finite inputs. "No path" is not an
// error: found is false, and path.message says why (no geometry then, flyable = false).
CurvatureSearchResult search_curvature_bounded_path(const Vec2& start, double start_heading, const Vec2& target,
                                                    const Rect& field, SegmentExposureCache& cache,
                                                    const CurvatureSearchOptions& options);

// A circle a path is to join tangentially, turning the circle's way: a loiter circle the
// vehicle can then fly as often as its timing needs.
struct TangentGoal {
  Vec2 centre = Vec2::Zero();
  double radius = 0.0;  // >= the search's turn radius
  double side = 1.0;    // +1: flown counter-clockwise (centre to the left), -1: clockwise
};

// The same search to a circle instead of a point: the path ends where it touches the circle,
// heading along it (its last segment is the line tangent to it). `target` is the vehicle's
// target, which the path must not pass within options.capture_radius of.
CurvatureSearchResult search_curvature_bounded_path_to_circle(const Vec2& start, double start_heading,
                                                              const TangentGoal& goal, const Vec2& target,
                                                              const Rect& field, SegmentExposureCache& cache,
                                                              const CurvatureSearchOptions& options);

}  // namespace cti
