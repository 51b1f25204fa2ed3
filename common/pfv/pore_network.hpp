// The pore network of the PFV method (Chareyre et al. 2012): the cells (pores)
// of the regular triangulation of the packing and the throats (facets) between
// them, with the geometry computed at the last remesh.
//
// File map of common/pfv/:
//   pore_network.hpp            this data: cells, throats, per-particle force slots
//   periodic_triangulation.*    CGAL regular triangulation, periodic images, plates
//   pore_geometry.*             volumes, power centres, throat areas, conductances
//   pore_network_builder.*      topology + geometry -> PoreNetwork
//   cholesky_factor.*           CHOLMOD supernodal Cholesky of an SPD matrix
//   elimination_order_carry.*   the factor's ordering carried from one mesh to the next
//   supernodal_solve.*          its forward/backward substitution, two subtrees side by side
//   pressure_solver.*           SI eq. 8 (backward Euler), Dirichlet cells, macroscopic gradient
//   fluid_forces.*              SI eq. 9: pressure and viscous drag per sphere, plate forces
//   viscous_shear.*             optional viscous shear force between neighbouring spheres
//   permeability.*              steady Darcy measurement of k_x, k_y, k_z
//   pfv_effect.*                the "pfv" Effect: remesh policy, sub-cycled solves, restart state
#pragma once

#include "core/scene.hpp"
#include "core/vec.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace gouge::pfv {

/// A vertex of the pore mesh: a particle, or one of its periodic images, or a plate.
struct MeshVertex {
  std::int32_t particle = 0; ///< >= 0 particle index; kBottomPlateIndex / kTopPlateIndex: a plate
  std::int16_t sx = 0;       ///< image shift along x, in cell lengths
  std::int16_t sz = 0;       ///< image shift along z, in cell lengths
  bool is_plate() const { return particle < 0; }
  /// kBottom or kTop; only for plate vertices.
  int plate() const { return particle == kBottomPlateIndex ? kBottom : kTop; }
  friend bool operator==(const MeshVertex&, const MeshVertex&) = default;
};

/// The cell across a facet: real cell `cell`, seen translated by (sx Lx, 0, sz Lz).
struct Neighbour {
  std::int32_t cell = -1;
  std::int16_t sx = 0;
  std::int16_t sz = 0;
};

/// Connectivity of the real cells (one per periodic family), as triangulated.
struct PoreTopology {
  std::vector<std::array<MeshVertex, 4>> cells;
  std::vector<std::array<Neighbour, 4>> neighbours; ///< across the facet opposite vertex j
  std::size_t inserted_points = 0;                  ///< spheres + images + 2 plates
  std::size_t hidden_particles =
      0;                   ///< particles with no vertex (hidden in the regular triangulation)
  double image_margin = 0; ///< m, images were inserted for spheres this close to a face
  std::size_t unmatched_facets = 0; ///< real-cell facets with no real neighbour (must be 0)
};

/// Where the vertices were when the geometry was computed.
struct MeshFrame {
  std::vector<Vec3> position;      ///< per particle, continuous (not wrapped) since the remesh
  std::vector<double> radius;      ///< per particle
  Vec3 cell_size = Vec3::Ones();   ///< periodic lengths (y unused)
  std::array<double, 2> plate_y{}; ///< y of the plate faces touching the sample
  Vec3 shift(std::int16_t sx, std::int16_t sz) const {
    return {sx * cell_size.x(), 0.0, sz * cell_size.z()};
  }
  Vec3 vertex_position(const MeshVertex& v) const {
    return position[v.particle] + shift(v.sx, v.sz);
  }
};

/// The frame of a scene's packing as it is now (positions as stored).
inline MeshFrame mesh_frame_of(const Scene& scene) {
  MeshFrame f;
  f.position = scene.particles.position;
  f.radius = scene.particles.radius;
  f.cell_size = scene.cell.size;
  f.plate_y = {scene.plates[kBottom].position.y(), scene.plates[kTop].position.y()};
  return f;
}

/// What YADE's conductance clamp (ConductanceClamp) did to the conductances below.
struct ConductanceClampRecord {
  double global_conductance = 0; ///< YADE's globalK, m^2 / (Pa s); 0 when the clamp is off
  std::size_t raised = 0;        ///< throats raised to min_ratio globalK
  std::size_t lowered = 0;       ///< throats lowered to max_ratio globalK
};

/// The pore network: one entry per real cell and per throat.
struct PoreNetwork {
  PoreTopology topology;
  MeshFrame frame;         ///< positions at the remesh, where the geometry below was computed
  double viscosity = 1e-3; ///< Pa s, of the conductances below
  ConductanceClampRecord clamp;

  // Per cell.
  std::vector<std::uint8_t> plate_mask; ///< bit k set: the cell has plate k as a vertex
  std::vector<Vec3> centre;             ///< power (weighted Voronoi) centre, m
  std::vector<double> region_volume;    ///< tetrahedron or prism above the plate, m^3
  std::vector<double> fluid_volume;     ///< V_f, floored, m^3
  std::vector<double> plate_area;       ///< area of the cell's plate face, m^2 (0 if none)
  std::vector<std::array<std::int32_t, 4>> cell_throat; ///< 2 t + side for the facet opposite j

  // Per throat: between cell_a and cell_b seen translated by shift (b's image).
  std::vector<std::array<std::int32_t, 2>> throat_cells;
  std::vector<std::array<std::int16_t, 2>> throat_shift;    ///< (sx, sz) of b's image seen from a
  std::vector<std::array<std::int32_t, 3>> throat_particle; ///< facet spheres (-1: a plate)
  std::vector<Vec3> throat_normal;                          ///< unit, from a towards b
  std::vector<double> throat_area;                          ///< facet area, m^2
  std::vector<double> throat_fluid_area;                    ///< A_f, m^2
  std::vector<double> throat_hydraulic_radius;              ///< R_h, m
  std::vector<double> throat_length; ///< L between power centres (floored), m
  std::vector<double> conductance;   ///< k = A_f R_h^2 / (2 mu L), m^3 / (Pa s), maybe clamped
  /// Per facet sphere: sphere section area r^2 theta / 2 (pressure part of SI eq. 9)
  /// and A_f times its share of the throat's solid surface (viscous drag part), m^2.
  std::vector<std::array<double, 3>> throat_section_area;
  std::vector<std::array<double, 3>> throat_drag_area;

  /// Per particle: the (throat, facet slot) pairs it takes force from, slot = 3 t + i.
  std::vector<std::int32_t> particle_slot_offset; ///< size N + 1
  std::vector<std::int32_t> particle_slot;
  /// The same slots as a linear map from pressure drops to forces: the slot's
  /// throat, and (s_i + d_i) n_t, m^2 (fixed between remeshes, like the geometry).
  std::vector<std::int32_t> particle_slot_throat;
  std::vector<Vec3> particle_slot_force;

  std::size_t cell_count() const { return topology.cells.size(); }
  std::size_t throat_count() const { return throat_cells.size(); }
  /// The cell across facet f of cell c (c itself across a plate facet, or when a small
  /// period makes a cell its own neighbour).
  std::size_t cell_across(std::size_t c, int f) const {
    const std::int32_t e = cell_throat[c][f];
    return static_cast<std::size_t>(throat_cells[e / 2][1 - (e & 1)]);
  }
  bool touches_plate(std::size_t cell, int plate) const { return (plate_mask[cell] >> plate) & 1u; }
};

} // namespace gouge::pfv
