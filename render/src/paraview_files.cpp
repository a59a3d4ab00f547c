#include "paraview_files.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkCellData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkTypeInt64Array.h>
#include <vtkImageData.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLPolyDataWriter.h>

#include "silodem/render/render_error.h"
#include "text_file.h"

namespace silodem::render::detail {

namespace fs = std::filesystem;

namespace {

template <class T>
vtkSmartPointer<T> make() {
  return vtkSmartPointer<T>::New();
}

vtkSmartPointer<vtkDoubleArray> scalars(const char* name, const std::vector<double>& v) {
  auto a = make<vtkDoubleArray>();
  a->SetName(name);
  a->SetNumberOfComponents(1);
  a->SetNumberOfTuples(static_cast<vtkIdType>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), v[i]);
  return a;
}

// Components in separate arrays (as the CSV holds them) into one array of tuples.
template <std::size_t N>
vtkSmartPointer<vtkDoubleArray> tuples(const char* name, const std::array<std::vector<double>, N>& c,
                                       const std::array<const char*, N>& componentNames) {
  auto a = make<vtkDoubleArray>();
  a->SetName(name);
  a->SetNumberOfComponents(static_cast<int>(N));
  for (std::size_t k = 0; k < N; ++k) a->SetComponentName(static_cast<vtkIdType>(k), componentNames[k]);
  const std::size_t n = c[0].size();
  a->SetNumberOfTuples(static_cast<vtkIdType>(n));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < N; ++k) a->SetComponent(static_cast<vtkIdType>(i), static_cast<int>(k), c[k][i]);
  return a;
}

vtkSmartPointer<vtkIntArray> integers(const char* name, const std::vector<int>& v) {
  auto a = make<vtkIntArray>();
  a->SetName(name);
  a->SetNumberOfTuples(static_cast<vtkIdType>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), v[i]);
  return a;
}

vtkSmartPointer<vtkTypeInt64Array> ids(const char* name, const std::vector<int64_t>& v) {
  auto a = make<vtkTypeInt64Array>();
  a->SetName(name);
  a->SetNumberOfTuples(static_cast<vtkIdType>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), v[i]);
  return a;
}

// Binary, zlib-compressed, appended: the smallest files ParaView reads fast. Written to memory,
// then to the file atomically (text_file.h), so that a reader never sees half a file.
template <class Writer, class Data>
void write(Data* data, const fs::path& file) {
  auto w = make<Writer>();
  w->SetInputData(data);
  w->SetDataModeToAppended();
  w->EncodeAppendedDataOff();
  w->SetCompressorTypeToZLib();
  w->WriteToOutputStringOn();
  if (w->Write() != 1) throw RenderError("cannot write " + file.string() + ": VTK's writer failed");
  writeTextAtomic(w->GetOutputString(), file);
}

}  // namespace

ContactKindCode contactKindCode(const std::string& kind) {
  if (kind == "pair") return ContactKindCode::Pair;
  if (kind == "side-wall") return ContactKindCode::SideWall;
  if (kind == "floor") return ContactKindCode::Floor;
  if (kind == "base") return ContactKindCode::Base;
  return ContactKindCode::Unknown;
}

