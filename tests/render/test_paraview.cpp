// The ParaView files of a study, read back with VTK's own readers: the grains with every
// array and their values, the contact network, the container at the wall's position, and the
// .pvd collection of each run in time order.

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkImageData.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPolyDataReader.h>

#include "silodem/render/image_check.h"
#include "silodem/render/particle_figure.h"
#include "silodem/render/study_renderer.h"
#include "study_fixture.h"

namespace fs = std::filesystem;
using namespace silodem::render;

namespace {

vtkSmartPointer<vtkPolyData> readVtp(const fs::path& vtp) {
  auto r = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  r->SetFileName(vtp.string().c_str());
  r->Update();
  vtkSmartPointer<vtkPolyData> out = r->GetOutput();
  return out;
}

// Four grains (ids 10..13, one of them fixed) with velocities and stresses; at the stop they
// have moved up by 0.1 * (id - 9) d.
void writeGrains(const fs::path& csv, double lift) {
  std::ofstream o(csv);
  o << "id,x,y,z,radius,immobile,z_initial,vx,vy,vz,wx,wy,wz,s_xx,s_yy,s_zz,s_xy,s_xz,s_yz\n";
  for (int k = 0; k < 4; ++k) {
    const int id = 10 + k;
    o << id << ',' << 0.5 * k << ",0," << 1.0 + k + lift * (id - 9) << ",0.5," << (k == 0) << ',' << 1.0 + k << ','
      << 0.01 * k << ",0," << -0.02 * k << ",0,0.1," << 0.3 * k << ',' << 1.0 + k << ",2,3,0.1,0.2,0.3\n";
  }
}

void writeContacts(const fs::path& csv) {
  std::ofstream o(csv);
  o << "id_i,id_j,kind,x_i,y_i,z_i,x_j,y_j,z_j,fx,fy,fz,fn,ft,zeta,overlap\n"
    << "11,10,pair,0.5,0,2,0,0,1,0,0,3,3,0.5,0.333333,0.001\n"
    << "10,-1,floor,0,0,1,0,0,0.5,0,0,4,4,0,0,0.002\n"
    << "12,-1,side-wall,1,0,3,1.5,0,3,-1,0,0,1,0,nan,0.0005\n"
    << "10,13,base,0,0,1,0,0.5,1.5,0,0,2,2,0.1,0.1,0.001\n";
}

}  // namespace

