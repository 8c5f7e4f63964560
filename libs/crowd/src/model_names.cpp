#include "throng/crowd/avoidance.hpp"
#include "throng/crowd/neighbours.hpp"

#include <array>
#include <stdexcept>
#include <string>
#include <utility>

namespace throng::crowd {
namespace {

constexpr std::array<std::pair<LocalModel, std::string_view>, 4> kModels{{
    {LocalModel::clearpath1, "clearpath1"},
    {LocalModel::clearpath2, "clearpath2"},
    {LocalModel::orca, "orca"},
    {LocalModel::reactive, "reactive"},
}};

constexpr std::array<std::pair<NeighbourGraph, std::string_view>, 3> kGraphs{{
    {NeighbourGraph::delaunay, "delaunay"},
    {NeighbourGraph::delaunay2, "delaunay2"},
    {NeighbourGraph::kdtree, "kdtree"},
}};

template <class Enum, std::size_t N>
Enum parse(const std::array<std::pair<Enum, std::string_view>, N>& table, std::string_view name, const char* what) {
  std::string choices;
  for (const auto& [value, text] : table) {
    if (text == name) return value;
    choices += choices.empty() ? "" : ", ";
    choices += text;
  }
  throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(name) + "' (choose " + choices + ")");
}

template <class Enum, std::size_t N>
std::string_view name_of(const std::array<std::pair<Enum, std::string_view>, N>& table, Enum value) {
  for (const auto& [v, text] : table)
    if (v == value) return text;
  return "?";
}

}  // namespace

std::string_view to_string(LocalModel model) { return name_of(kModels, model); }
LocalModel parse_local_model(std::string_view name) { return parse(kModels, name, "local model"); }
std::string_view to_string(NeighbourGraph graph) { return name_of(kGraphs, graph); }
NeighbourGraph parse_neighbour_graph(std::string_view name) { return parse(kGraphs, name, "neighbour graph"); }

}  // namespace throng::crowd
