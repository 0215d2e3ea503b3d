#pragma once
// The fast path of require_manifold() (validation.cpp), visible to the tests.

#include <rugosa/mesh.hpp>

namespace rugosa::detail {

/// True exactly when validate(mesh) would find a manifold, consistently oriented mesh (isolated vertices and
/// zero-area faces allowed), decided from half-edge twins alone: about a third of the memory and time of the
/// MeshTopology that validate() builds for its counts.
bool clearly_manifold(const TriangleMesh& mesh);

}  // namespace rugosa::detail