TEST(ParaView, EverySnapshotReadsBackWithItsArraysAndEachRunPlaysInTimeOrder) {
  TempDir dir("paraview");
  fixture::writeStudy(dir.path());
  writeGrains(dir.path() / "snapshots/run0-start.csv", 0.0);
  writeGrains(dir.path() / "snapshots/run0-stop.csv", 0.1);
  writeContacts(dir.path() / "snapshots/run0-stop_contacts.csv");
  RenderStudyOptions opt;
  opt.particles = false;
  opt.bands = {{2.5, 3.5}};  // grain 12 (z_initial 3) is in the band
  renderStudy(dir.path(), opt);

  const vtkSmartPointer<vtkPolyData> stop = readVtp(dir.path() / "snapshots/run0-stop.vtp");
  ASSERT_EQ(stop->GetNumberOfPoints(), 4);
  vtkPointData* pd = stop->GetPointData();
  for (const char* name : {"radius", "id", "immobile", "category", "z_initial", "dz_since_start", "dz_since_stop",
                           "velocity", "angular_velocity", "stress"})
    ASSERT_NE(pd->GetArray(name), nullptr) << name;
  EXPECT_EQ(pd->GetArray("velocity")->GetNumberOfComponents(), 3);
  EXPECT_EQ(pd->GetArray("stress")->GetNumberOfComponents(), 6);
  for (int k = 0; k < 4; ++k) {
    double p[3];
    stop->GetPoint(k, p);
    EXPECT_DOUBLE_EQ(p[2], 1.0 + k + 0.1 * (k + 1));
    EXPECT_EQ(pd->GetArray("id")->GetTuple1(k), 10 + k);
    EXPECT_NEAR(pd->GetArray("dz_since_start")->GetTuple1(k), 0.1 * (k + 1), 1e-12);
    EXPECT_EQ(pd->GetArray("dz_since_stop")->GetTuple1(k), 0.0);
    EXPECT_NEAR(pd->GetArray("velocity")->GetComponent(k, 2), -0.02 * k, 1e-12);
    EXPECT_NEAR(pd->GetArray("angular_velocity")->GetComponent(k, 2), 0.3 * k, 1e-12);
    EXPECT_NEAR(pd->GetArray("stress")->GetComponent(k, 0), 1.0 + k, 1e-12);
    EXPECT_NEAR(pd->GetArray("stress")->GetComponent(k, 5), 0.3, 1e-12);
  }
  EXPECT_EQ(pd->GetArray("immobile")->GetTuple1(0), 1);
  EXPECT_EQ(pd->GetArray("category")->GetTuple1(0), particle_category::kBase);
  EXPECT_EQ(pd->GetArray("category")->GetTuple1(1), particle_category::kRest);
  EXPECT_EQ(pd->GetArray("category")->GetTuple1(2), particle_category::kFirstBand);

  const vtkSmartPointer<vtkPolyData> contacts = readVtp(dir.path() / "snapshots/run0-stop_contacts.vtp");
  ASSERT_EQ(contacts->GetNumberOfLines(), 4);
  vtkCellData* cd = contacts->GetCellData();
  EXPECT_EQ(cd->GetArray("kind")->GetTuple1(0), 0);
  EXPECT_EQ(cd->GetArray("kind")->GetTuple1(1), 2);
  EXPECT_EQ(cd->GetArray("kind")->GetTuple1(2), 1);
  EXPECT_EQ(cd->GetArray("kind")->GetTuple1(3), 3);
  EXPECT_DOUBLE_EQ(cd->GetArray("fn")->GetTuple1(1), 4.0);
  EXPECT_NEAR(cd->GetArray("zeta")->GetTuple1(0), 1.0 / 3.0, 1e-6);
  EXPECT_TRUE(std::isnan(cd->GetArray("zeta")->GetTuple1(2)));
  EXPECT_EQ(cd->GetArray("id_j")->GetTuple1(1), -1);
  double end[3];
  contacts->GetPoint(3, end);  // the floor contact's point on the floor
  EXPECT_DOUBLE_EQ(end[2], 0.5);

  // The container at the stop: the wall has moved by 100 v = 1 d; its rings moved with it.
  const vtkSmartPointer<vtkPolyData> container = readVtp(dir.path() / "snapshots/run0-stop_container.vtp");
  ASSERT_NE(container->GetFieldData()->GetArray("wall_distance"), nullptr);
  EXPECT_DOUBLE_EQ(container->GetFieldData()->GetArray("wall_distance")->GetTuple1(0), 1.0);
  EXPECT_EQ(container->GetNumberOfPolys(), 96 + 1);  // the wall's quads and the floor
  EXPECT_GE(container->GetNumberOfLines(), 1);
  double bounds[6];
  container->GetBounds(bounds);
  EXPECT_NEAR(bounds[1], 5.0, 1e-9);  // the fixture's cylinder radius

  // Without the newer columns (the relaxed snapshot's CSV) the grains still convert.
  const vtkSmartPointer<vtkPolyData> relaxed = readVtp(dir.path() / "snapshots/run0-relaxed.vtp");
  EXPECT_GT(relaxed->GetNumberOfPoints(), 100);
  EXPECT_EQ(relaxed->GetPointData()->GetArray("stress"), nullptr);
  EXPECT_NE(relaxed->GetPointData()->GetArray("dz_since_stop"), nullptr);

  // The run's collection: every part of every snapshot, in time order, each file present.
  const std::string pvd = slurp(dir.path() / "snapshots/run0.pvd");
  const std::regex entry("timestep=\"([^\"]+)\" group=\"\" part=\"([0-9])\" file=\"([^\"]+)\"");
  std::vector<double> times;
  std::size_t parts = 0;
  for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), entry); it != std::sregex_iterator(); ++it) {
    times.push_back(std::stod((*it)[1]));
    EXPECT_TRUE(fs::is_regular_file(dir.path() / "snapshots" / (*it)[3].str())) << (*it)[3];
    ++parts;
  }
  EXPECT_EQ(parts, 3u + 2u + 2u);  // start: grains, container; stop: all three; relaxed: two
  EXPECT_TRUE(std::is_sorted(times.begin(), times.end()));
  EXPECT_EQ(times.back(), 110.0);
  EXPECT_TRUE(fs::is_regular_file(dir.path() / "snapshots/run1.pvd"));
  EXPECT_NE(slurp(dir.path() / "report.html").find("href=\"snapshots/run0.pvd\""), std::string::npos);
}

