#include "io/lammps_data.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <numeric>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "io/output_file.hpp"
#include "model/number_text.hpp"

namespace chute {

namespace {

constexpr std::size_t kMaxLine = 4096;

struct Reader {
  std::ifstream in;
  std::string path;
  long line_no = 0;

  [[noreturn]] void fail(const std::string& what) const {
    throw LammpsDataError("'" + path + "' line " + std::to_string(line_no) + ": " + what);
  }
  // Next line with its comment split off; false at end of file.
  bool next(std::string& body, std::string& comment) {
    std::string line;
    if (!std::getline(in, line)) return false;
    ++line_no;
    if (line.size() > kMaxLine) fail("line longer than " + std::to_string(kMaxLine) + " characters");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto hash = line.find('#');
    comment = hash == std::string::npos ? "" : line.substr(hash + 1);
    body = hash == std::string::npos ? line : line.substr(0, hash);
    return true;
  }
};

std::vector<std::string> tokens(const std::string& s) {
  std::istringstream is(s);
  std::vector<std::string> t;
  for (std::string w; is >> w;) t.push_back(w);
  return t;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

double to_double(const Reader& r, const std::string& t, const char* what) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end == t.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    r.fail(std::string(what) + " '" + t + "' is not a finite number");
  return v;
}

long long to_int(const Reader& r, const std::string& t, const char* what) {
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  if (end == t.c_str() || *end != '\0' || errno == ERANGE)
    r.fail(std::string(what) + " '" + t + "' is not an integer");
  return v;
}

bool is_section_line(const std::string& body) {
  const std::string t = trim(body);
  return !t.empty() && std::isalpha(static_cast<unsigned char>(t[0]));
}

// The atom fields we keep before ordering by id.
struct RawAtom {
  long long id;
  int type;
  double diameter, density;
  double x[3];
  int image[3] = {0, 0, 0};
  double v[3] = {0, 0, 0}, w[3] = {0, 0, 0};
  bool has_velocity = false;
};

struct Header {
  std::size_t n = 0;             // atoms
  long long ntypes = 0;          // atom types
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  std::string first_section;     // the keyword line that ends the header ("" at the end of file)
  std::string first_comment;     // and its comment
};

}  // namespace

bool is_hdf5_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  return f.gcount() == 8 && std::equal(sig, sig + 8, "\x89HDF\r\n\x1a\n");
}

