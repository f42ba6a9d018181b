#pragma once
// A snapshot as VTK data sets: grains (points with per-grain arrays, including contact counts)
// and the contact network (one line per contact). The same data sets are written to the run
// folder's vtk/ series and rendered, so pictures and ParaView show the same numbers.
#include <cstdint>
#include <vector>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include "measure/snapshot.hpp"

class vtkDataObject;

namespace chute {

// Sliding state of a grain, the categorical colouring of pictures (array "sliding_state").
enum SlidingState : std::uint8_t {
  kStateBase = 0,      // a fixed base grain
  kStateNoContact = 1, // no contact
  kStateSticking = 2,  // contacts, none sliding
  kStateSliding = 3,   // at least one sliding contact
};

// What a frame was (field data of both data sets; "TimeValue" is ParaView's time).
struct FrameMeta {
  double time = 0, theta_deg = 0, mu = 0, k_n = 0, h_nominal = 0;
  double lx = 0, ly = 0, z_base = 0;
  std::int64_t step = 0;
};

// Per grain (by index): contacts and sliding contacts.
struct ContactCounts {
  std::vector<std::int32_t> coordination, sliding;
};
ContactCounts count_contacts(std::size_t n_grains, const std::vector<ContactRecord>& contacts);

FrameMeta frame_meta(const Snapshot& s, double h_nominal);
FrameMeta read_frame_meta(vtkDataObject* d);  // zeros for what is missing

// Grains in id order: points = centres; point arrays id, radius, velocity, angular_velocity,
// coordination, sliding_contacts, sliding_fraction, fixed, sliding_state. Contact counts are
// zero when the snapshot carries no contacts.
vtkSmartPointer<vtkUnstructuredGrid> grains_dataset(const Snapshot& s, double h_nominal);

// One line cell per contact from the centre of i to the centre of the periodic image of j
// nearest i (x_j + (sx lx, sy ly, 0)): a contact across a periodic boundary is drawn whole and
// leaves the box by less than a diameter. Cell arrays normal_force, tangential_force (|F_t|),
// mobilized_friction (|F_t| / (mu |F_n|), 0 when mu F_n = 0), sliding (0/1), overlap, id_i,
// id_j, periodic (1 when the line crosses the boundary). Requires s.contacts.
vtkSmartPointer<vtkPolyData> contacts_dataset(const Snapshot& s, double h_nominal);

}  // namespace chute
