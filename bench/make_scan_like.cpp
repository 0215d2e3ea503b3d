// A scan-like irregular mesh of about a million faces, for the remeshing benchmark: CGAL's isotropic remeshing
// of CGAL's armadillo.off (52,000 faces) at the edge length that gives about the requested face count (default
// 1,164,584, the size the remeshing targets are stated for). Usage: make_scan_like INPUT OUTPUT [FACES].

#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: make_scan_like INPUT.off OUTPUT.off [FACES]\n";
    return 2;
  }
  using Kernel = CGAL::Simple_cartesian<double>;
  using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
  namespace PMP = CGAL::Polygon_mesh_processing;
  const double target = argc > 3 ? std::stod(argv[3]) : 1164584.0;
  Mesh m;
  std::ifstream in(argv[1]);
  if (!(in >> m)) {
    std::cerr << argv[1] << ": cannot read\n";
    return 2;
  }
  double area = 0;
  for (const auto f : m.faces()) area += PMP::face_area(f, m);
  // CGAL splits above 4/3 L and collapses below 4/5 L: one calibration pass corrects the length.
  double length = std::sqrt(4 * area / (std::sqrt(3.0) * target));
  for (int pass = 0; pass < 2; ++pass) {
    Mesh s = m;
    PMP::isotropic_remeshing(s.faces(), length, s);
    if (pass == 1) {
      std::ofstream out(argv[2]);
      out.precision(17);
      out << s;
      std::cout << argv[2] << ": " << s.number_of_faces() << " faces\n";
      return out ? 0 : 1;
    }
    length *= std::sqrt(static_cast<double>(s.number_of_faces()) / target);
  }
  return 0;
}
