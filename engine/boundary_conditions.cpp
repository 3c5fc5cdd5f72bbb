#include "engine/boundary_conditions.hpp"

#include <algorithm>

#include "blocks/domain_surfaces.hpp"
#include "core/error.hpp"

namespace talus::engine {

const char* face_rule_name(FaceRule r) {
  switch (r) {
    case FaceRule::Free: return "free";
    case FaceRule::Fixed: return "fixed";
    case FaceRule::Roller: return "roller";
    case FaceRule::Loaded: return "loaded";
  }
  return "free";
}

int BlockConditions::count_fixed() const { return static_cast<int>(std::count(fixed.begin(), fixed.end(), 1)); }

int BlockConditions::count_rollers() const {
  int n = 0;
  for (std::size_t i = 0; i < fixed.size(); ++i) n += !fixed[i] && !roller_normals[i].empty() ? 1 : 0;
  return n;
}

std::string describe_face_rule(const BoundaryConditionSettings& bc, blocks::DomainSurface s) {
  const int k = static_cast<int>(s);
  return std::string("boundary_conditions.") + blocks::surface_name(s) + " = \"" + face_rule_name(bc.rule[k]) + "\"" +
      (bc.given[k] ? " (set in the case)" : " (default)");
}

namespace {

/// Applies the block rules of `bc` in order to `out` (sized), given each block's centroid.
void apply_block_rules(BlockConditions& out, const std::vector<Vec3>& centroids, const BoundaryConditionSettings& bc) {
  const int n = static_cast<int>(out.fixed.size());
  for (std::size_t r = 0; r < bc.blocks.size(); ++r) {
    const BlockRuleSettings& rule = bc.blocks[r];
    std::vector<std::uint8_t> chosen(static_cast<std::size_t>(n), 0);
    for (int id : rule.ids) {
      if (id < 0 || id >= n)
        throw InputError("", 0, rule.key + ".ids",
                         "block " + std::to_string(id) + " does not exist (the model has " + std::to_string(n) +
                             " blocks, numbered from 0)");
      chosen[static_cast<std::size_t>(id)] = 1;
    }
    if (rule.region_min && rule.region_max)
      for (int i = 0; i < n; ++i) {
        const Vec3& c = centroids[static_cast<std::size_t>(i)];
        if ((c.array() >= rule.region_min->array()).all() && (c.array() <= rule.region_max->array()).all())
          chosen[static_cast<std::size_t>(i)] = 1;
      }
    BlockConditions::RuleCount count{"blocks[" + std::to_string(r) + "]", rule.fixed ? "fix" : "free", 0, 0};
    for (int i = 0; i < n; ++i) {
      if (!chosen[static_cast<std::size_t>(i)]) continue;
      ++count.blocks;
      out.fixed[static_cast<std::size_t>(i)] = rule.fixed ? 1 : 0;
      out.fixed_by[static_cast<std::size_t>(i)] = rule.fixed ? rule.key + " (fix)" : "";
      if (!rule.fixed) out.roller_normals[static_cast<std::size_t>(i)].clear();
    }
    out.rules.push_back(count);
  }
}

}  // namespace

BlockConditions assign_boundary_conditions(const blocks::Model& model, const blocks::DomainSettings& domain,
                                           const BoundaryConditionSettings& bc) {
  const std::size_t n = model.blocks.size();
  BlockConditions out;
  out.fixed.assign(n, 0);
  out.roller_normals.assign(n, {});
  out.fixed_by.assign(n, "");
  out.surface_of_face.assign(n, {});
  const blocks::DomainSurfaces surfaces(domain, model.tolerance);
  std::vector<BlockConditions::RuleCount> counts(blocks::kDomainSurfaceCount);
  std::vector<std::vector<std::uint8_t>> touches(blocks::kDomainSurfaceCount, std::vector<std::uint8_t>(n, 0));
  std::vector<Vec3> centroids(n);
  for (std::size_t i = 0; i < n; ++i) {
    const blocks::Polyhedron& p = model.blocks[i];
    centroids[i] = p.mass_properties().centroid;
    for (const blocks::Face& f : p.faces()) {
      const std::optional<blocks::DomainSurface> s = surfaces.of(f);
      out.surface_of_face[i].push_back(s ? static_cast<int>(*s) : -1);
      if (!s) continue;
      const int k = static_cast<int>(*s);
      ++counts[static_cast<std::size_t>(k)].faces;
      touches[static_cast<std::size_t>(k)][i] = 1;
      if (bc.rule[static_cast<std::size_t>(k)] == FaceRule::Roller) out.roller_normals[i].push_back(f.plane.normal);
    }
  }
  // Fixed wins over roller: the first fixing face rule in surface order names the block's rule.
  for (int k = 0; k < blocks::kDomainSurfaceCount; ++k)
    if (bc.rule[static_cast<std::size_t>(k)] == FaceRule::Fixed)
      for (std::size_t i = 0; i < n; ++i)
        if (touches[static_cast<std::size_t>(k)][i] && !out.fixed[i]) {
          out.fixed[i] = 1;
          out.fixed_by[i] = describe_face_rule(bc, static_cast<blocks::DomainSurface>(k));
          ++counts[static_cast<std::size_t>(k)].blocks;
        }
  for (std::size_t i = 0; i < n; ++i)
    if (out.fixed[i]) out.roller_normals[i].clear();
  for (int k = 0; k < blocks::kDomainSurfaceCount; ++k) {
    BlockConditions::RuleCount& c = counts[static_cast<std::size_t>(k)];
    if (c.faces == 0) continue;
    const FaceRule r = bc.rule[static_cast<std::size_t>(k)];
    c.rule = blocks::surface_name(static_cast<blocks::DomainSurface>(k));
    c.action = face_rule_name(r);
    if (r != FaceRule::Fixed) {
      c.blocks = 0;
      for (std::size_t i = 0; i < n; ++i) c.blocks += touches[static_cast<std::size_t>(k)][i] && !out.fixed[i] ? 1 : 0;
    }
    out.rules.push_back(c);
  }
  apply_block_rules(out, centroids, bc);
  return out;
}

BlockConditions assign_block_rules(std::vector<std::uint8_t> fixed, const std::vector<Vec3>& centroids,
                                   const BoundaryConditionSettings& bc) {
  BlockConditions out;
  const std::size_t n = fixed.size();
  out.fixed_by.assign(n, "");
  for (std::size_t i = 0; i < n; ++i)
    if (fixed[i]) out.fixed_by[i] = "block[" + std::to_string(i) + "].fixed = true";
  out.fixed = std::move(fixed);
  out.roller_normals.assign(n, {});
  out.surface_of_face.assign(n, {});
  apply_block_rules(out, centroids, bc);
  return out;
}

}  // namespace talus::engine
