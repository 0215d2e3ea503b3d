// A program outside the rugosa tree, built against an installed rugosa through find_package.
#include <rugosa/examples.hpp>
#include <rugosa/validation.hpp>

#include <cstdio>

int main() {
  const rugosa::Example ex = rugosa::make_example(rugosa::ExampleShape::Sphere, {.levels = 2});
  const rugosa::ValidationReport r = rugosa::validate(ex.mesh);
  std::printf("faces %u genus %ld\n", ex.mesh.num_faces(), r.genus);
  return (ex.mesh.num_faces() == 320 && r.genus == 0 && r.manifold()) ? 0 : 1;
}
