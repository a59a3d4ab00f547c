#include "lammps_input_lines.h"

#include <cstdio>

#include "silodem/studies/scene_setup.h"

namespace silodem::studies::lammps_lines {

namespace {

// kn kt gamma_n gamma_t mu dampflag, as gran/hooke/history and wall/gran take them. LAMMPS
// damps the tangential motion only with dampflag 1; silodem's gamma_t = 0 is dampflag 0.
std::string lawArgs(const ContactParams& c, double mu) {
  return number(c.kn) + " " + number(c.kt) + " " + number(c.gamma_n) + " " + number(c.gamma_t) + " " + number(mu) +
         " " + (c.gamma_t > 0 ? "1" : "0");
}

// The columns of the grain dumps: lammps_import.cpp reads them by these names.
const char* kGrainColumns =
    "id type radius mass x y z vx vy vz omegax omegay omegaz "
    "f_side[1] f_side[2] f_side[3] f_side[4] f_side[5] f_side[6] f_side[7] "
    "f_floor[1] f_floor[2] f_floor[3] f_floor[4] f_floor[5] f_floor[6] f_floor[7] "
    "c_st[1] c_st[2] c_st[3] c_st[4] c_st[5] c_st[6]";

}  // namespace

std::string number(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

std::string number(int64_t x) { return std::to_string(x); }

std::string scene(const StudyConfig& cfg, const std::string& file, bool restart, int64_t thermoEvery) {
  const ContactParams& c = cfg.model.contact;
  std::string s;
  auto line = [&s](const std::string& l) { s += l + "\n"; };
  if (restart) {
    // The restart holds the units, atom style, box, groups, pair style and its springs;
    // re-issuing the pair style would be harmless only while LAMMPS keeps a same-style pair.
    line("read_restart " + file + "\nreset_timestep 0\ncomm_modify vel yes");
  } else {
    line("units lj\natom_style sphere\ndimension 3\nboundary f f m\nnewton off\ncomm_modify vel yes");
    line("read_data " + file);
    line("group base type 2\ngroup mobile subtract all base");
    line("pair_style gran/hooke/history " + lawArgs(c, c.mu));
    line("pair_coeff * *");
  }
  line("neighbor " + number(cfg.model.skin) + " bin");
  line("neigh_modify delay 0 every 1 check yes exclude type 2 2");
  line("timestep " + number(cfg.model.dt));
  line("fix frz base freeze");
  line("fix integrate mobile nve/sphere");
  line("fix g mobile gravity 1.0 vector 0 0 -1");
  line("fix floor mobile wall/gran hooke/history " + lawArgs(c, c.mu_wall) + " zplane " + number(sceneFor(cfg).floorZ) +
       " NULL contacts");
  line("variable zw equal 0");
  line("region can cylinder z 0 0 " + number(cfg.packing.radius) + " INF INF side in move NULL NULL v_zw units box");
  line("fix side mobile wall/gran/region hooke/history " + lawArgs(c, c.mu_wall) + " region can contacts");
  line("compute kem mobile ke\ncompute rot mobile erotate/sphere");
  // LAMMPS's own per-atom stress (stress x volume, tension positive), kinetic and pair parts:
  // for the dumps' users. The walls' forces are not in it, so the import computes each grain's
  // stress from the contacts instead (grain_stress.h); the two agree away from the walls.
  line("compute st all stress/atom NULL ke pair");
  // No mobile grain yet (a pour's start): 0, not a division by zero.
  line("variable keg equal (c_kem+c_rot)/(count(mobile)+(count(mobile)==0))");
  line("thermo_style custom step time v_keg\nthermo_modify norm no lost error\nthermo " + number(thermoEvery));
  return s;
}

std::string dumps(const std::string& grainFiles, const std::string& pairFiles) {
  return "compute pl all pair/local dist force fx fy fz p1 p2 p3 p4\ncompute pp all property/local patom1 patom2\n"
         "dump grains all custom 1 " + grainFiles + " " + kGrainColumns +
         "\ndump_modify grains format float %.17g\n"
         "dump pairs all local 1 " + pairFiles +
         " c_pp[1] c_pp[2] c_pl[1] c_pl[2] c_pl[3] c_pl[4] c_pl[5] c_pl[6] c_pl[7] c_pl[8] c_pl[9]"
         "\ndump_modify pairs format float %.17g\n";
}

}  // namespace silodem::studies::lammps_lines
