#pragma once
// recover_hierarchy with the choice of crawl order made by the caller, for tests: the order must not change
// the result.

#include <rugosa/hierarchy.hpp>

namespace rugosa::detail {

/// recover_hierarchy(mesh, options), crawling a shuffled file in a local order (detail::local_order) when
/// `allow_local_order`, else always in the input's order.
SubdivisionHierarchy recover_hierarchy_ordered(const TriangleMesh& mesh, const HierarchyOptions& options,
                                               bool allow_local_order);

}  // namespace rugosa::detail
