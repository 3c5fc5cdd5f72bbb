#pragma once
/// The named faces of the intact volume (base, top, the four sides, slope face, upper face, toe floor,
/// excavation), so that boundary conditions can say which face they mean (docs/cases/engine.md,
/// [boundary_conditions]).
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "blocks/polyhedron.hpp"
#include "blocks/settings.hpp"

namespace talus::blocks {

/// A face of the intact volume. The box names follow the axes: west x = min, east x = max, south y = min,
/// north y = max, base z = min, top z = max.
enum class DomainSurface : std::int8_t {
  Base = 0,        ///< the bottom of the domain box (or a face of a prism facing down, outward z < -0.5)
  Top = 1,         ///< z = max of the domain box
  West = 2,        ///< x = min
  East = 3,        ///< x = max
  South = 4,       ///< y = min
  North = 5,       ///< y = max
  SlopeFace = 6,   ///< slope domain: the slope face plane
  UpperFace = 7,   ///< slope domain: the upper face (crest) plane
  Toe = 8,         ///< slope domain with a toe: the floor in front of the toe
  Excavation = 9,  ///< a tunnel (excavation) face
  Surface = 10,    ///< any other face of the intact volume (a prism's section edge that faces up or sideways)
};
constexpr int kDomainSurfaceCount = 11;

/// The case-file name of a surface ("base", "top", "west", ..., "slope_face", "upper_face", "toe",
/// "excavation", "surface").
const char* surface_name(DomainSurface s);
/// The surface of a case-file name, or nothing.
std::optional<DomainSurface> parse_surface(const std::string& name);
/// True for west, east, south and north.
inline bool is_side(DomainSurface s) { return s >= DomainSurface::West && s <= DomainSurface::North; }

/// Classifies the faces of the blocks of a model cut from one domain.
class DomainSurfaces {
 public:
  /// `tolerance`: the model tolerance [m]; a face lies on a named plane when its outward normal is within
  /// 1e-6 rad of the plane's and its offset within 100 tolerances.
  DomainSurfaces(const DomainSettings& domain, double tolerance);
  /// The surface face `f` lies on; nothing for a fracture or construction face.
  std::optional<DomainSurface> of(const Face& f) const;

 private:
  struct Named {
    Plane plane;
    DomainSurface surface;
  };
  std::array<std::optional<Named>, kDomainSurfaceCount> planes_;  // in the order they are tried
  double offset_tolerance_ = 0.0;
};

}  // namespace talus::blocks