void writeParticleVtp(const ParticleVtkData& d, const fs::path& vtp) {
  const ParticleTable& t = *d.table;
  const std::size_t n = t.size();
  auto points = make<vtkPoints>();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));
  auto verts = make<vtkCellArray>();
  for (std::size_t i = 0; i < n; ++i) {
    points->SetPoint(static_cast<vtkIdType>(i), t.x[i], t.y[i], t.z[i]);
    const vtkIdType id = static_cast<vtkIdType>(i);
    verts->InsertNextCell(1, &id);
  }
  auto poly = make<vtkPolyData>();
  poly->SetPoints(points);
  poly->SetVerts(verts);
  vtkPointData* pd = poly->GetPointData();
  pd->AddArray(scalars("radius", t.radius));
  pd->AddArray(ids("id", t.id));
  pd->AddArray(integers("immobile", t.immobile));
  pd->AddArray(integers("category", d.category));
  pd->AddArray(scalars("z_initial", t.zInitial));
  if (d.dzStart.size() == n) pd->AddArray(scalars("dz_since_start", d.dzStart));
  if (d.dzStop.size() == n) pd->AddArray(scalars("dz_since_stop", d.dzStop));
  if (t.velocity[0].size() == n) {
    pd->AddArray(tuples<3>("velocity", t.velocity, {"x", "y", "z"}));
    pd->AddArray(tuples<3>("angular_velocity", t.angularVelocity, {"x", "y", "z"}));
  }
  if (t.stress[0].size() == n) pd->AddArray(tuples<6>("stress", t.stress, {"xx", "yy", "zz", "xy", "xz", "yz"}));
  pd->SetActiveScalars("radius");
  write<vtkXMLPolyDataWriter>(poly.GetPointer(), vtp);
}

void writeContactVtp(const ContactTable& c, const fs::path& vtp) {
  const std::size_t n = c.size();
  auto points = make<vtkPoints>();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(2 * n));
  auto lines = make<vtkCellArray>();
  std::vector<int> kind(n);
  for (std::size_t k = 0; k < n; ++k) {
    points->SetPoint(static_cast<vtkIdType>(2 * k), c.from[0][k], c.from[1][k], c.from[2][k]);
    points->SetPoint(static_cast<vtkIdType>(2 * k + 1), c.to[0][k], c.to[1][k], c.to[2][k]);
    const vtkIdType ends[2] = {static_cast<vtkIdType>(2 * k), static_cast<vtkIdType>(2 * k + 1)};
    lines->InsertNextCell(2, ends);
    kind[k] = static_cast<int>(contactKindCode(c.kind[k]));
  }
  auto poly = make<vtkPolyData>();
  poly->SetPoints(points);
  poly->SetLines(lines);
  vtkCellData* cd = poly->GetCellData();
  cd->AddArray(ids("id_i", c.idI));
  cd->AddArray(ids("id_j", c.idJ));
  cd->AddArray(integers("kind", kind));  // 0 pair, 1 side wall, 2 floor, 3 a pair with a base grain
  cd->AddArray(tuples<3>("force", c.force, {"x", "y", "z"}));
  cd->AddArray(scalars("fn", c.fn));
  cd->AddArray(scalars("ft", c.ft));
  cd->AddArray(scalars("zeta", c.zeta));
  cd->AddArray(scalars("overlap", c.overlap));
  cd->SetActiveScalars("fn");
  write<vtkXMLPolyDataWriter>(poly.GetPointer(), vtp);
}

