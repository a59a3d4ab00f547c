#pragma once
// Internal: a study's snapshots as VTK XML files that ParaView (or OVITO) opens, written with
// VTK's own writers from the snapshot CSVs, beside them in snapshots/:
//   <stem>.vtp            the grains: points with radius, id, immobile, category (band), z_initial,
//                         delta-z since the run's start and since the wall stopped, velocity,
//                         angular velocity and the stress tensor (virial over the grain's volume)
//   <stem>_contacts.vtp   the contact network: a line a contact (centre to centre, or centre to
//                         the contact point on a wall) with its force, F_n, F_t, zeta and kind
//   <stem>_container.vtp  the side wall (a cylinder surface with rings that move with the wall)
//                         and the floor, at the snapshot's wall position
//   <stem>_fields.vti     the coarse-grained fields where the snapshot has them: an image on the
//                         (r, z) grid (x = r, y = z) with density, the stresses and zeta
//   <run>.pvd             a run's snapshots in time order, the files of each as parts
#include <filesystem>
#include <string>
#include <vector>

#include "silodem/studies/results/coarse_grained_result.h"
#include "snapshot_csv.h"

namespace silodem::render::detail {

// The kind of a contact in the .vtp's "kind" array.
enum class ContactKindCode : int { Pair = 0, SideWall = 1, Floor = 2, Base = 3, Unknown = -1 };
ContactKindCode contactKindCode(const std::string& kind);

struct ParticleVtkData {
  const ParticleTable* table = nullptr;
  std::vector<int> category;  // particle_figure.h: base, rest, band k
  std::vector<double> dzStart, dzStop;  // d; NaN where the grain is not in that snapshot
};

struct ContainerShape {
  double radius = 0, floorZ = 0, top = 0;  // d
  double wallDistance = 0;                 // how far the wall has moved (d): the rings move with it
  double ringSpacing = 2.0;                // d
};

// Each throws RenderError when the file cannot be written; each writes atomically.
void writeParticleVtp(const ParticleVtkData& data, const std::filesystem::path& vtp);
void writeContactVtp(const ContactTable& contacts, const std::filesystem::path& vtp);
void writeContainerVtp(const ContainerShape& shape, const std::filesystem::path& vtp);

void writeFieldsVti(const studies::CoarseGrainedResult& fields, const std::filesystem::path& vti);

struct PvdEntry {
  double time = 0;  // tau
  int part = 0;     // 0 grains, 1 contacts, 2 container, 3 fields
  std::string file; // relative to the .pvd
};
void writePvd(const std::vector<PvdEntry>& entries, const std::filesystem::path& pvd);

}  // namespace silodem::render::detail
