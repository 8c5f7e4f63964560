#include "throng/crowd/kinetic_delaunay.hpp"

namespace throng::crowd {

struct KineticDelaunay::Impl {
  DelaunayStats stats;
};

KineticDelaunay::KineticDelaunay() : impl_(std::make_unique<Impl>()) {}
KineticDelaunay::~KineticDelaunay() = default;
KineticDelaunay::KineticDelaunay(KineticDelaunay&&) noexcept = default;
KineticDelaunay& KineticDelaunay::operator=(KineticDelaunay&&) noexcept = default;
void KineticDelaunay::update(std::span<const double>, std::span<const double>) {}
void KineticDelaunay::invalidate() {}
void KineticDelaunay::neighbours(std::size_t, const NeighbourQuery&, NeighbourLists& out) const { out.clear(0); }
std::size_t KineticDelaunay::edge_count() const { return 0; }
bool KineticDelaunay::is_delaunay() const { return false; }
const DelaunayStats& KineticDelaunay::stats() const { return impl_->stats; }

}  // namespace throng::crowd