void writeContainerVtp(const ContainerShape& s, const fs::path& vtp) {
  constexpr int kSegments = 96;
  constexpr double kPi = 3.14159265358979323846;
  auto points = make<vtkPoints>();
  points->SetDataTypeToDouble();
  auto polys = make<vtkCellArray>();
  auto lines = make<vtkCellArray>();
  auto ring = [&](double z) {
    const vtkIdType first = points->GetNumberOfPoints();
    for (int k = 0; k < kSegments; ++k) {
      const double a = 2 * kPi * k / kSegments;
      points->InsertNextPoint(s.radius * std::cos(a), s.radius * std::sin(a), z);
    }
    return first;
  };
  const vtkIdType bottom = ring(s.floorZ), top = ring(s.top);
  std::vector<int> polyPart, linePart;
  for (int k = 0; k < kSegments; ++k) {
    const vtkIdType k1 = (k + 1) % kSegments;
    const vtkIdType quad[4] = {bottom + k, bottom + k1, top + k1, top + k};
    polys->InsertNextCell(4, quad);
    polyPart.push_back(0);
  }
  std::vector<vtkIdType> disc(kSegments);
  for (int k = 0; k < kSegments; ++k) disc[k] = bottom + k;
  polys->InsertNextCell(kSegments, disc.data());
  polyPart.push_back(1);
  // Rings painted on the wall, spaced ringSpacing apart, carried along as the wall moves.
  const double offset = std::fmod(s.wallDistance, s.ringSpacing);
  for (double z = s.floorZ + offset + (offset < 0 ? s.ringSpacing : 0.0); z <= s.top; z += s.ringSpacing) {
    const vtkIdType first = ring(z);
    std::vector<vtkIdType> loop(kSegments + 1);
    for (int k = 0; k <= kSegments; ++k) loop[k] = first + (k % kSegments);
    lines->InsertNextCell(kSegments + 1, loop.data());
    linePart.push_back(2);
  }
  auto poly = make<vtkPolyData>();
  poly->SetPoints(points);
  poly->SetPolys(polys);
  poly->SetLines(lines);
  // vtkPolyData numbers its cells verts, lines, polys, strips.
  std::vector<int> part = linePart;  // 0 wall, 1 floor, 2 ring
  part.insert(part.end(), polyPart.begin(), polyPart.end());
  poly->GetCellData()->AddArray(integers("part", part));
  auto wall = make<vtkDoubleArray>();
  wall->SetName("wall_distance");
  wall->InsertNextValue(s.wallDistance);
  poly->GetFieldData()->AddArray(wall);
  write<vtkXMLPolyDataWriter>(poly.GetPointer(), vtp);
}

void writeFieldsVti(const studies::CoarseGrainedResult& c, const fs::path& vti) {
  if (c.r.size() < 2 || c.z.size() < 2) throw RenderError("the coarse-grained grid has fewer than 2 x 2 nodes");
  auto image = make<vtkImageData>();
  image->SetDimensions(static_cast<int>(c.r.size()), static_cast<int>(c.z.size()), 1);
  image->SetOrigin(c.r.front(), c.z.front(), 0.0);
  image->SetSpacing(c.r[1] - c.r[0], c.z[1] - c.z[0], 1.0);
  const std::pair<const char*, const studies::CoarseGrainedResult::Field*> fields[] = {
      {"density", &c.density},         {"sigma_zz", &c.sigmaZZ}, {"sigma_rr", &c.sigmaRR},
      {"sigma_thetatheta", &c.sigmaThetaTheta}, {"sigma_rz", &c.sigmaRZ}, {"zeta", &c.zeta}};
  for (const auto& [name, field] : fields) {
    std::vector<double> flat;  // x (r) fastest, as VTK orders an image's points
    flat.reserve(c.r.size() * c.z.size());
    for (const auto& row : *field) flat.insert(flat.end(), row.begin(), row.end());
    if (flat.size() != c.r.size() * c.z.size()) throw RenderError(std::string("the field ") + name + " is not one value a node");
    image->GetPointData()->AddArray(scalars(name, flat));
  }
  image->GetPointData()->SetActiveScalars("sigma_zz");
  write<vtkXMLImageDataWriter>(image.GetPointer(), vti);
}

void writePvd(const std::vector<PvdEntry>& entries, const fs::path& pvd) {
  std::vector<PvdEntry> sorted = entries;
  std::stable_sort(sorted.begin(), sorted.end(), [](const PvdEntry& a, const PvdEntry& b) { return a.time < b.time; });
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "  <Collection>\n";
  char time[64];
  for (const PvdEntry& e : sorted) {
    std::snprintf(time, sizeof time, "%.10g", e.time);
    o << "    <DataSet timestep=\"" << time << "\" group=\"\" part=\"" << e.part << "\" file=\"" << e.file << "\"/>\n";
  }
  o << "  </Collection>\n</VTKFile>\n";
  writeTextAtomic(o.str(), pvd);
}

}  // namespace silodem::render::detail
