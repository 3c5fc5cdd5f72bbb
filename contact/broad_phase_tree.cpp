// FCL's dynamic AABB tree as a broad phase. The manager calls back for every pair whose AABBs overlap;
// each FCL object is an axis-aligned Box equal to the body's stored (inflated) box, and the overlap is
// confirmed on the stored boxes so that FCL's own rounding cannot change the pair set.
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/config.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision_object.h>

#include <algorithm>

#include "contact/broad_phase.hpp"
#include "contact/library_versions.hpp"

namespace talus::contact {

namespace {

class AabbTree final : public BroadPhase {
 public:
  using BroadPhase::BroadPhase;

 protected:
  void find_pairs(const std::vector<blocks::Aabb>& boxes, std::vector<BodyPair>& out) override {
    const int n = int(boxes.size());
    std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
    std::vector<fcl::CollisionObjectd*> handles;
    std::vector<int> ids(n), unbounded;
    for (int i = 0; i < n; ++i) {
      ids[i] = i;
      const blocks::Aabb& b = boxes[i];
      if (!(b.min.allFinite() && b.max.allFinite())) {
        if (!(b.min.array().isNaN().any() || b.max.array().isNaN().any())) unbounded.push_back(i);
        continue;
      }
      // A slightly enlarged FCL box: FCL's bound may round inwards; the exact test is done below.
      const Vec3 size = b.size() + Vec3::Constant(1e-9 * (1.0 + b.size().maxCoeff()));
      auto geom = std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z());
      fcl::Transform3d tf = fcl::Transform3d::Identity();
      tf.translation() = 0.5 * (b.min + b.max);
      objects.push_back(std::make_unique<fcl::CollisionObjectd>(geom, tf));
      objects.back()->setUserData(&ids[i]);
      handles.push_back(objects.back().get());
    }
    struct Data {
      const std::vector<blocks::Aabb>* boxes;
      std::vector<BodyPair>* out;
    } data{&boxes, &out};
    fcl::DynamicAABBTreeCollisionManagerd manager;
    manager.registerObjects(handles);
    manager.setup();
    manager.collide(&data, [](fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* cdata) {
      auto* d = static_cast<Data*>(cdata);
      const int i = *static_cast<int*>(o1->getUserData()), j = *static_cast<int*>(o2->getUserData());
      if ((*d->boxes)[i].overlaps((*d->boxes)[j])) d->out->push_back({std::min(i, j), std::max(i, j)});
      return false;  // keep going
    });
    std::vector<char> is_unbounded(n, 0);
    for (int i : unbounded) is_unbounded[i] = 1;
    for (int i : unbounded)
      for (int j = 0; j < n; ++j) {
        if (j == i || (is_unbounded[j] && j < i)) continue;
        if (boxes[i].overlaps(boxes[j])) out.push_back({std::min(i, j), std::max(i, j)});
      }
  }
};

}  // namespace

std::unique_ptr<BroadPhase> make_aabb_tree(BroadPhaseSettings s) { return std::make_unique<AabbTree>(s); }

std::string detail::fcl_version() { return FCL_VERSION; }

}  // namespace talus::contact
