#pragma once
// The road graph: the Voronoi diagram of the known threats clipped to the field (shared by
// all vehicles; edges through a lethal disc repaired with detours around it, or dropped), plus
// each vehicle's start and target joined to their m nearest graph
// vertices and to each other by a direct edge. Stored as a Boost.Graph adjacency list that
// only the graph stage sees (road_graph_boost.hpp, not installed); CGAL stays inside
// road_graph.cpp.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "core/threats/exposure.hpp"
#include "core/model/deadline.hpp"
#include "core/model/geometry.hpp"
#include "core/model/scenario.hpp"

namespace cti {

enum class VertexKind { Voronoi, Start, Target };

struct RoadVertex {
  Vec2 position = Vec2::Zero();
  VertexKind kind = VertexKind::Voronoi;
  int vehicle = -1;  // owning vehicle index for Start/Target vertices
};

struct RoadEdge {
  double length = 0.0;
  double exposure = 0.0;
  double weight = 0.0;     // w_L L + w_T E + w_F L: the cost of the edge flown at v_ref
  double clearance = 0.0;  // min over threats of (distance to segment - lethal radius)
  bool direct = false;     // the start-target fallback edge
};

using RoadVertexId = std::size_t;  // vertices are numbered 0 .. vertex_count() - 1

// One edge with its end vertices, as listed by RoadGraph::edges().
struct RoadGraphEdge {
  RoadVertexId u = 0;
  RoadVertexId v = 0;
  RoadEdge edge;
};

struct RoadGraphStorage;  // the Boost.Graph adjacency list (road_graph_boost.hpp)

// Per-edge cost terms, fixed for one graph.
struct EdgeCostModel {
  double w_L = 0.0;
  double w_T = 1.0;
  double w_F = 0.0;
  ExposureOptions exposure;
  double distance_floor = 1e-3;

  double weight(double length, double exposure) const {
    return (w_L + w_F) * length + w_T * exposure;
  }
  static EdgeCostModel from(const Scenario& s);
};

struct VehicleAttachment {
  RoadVertexId start = 0;
  RoadVertexId target = 0;
};

struct RoadGraphStats {
  size_t threats = 0;          // distinct sites given to the triangulation
  size_t voronoi_vertices = 0; // inside the field, after clipping (boundary points included)
  size_t voronoi_edges = 0;
  size_t boundary_edges = 0;   // edges along the field border (RoadGraphOptions)
  size_t repaired_edges = 0;   // edges through a lethal disc replaced by a detour around it
  double build_ms = 0.0;       // CGAL + clipping + edge costing
};

struct RoadGraphOptions {
  // Join consecutive boundary vertices (and the four field corners) along the field border,
  // so that the pieces of a clipped diagram are connected. Only when the clipped diagram
  // reaches the border at all: with no threats the graph stays empty.
  bool join_boundary = true;
  // Replace a Voronoi edge that passes through a lethal disc larger than its sites' smaller
  // one (unequal lethal radii), where it can, by a detour around the disc (either side, each
  // clear of every lethal radius and inside the field); off, such edges are dropped, as in the
  // paper's graph (the default: on random missions with unequal radii the repaired graph's
  // k best made 28 of 153 plans dearer and 11 cheaper, results/road_graph_repair). With equal
  // lethal radii both graphs are the same.
  bool repair_edges = false;
  // Polled between the build's phases and while edges are costed (null: no budget).
  const Deadline* deadline = nullptr;
};

class RoadGraph {
 public:
  RoadGraph();
  ~RoadGraph();
  RoadGraph(const RoadGraph& other);
  RoadGraph(RoadGraph&& other) noexcept;
  RoadGraph& operator=(const RoadGraph& other);
  RoadGraph& operator=(RoadGraph&& other) noexcept;

  // Builds the threat-only part: Voronoi vertices inside the field, Voronoi edges, rays and
  // lines clipped to the field boundary. Works with no, one, two, collinear or duplicate
  // threats (the diagram may then have no vertices at all). Edges whose clearance is negative
  // are repaired (RoadGraphOptions::repair_edges) or dropped, then vertices no edge reaches
  // are dropped. Reproducible bit for bit.
  static RoadGraph build(const Rect& field, const std::vector<Threat>& known_threats,
                         const EdgeCostModel& cost);
  static RoadGraph build(const Rect& field, const std::vector<Threat>& known_threats,
                         const EdgeCostModel& cost, const RoadGraphOptions& options);

  // Adds a vehicle's start and target, joined to their m nearest graph vertices (edges that
  // cross a lethal radius are skipped while others exist) and to each other directly.
  VehicleAttachment attach(int vehicle, const Vec2& start, const Vec2& target, int m);

  size_t vertex_count() const;
  size_t edge_count() const;
  const RoadVertex& vertex(RoadVertexId v) const;
  // Every edge once, in the order they were added.
  std::vector<RoadGraphEdge> edges() const;
  const Rect& field() const { return field_; }
  const ThreatField& threat_field() const { return threat_field_; }
  const std::vector<Threat>& known_threats() const { return threats_; }
  const EdgeCostModel& cost_model() const { return cost_; }
  const RoadGraphStats& stats() const { return stats_; }
  const std::vector<VehicleAttachment>& attachments() const { return attachments_; }
  // Number of vertices belonging to the shared threat part (they come first).
  size_t shared_vertex_count() const { return shared_vertices_; }

  // True if vertex v may be used by vehicle i (shared vertices, or its own start/target).
  bool usable_by(RoadVertexId v, int vehicle) const {
    const RoadVertex& rv = vertex(v);
    return rv.kind == VertexKind::Voronoi || rv.vehicle == vehicle;
  }

  // Adds an edge with its length, exposure, weight and clearance computed.
  void add_costed_edge(RoadVertexId u, RoadVertexId v, bool direct = false);

 private:
  friend const struct RoadGraphStorage& storage_of(const RoadGraph& g);
  std::unique_ptr<RoadGraphStorage> g_;
  Rect field_;
  std::vector<Threat> threats_;
  ThreatField threat_field_;
  EdgeCostModel cost_;
  RoadGraphStats stats_;
  std::vector<VehicleAttachment> attachments_;
  size_t shared_vertices_ = 0;
};

}  // namespace cti