namespace {

// The header: counts and box, up to the first section keyword.
Header read_header(Reader& r) {
  std::string body, comment;
  Header h;
  long long natoms = -1, ntypes = -1;
  bool have_box[3] = {false, false, false};
  while (r.next(body, comment)) {
    if (trim(body).empty()) continue;
    if (is_section_line(body)) {
      h.first_section = trim(body);
      h.first_comment = comment;  // "Atoms # sphere": the style
      break;
    }
    const auto t = tokens(body);
    auto keyword = [&](std::size_t k) {
      std::string s;
      for (std::size_t i = k; i < t.size(); ++i) s += (s.empty() ? "" : " ") + t[i];
      return s;
    };
    if (t.size() == 2 && t[1] == "atoms") {
      natoms = to_int(r, t[0], "atom count");
      if (natoms < 0 || natoms > kMaxDataAtoms)
        r.fail("atom count " + t[0] + " outside [0, " + std::to_string(kMaxDataAtoms) + "]");
    } else if (t.size() == 3 && keyword(1) == "atom types") {
      ntypes = to_int(r, t[0], "atom type count");
      if (ntypes < 1 || ntypes > 1000) r.fail("atom type count " + t[0] + " outside [1, 1000]");
    } else if (t.size() == 4 && (keyword(2) == "xlo xhi" || keyword(2) == "ylo yhi" || keyword(2) == "zlo zhi")) {
      const int d = t[2][0] - 'x';
      h.lo[d] = to_double(r, t[0], "box bound");
      h.hi[d] = to_double(r, t[1], "box bound");
      if (!(h.hi[d] > h.lo[d])) r.fail("box bounds " + t[0] + " " + t[1] + " are not increasing");
      have_box[d] = true;
    } else if (t.size() == 6 && keyword(3) == "xy xz yz") {
      for (int k = 0; k < 3; ++k)
        if (to_double(r, t[k], "tilt factor") != 0.0) r.fail("triclinic boxes are not supported");
    } else if (t.size() >= 2) {
      // Other counts (bonds, angles, ...) must be zero: ChuteLab has only spheres.
      const long long c = to_int(r, t[0], "header count");
      if (c != 0) r.fail("unsupported header entry '" + trim(body) + "' (ChuteLab reads spheres only)");
    } else {
      r.fail("unreadable header line '" + trim(body) + "'");
    }
  }
  if (natoms < 0) r.fail("the header gives no 'N atoms' line");
  if (ntypes < 0) r.fail("the header gives no 'N atom types' line");
  for (int d = 0; d < 3; ++d)
    if (!have_box[d]) r.fail(std::string("the header gives no ") + "xyz"[d] + "lo " + "xyz"[d] + "hi line");
  h.n = static_cast<std::size_t>(natoms);
  h.ntypes = ntypes;
  return h;

}

// The Atoms and Velocities sections (Masses and Pair Coeffs skipped), atoms in file order.
std::vector<RawAtom> read_sections(Reader& r, const Header& h) {
  const std::size_t n = h.n;
  const long long ntypes = h.ntypes;
  std::string section = h.first_section, body, comment = h.first_comment;
  std::vector<RawAtom> atoms;
  std::unordered_map<long long, std::size_t> index;
  bool seen_atoms = false, seen_vel = false;
  while (!section.empty()) {
    const std::string name = section;
    const std::string style = trim(comment);
    section.clear();
    if (name == "Atoms") {
      if (seen_atoms) r.fail("second Atoms section");
      if (!style.empty() && style != "sphere")
        r.fail("Atoms section of style '" + style + "'; ChuteLab reads atom_style sphere");
      seen_atoms = true;
      atoms.reserve(n);
      index.reserve(n);
    } else if (name == "Velocities") {
      if (!seen_atoms) r.fail("Velocities section before the Atoms section");
      if (seen_vel) r.fail("second Velocities section");
      seen_vel = true;
    } else if (name != "Masses" && name != "Pair Coeffs" && name != "PairIJ Coeffs") {
      r.fail("unsupported section '" + name + "' (ChuteLab reads Atoms and Velocities, and skips Masses and Pair Coeffs)");
    }
    while (r.next(body, comment)) {
      if (trim(body).empty()) continue;
      if (is_section_line(body)) {
        section = trim(body);
        break;
      }
      const auto t = tokens(body);
      if (name == "Atoms") {
        if (t.size() != 7 && t.size() != 10)
          r.fail("Atoms line has " + std::to_string(t.size()) +
                 " fields; atom_style sphere needs 7 (id type diameter density x y z) or 10 (+ ix iy iz)");
        if (atoms.size() >= n) r.fail("more Atoms lines than the " + std::to_string(n) + " atoms of the header");
        RawAtom a;
        a.id = to_int(r, t[0], "atom id");
        if (a.id < 1) r.fail("atom id " + t[0] + " is not positive");
        const long long ty = to_int(r, t[1], "atom type");
        if (ty < 1 || ty > ntypes) r.fail("atom type " + t[1] + " outside [1, " + std::to_string(ntypes) + "]");
        a.type = static_cast<int>(ty);
        a.diameter = to_double(r, t[2], "diameter");
        a.density = to_double(r, t[3], "density");
        if (!(a.diameter > 0)) r.fail("diameter " + t[2] + " is not positive (point particles are not grains)");
        if (!(a.density > 0)) r.fail("density " + t[3] + " is not positive");
        for (int k = 0; k < 3; ++k) a.x[k] = to_double(r, t[4 + k], "coordinate");
        if (t.size() == 10)
          for (int k = 0; k < 3; ++k) {
            const long long im = to_int(r, t[7 + k], "image flag");
            if (std::llabs(im) > (1LL << 30)) r.fail("image flag " + t[7 + k] + " is implausible");
            a.image[k] = static_cast<int>(im);
          }
        if (!index.emplace(a.id, atoms.size()).second) r.fail("atom id " + t[0] + " appears twice");
        atoms.push_back(a);
      } else if (name == "Velocities") {
        if (t.size() != 7)
          r.fail("Velocities line has " + std::to_string(t.size()) +
                 " fields; atom_style sphere needs 7 (id vx vy vz wx wy wz)");
        const long long id = to_int(r, t[0], "atom id");
        const auto it = index.find(id);
        if (it == index.end()) r.fail("velocity of atom id " + t[0] + ", which the Atoms section lacks");
        RawAtom& a = atoms[it->second];
        if (a.has_velocity) r.fail("second velocity for atom id " + t[0]);
        a.has_velocity = true;
        for (int k = 0; k < 3; ++k) {
          a.v[k] = to_double(r, t[1 + k], "velocity");
          a.w[k] = to_double(r, t[4 + k], "angular velocity");
        }
      }
      // Masses and Pair Coeffs are skipped: spheres carry their own mass, the scene the law.
    }
  }
  if (!seen_atoms) r.fail("no Atoms section");
  if (atoms.size() != n)
    r.fail("the Atoms section lists " + std::to_string(atoms.size()) + " atoms, the header " + std::to_string(n));
  return atoms;
}

// The grains ordered by atom id, positions shifted so the box starts at 0.
void to_grains(const std::vector<RawAtom>& atoms, const Header& h, const LammpsTypes& types, LammpsData& out) {
  const std::size_t n = atoms.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return atoms[a].id < atoms[b].id; });
  out.box.lx = h.hi[0] - h.lo[0];
  out.box.ly = h.hi[1] - h.lo[1];
  out.zlo = h.lo[2];
  out.zhi = h.hi[2];
  Grains& g = out.grains;
  g.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const RawAtom& a = atoms[order[k]];
    const bool fixed = types.frozen.count(a.type) > 0;
    const double r = 0.5 * a.diameter;
    Vec3 x(a.x[0] - h.lo[0], a.x[1] - h.lo[1], a.x[2]);
    g.image_x[k] = a.image[0] + Box::wrap(x.x(), out.box.lx);
    g.image_y[k] = a.image[1] + Box::wrap(x.y(), out.box.ly);
    g.x[k] = x;
    g.v[k] = fixed ? Vec3::Zero() : Vec3(a.v[0], a.v[1], a.v[2]);
    g.w[k] = fixed ? Vec3::Zero() : Vec3(a.w[0], a.w[1], a.w[2]);
    g.f[k] = g.t[k] = Vec3::Zero();
    g.r[k] = r;
    // LAMMPS's own expression for the mass of a sphere, so both codes hold the same double.
    g.m[k] = 4.0 * M_PI / 3.0 * r * r * r * a.density;
    g.inv_m[k] = fixed ? 0.0 : 1.0 / g.m[k];
    g.inv_I[k] = fixed ? 0.0 : 1.0 / (0.4 * g.m[k] * r * r);
    g.fixed[k] = fixed ? 1 : 0;
    g.id[k] = static_cast<std::int32_t>(k);
  }
}

}  // namespace

