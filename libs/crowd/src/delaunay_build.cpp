// CGAL side of the kinetic Delaunay triangulation (build and exact predicates).
namespace throng::crowd::detail {}
