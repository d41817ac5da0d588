// The paper's own sector construction (Fig. 2 and Fig. 4): repeated Boolean
// operations on generalized polygons, one visibility polygon at a time. It is
// quadratic in the number of features and kept as the reference that the
// sweep overlay is tested and benchmarked against.

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Polygon_set_2.h>

#include "exact.hpp"

namespace sectornav::sectors::detail {

namespace {

using Set = CGAL::Polygon_set_2<K>;

struct Part {
  std::vector<std::uint32_t> label;
  PolygonWH shape;
};

// A region as a polygon set: every component's outer boundary minus its
// holes, each as a simple polygon.
Set region_set(const ExactRegion& region) {
  std::vector<Cycle> simple;
  for (const Cycle& c : region.cycles)
    for (Cycle& piece : split_simple(c)) simple.push_back(std::move(piece));
  Set out;
  for (const PolygonWH& p : to_polygons_with_holes(simple)) {
    Set component;
    component.insert(p.outer_boundary());
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) {
      Polygon hole = *h;
      hole.reverse_orientation();
      component.difference(hole);
    }
    out.join(component);
  }
  return out;
}

std::vector<PolygonWH> components(const Set& s) {
  std::vector<PolygonWH> out;
  s.polygons_with_holes(std::back_inserter(out));
  return out;
}

}  // namespace

std::vector<Sector> overlay_fig4(const Map& map, const std::vector<ExactRegion>& regions) {
  std::vector<Part> sectors;  // S in Fig. 4
  Set covered;
  for (std::uint32_t i = 0; i < regions.size(); ++i) {
    Set t = region_set(regions[i]);  // the part of p_i not yet assigned to a sector
    if (t.is_empty()) continue;
    covered.join(t);
    std::vector<Part> next;  // S_t
    for (Part& s : sectors) {
      // COMPUTE SCANNABLE SECTORS(s, t): s_A = s \ t, s_B = s ∩ t, s_C = t \ s.
      Set sb;
      sb.insert(s.shape);
      sb.intersection(t);
      if (sb.is_empty()) {
        next.push_back(std::move(s));
        continue;
      }
      Set sa;
      sa.insert(s.shape);
      for (const PolygonWH& b : components(sb)) {
        sa.difference(b);
        t.difference(b);
        std::vector<std::uint32_t> label = s.label;
        label.push_back(i);
        next.push_back({std::move(label), b});
      }
      for (const PolygonWH& a : components(sa)) next.push_back({s.label, a});
    }
    for (const PolygonWH& c : components(t)) next.push_back({{i}, c});
    sectors = std::move(next);
  }
  // Where nothing is scannable: visibility number 0.
  Set none;
  none.insert(free_space(map));
  none.difference(covered);
  for (const PolygonWH& c : components(none)) sectors.push_back({{}, c});

  // CGAL reports a component whose boundary pinches at a vertex as one
  // weakly simple polygon. Sectors are connected through their interior, so
  // each lobe of a pinched boundary is a sector of its own.
  std::vector<std::pair<std::vector<std::uint32_t>, std::vector<Cycle>>> parts;
  for (Part& s : sectors) {
    std::vector<Cycle> cycles = split_simple(
        Cycle(s.shape.outer_boundary().vertices_begin(), s.shape.outer_boundary().vertices_end()));
    for (auto h = s.shape.holes_begin(); h != s.shape.holes_end(); ++h)
      for (Cycle& c : split_simple(Cycle(h->vertices_begin(), h->vertices_end())))
        cycles.push_back(std::move(c));
    for (const PolygonWH& lobe : to_polygons_with_holes(cycles)) {
      std::vector<Cycle> lobe_cycles{
          Cycle(lobe.outer_boundary().vertices_begin(), lobe.outer_boundary().vertices_end())};
      for (auto h = lobe.holes_begin(); h != lobe.holes_end(); ++h)
        lobe_cycles.emplace_back(h->vertices_begin(), h->vertices_end());
      parts.emplace_back(s.label, std::move(lobe_cycles));
    }
  }
  return sectors_from_labelled_cycles(std::move(parts));
}

}  // namespace sectornav::sectors::detail