LammpsData read_lammps_data(const std::string& path, const LammpsTypes& types) {
  Reader r;
  r.path = path;
  r.in.open(path);
  if (!r.in) throw LammpsDataError("cannot open '" + path + "'");
  LammpsData out;
  std::string body, comment;
  if (!r.next(body, comment)) r.fail("empty file");
  out.title = trim(body + (comment.empty() ? "" : "#" + comment));
  const Header h = read_header(r);
  const std::vector<RawAtom> atoms = read_sections(r, h);
  to_grains(atoms, h, types, out);
  return out;
}

void write_lammps_data(const std::string& path, const Grains& g, const Box& box, const std::string& title) {
  const std::size_t n = g.size();
  std::vector<std::size_t> by_id(n, n);
  for (std::size_t i = 0; i < n; ++i) {
    if (g.id[i] < 0 || static_cast<std::size_t>(g.id[i]) >= n || by_id[g.id[i]] != n)
      throw LammpsDataError("grain ids are not a permutation of 0..N-1; cannot write '" + path + "'");
    by_id[g.id[i]] = i;
  }
  double zlo = 0, zhi = 1;
  if (n > 0) {
    zlo = 1e300;
    zhi = -1e300;
    for (std::size_t i = 0; i < n; ++i) {
      zlo = std::min(zlo, g.x[i].z() - g.r[i]);
      zhi = std::max(zhi, g.x[i].z() + g.r[i]);
    }
    const double margin = 2.0 * *std::max_element(g.r.begin(), g.r.end());
    zlo -= margin;
    zhi += margin;
  }
  // Shortest round-trip numbers: exact, and as short as the values allow.
  auto num = [](double v) { return number_text(v); };
  std::string t;
  t.reserve(n * 160 + 256);
  t += title + "\n\n" + std::to_string(n) + " atoms\n2 atom types\n\n";
  t += "0 " + num(box.lx) + " xlo xhi\n0 " + num(box.ly) + " ylo yhi\n" + num(zlo) + " " + num(zhi) + " zlo zhi\n\n";
  t += "Atoms # sphere\n\n";
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = by_id[k];
    Vec3 x = g.x[i];
    const int ix = g.image_x[i] + Box::wrap(x.x(), box.lx);
    const int iy = g.image_y[i] + Box::wrap(x.y(), box.ly);
    const double r = g.r[i];
    const double density = g.m[i] / (4.0 * M_PI / 3.0 * r * r * r);
    t += std::to_string(k + 1) + (g.fixed[i] ? " 2 " : " 1 ") + num(2.0 * r) + " " + num(density) + " " +
         num(x.x()) + " " + num(x.y()) + " " + num(x.z()) + " " + std::to_string(ix) + " " + std::to_string(iy) +
         " 0\n";
  }
  t += "\nVelocities\n\n";
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = by_id[k];
    t += std::to_string(k + 1) + " " + num(g.v[i].x()) + " " + num(g.v[i].y()) + " " + num(g.v[i].z()) + " " +
         num(g.w[i].x()) + " " + num(g.w[i].y()) + " " + num(g.w[i].z()) + "\n";
  }
  write_text_atomic(path, t);
}

}  // namespace chute
