// The one instantiation of the constructions for discs at rest (StaticGeometry).
#include "kinetri/triangulation/regular_triangulation.hpp"

namespace kinetri::triangulation {

template Sign edge_conflict<StaticGeometry>(const Tds&, const StaticGeometry&, HalfEdge);
template bool is_flippable<StaticGeometry>(const Tds&, const StaticGeometry&, HalfEdge);
template BuildResult build_sweep<StaticGeometry>(Tds&, const StaticGeometry&);
template BuildResult build_incremental<StaticGeometry>(Tds&, const StaticGeometry&,
                                                       const std::vector<VertexId>&);
template bool is_valid<StaticGeometry>(const Tds&, const StaticGeometry&, std::ostream*);

}  // namespace kinetri::triangulation