namespace {

// A small coarse-grained result: 3 rings by 4 heights, sigma_zz = 10 z + r (+ `extra` at the
// bottom row), zeta 0.5 but NaN at the top row.
silodem::studies::CoarseGrainedResult fields(double extra) {
  silodem::studies::CoarseGrainedResult c;
  c.kernel = "gaussian";
  c.width = 1.0;
  c.cutoff = 4.0;
  c.r = {0.25, 0.75, 1.25};
  c.z = {0.25, 0.75, 1.25, 1.75};
  auto field = [&](auto f) {
    silodem::studies::CoarseGrainedResult::Field out;
    for (double z : c.z) {
      out.emplace_back();
      for (double r : c.r) out.back().push_back(f(r, z));
    }
    return out;
  };
  c.density = field([](double, double) { return 0.6; });
  c.sigmaZZ = field([&](double r, double z) { return 10 * z + r + (z < 0.5 ? extra : 0.0); });
  c.sigmaRR = field([](double, double z) { return 4 * z; });
  c.sigmaThetaTheta = field([](double, double z) { return 3 * z; });
  c.sigmaRZ = field([](double r, double) { return -r; });
  c.zeta = field([](double, double z) { return z > 1.5 ? std::nan("") : 0.5; });
  return c;
}

}  // namespace

TEST(ParaView, CoarseGrainedFieldsBecomeAnImageAndMaps) {
  TempDir dir("paraview-fields");
  silodem::studies::StudyResult result = fixture::study(dir.path());
  result.packings[0].snapshot.coarseGrained = fields(0.0);
  result.runs[0].snapshots[0].coarseGrained = fields(0.0);  // start
  result.runs[0].snapshots[1].coarseGrained = fields(5.0);  // stop: 5 more at the bottom
  fixture::write(dir.path(), result);
  RenderStudyOptions opt;
  opt.particles = false;
  const auto files = renderStudy(dir.path(), opt);

  auto reader = vtkSmartPointer<vtkXMLImageDataReader>::New();
  reader->SetFileName((dir.path() / "snapshots/run0-stop_fields.vti").string().c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  EXPECT_EQ(dims[0], 3);
  EXPECT_EQ(dims[1], 4);
  vtkPointData* pd = image->GetPointData();
  for (const char* name : {"density", "sigma_zz", "sigma_rr", "sigma_thetatheta", "sigma_rz", "zeta"})
    ASSERT_NE(pd->GetArray(name), nullptr) << name;
  // Point (k, l) is k + 3 l: r fastest.
  EXPECT_DOUBLE_EQ(pd->GetArray("sigma_zz")->GetTuple1(1 + 3 * 2), 10 * 1.25 + 0.75);
  EXPECT_DOUBLE_EQ(pd->GetArray("sigma_zz")->GetTuple1(0), 10 * 0.25 + 0.25 + 5.0);
  EXPECT_TRUE(std::isnan(pd->GetArray("zeta")->GetTuple1(2 + 3 * 3)));
  double origin[3], spacing[3];
  image->GetOrigin(origin);
  image->GetSpacing(spacing);
  EXPECT_DOUBLE_EQ(origin[0], 0.25);
  EXPECT_DOUBLE_EQ(spacing[1], 0.5);
  EXPECT_NE(slurp(dir.path() / "snapshots/run0.pvd").find("part=\"3\" file=\"run0-stop_fields.vti\""), std::string::npos);

  for (const char* png : {"packing-cg-szz.png", "run0-v_s_p1e-2-cg-szz-start.png", "run0-v_s_p1e-2-cg-dszz-stop.png",
                          "run0-v_s_p1e-2-cg-zeta-stop.png"}) {
    ASSERT_TRUE(fs::is_regular_file(dir.path() / "figures" / png)) << png;
    EXPECT_FALSE(inspectPng(dir.path() / "figures" / png).uniform) << png;
  }
  // No relaxed fields were given: no map of them, and no note of a failure either.
  EXPECT_FALSE(fs::exists(dir.path() / "figures/run0-v_s_p1e-2-cg-dszz-relaxed.png"));
}
