#pragma once
/// The per-sub-contact record every joint law keeps between steps (ContactHistory), its event and state bits,
/// and its layout as the vector kernels address it: offsets computed from the declaration, with the
/// assertions that say what to change when a field is added.
///
/// A plain header (standard headers only, no inline function): the vector kernels' units, compiled with ISA
/// flags, include it (core/simd/avx2.hpp says why that matters).
#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace talus::joints {

/// Events of one step (bits of ContactResult::events).
enum ContactEvent : std::uint8_t {
  kSlipping = 1u << 0,        ///< shear strength reached this step (frictional sliding)
  kTensileFailure = 1u << 1,  ///< tensile strength exceeded this step: peak strength lost
  kShearFailure = 1u << 2,    ///< shear strength exceeded this step: peak strength lost
  kBridgeBroken = 1u << 3,    ///< a bonded rock bridge broke this step (with kTensile/kShearFailure)
  kSeparated = 1u << 4,       ///< no force: the contact is open (beyond the tensile strength)
};

/// Persistent state bits (ContactHistory::state).
enum ContactState : std::uint32_t {
  kResidual = 1u << 0,      ///< peak strength lost; residual parameters apply from now on
  kBrokenBridge = 1u << 1,  ///< the rock bridge is broken; the joint-set law applies
  kPeakReached = 1u << 2,   ///< Barton-Bandis: peak shear strength reached once
  kInitialised = 1u << 3,   ///< ContinuouslyYielding: friction_state holds phi_m
};

/// The state of a sub-contact that was never in contact (first detected across a gap): no peak strength, no
/// intact bridge. Every law reads these bits so (mark_never_bonded).
inline constexpr std::uint32_t kNeverBonded = kResidual | kBrokenBridge;

/// Per-contact history, one record per sub-contact, zero-initialised for a new contact
/// (ContactHistory{}). One shared record for every law rather than one struct per law, because a
/// bonded bridge switches law in place on breaking, and because the engine needs a single
/// fixed-size, trivially copyable element type for its contiguous history array (and checkpoints).
/// Each law documents which fields it uses; unused fields stay zero.
///
/// Adding a field: declare it in the second cache line (the first is the vector kernel's, see below) and list it
/// in kHistoryFields (the checkpoint writes that list; an assertion below fails until it is listed); the
/// layout constants the vector kernels use follow from the declaration.
struct alignas(64) ContactHistory {
  // The first cache line holds what the default law (LinearCoulomb) reads and writes every step, so a
  // sub-contact that does not slip touches one line of its record; the record is cache-line aligned.
  /// Stored elastic shear: traction [Pa] for the joint laws (force = traction * area, so the force
  /// follows a change of sub-contact area), force [N] for the sphere laws. World frame, in the plane.
  std::array<double, 3> shear{};
  /// Accumulated shear displacement vector u_s [m], world frame, rotated with the contact plane.
  std::array<double, 3> shear_displacement{};
  /// Normal displacement added to the geometric overlap [m]: dilation and any pre-stress closure
  /// (LinearCoulomb, BartonBandis, BondedBridge after breaking).
  double normal_shift = 0.0;
  std::uint32_t state = 0;    ///< ContactState bits
  std::uint32_t padding = 0;  ///< always 0: the vector kernel reads state as the low half of 64 bits
  // Second cache line.
  /// Accumulated plastic shear displacement (path length) [m].
  double plastic_shear = 0.0;
  /// The part of normal_shift that shear dilation added [m] (joints::opening; 0 for a law without dilation).
  double dilation = 0.0;
  /// ContinuouslyYielding: bounding friction angle phi_m [rad] (valid once kInitialised is set).
  double friction_state = 0.0;
  /// ContinuouslyYielding: stiffness reduction factor r at the last shear reversal [-].
  double reversal_factor = 0.0;
  /// ContinuouslyYielding: unit direction of the last non-zero shear increment (reversal test) [-].
  std::array<double, 3> last_direction{};
  /// Always 0: room for one more 8-byte field in the second cache line (a field beyond it grows the record to
  /// three lines).
  std::uint64_t reserved = 0;
};
static_assert(std::is_trivially_copyable_v<ContactHistory>);
static_assert(std::is_standard_layout_v<ContactHistory>);

/// Sets the bits of a sub-contact that was never bonded (kNeverBonded).
constexpr void mark_never_bonded(ContactHistory& h) { h.state |= kNeverBonded; }

/// ContactHistory as the vector kernels address it: a record of kHistoryDoubles doubles, each field at its
/// offset in doubles. Computed from the declaration, so a new field moves nothing silently.
namespace history_layout {
inline constexpr long long kDoubles = sizeof(ContactHistory) / sizeof(double);
inline constexpr int kShear = offsetof(ContactHistory, shear) / sizeof(double);
inline constexpr int kShearDisplacement = offsetof(ContactHistory, shear_displacement) / sizeof(double);
inline constexpr int kNormalShift = offsetof(ContactHistory, normal_shift) / sizeof(double);
inline constexpr int kState = offsetof(ContactHistory, state) / sizeof(double);
inline constexpr int kPlasticShear = offsetof(ContactHistory, plastic_shear) / sizeof(double);
}  // namespace history_layout

static_assert(sizeof(ContactHistory) % sizeof(double) == 0);
// The LinearCoulomb lane kernel (joints/linear_coulomb_lanes.hpp) loads the first eight doubles of four
// consecutive records as two rows of four and transposes them into (shear x, y, z, u_s x), (u_s y, z, shift,
// state): keep these fields first and in this order, or change its load_run and store_run.
static_assert(history_layout::kShear == 0 && history_layout::kShearDisplacement == 3 &&
                  history_layout::kNormalShift == 6 && history_layout::kState == 7,
              "ContactHistory: shear, shear_displacement, normal_shift, state must stay the first eight doubles "
              "(joints/linear_coulomb_lanes.hpp, load_run)");
// It reads `state` as a 64-bit lane whose high half is `padding` (0), and tests the state bits in the low half.
static_assert(offsetof(ContactHistory, padding) == offsetof(ContactHistory, state) + 4,
              "ContactHistory: `padding` must follow `state` in the same 8 bytes");
static_assert(offsetof(ContactHistory, padding) + sizeof(ContactHistory::padding) == 64,
              "ContactHistory: the first cache line is the LinearCoulomb part, exactly; new fields go after it");

/// One field of ContactHistory as a checkpoint stores it: `count` values of `kind` from byte `offset`.
struct HistoryField {
  enum Kind : std::uint8_t {
    kDouble,   ///< IEEE double, stored as such
    kUint32,   ///< unsigned 32-bit integer (bit field), stored as a 64-bit integer
    kPadding,  ///< always zero, not stored; `count` is in bytes
  };
  const char* name;
  std::size_t offset;  ///< [bytes]
  std::size_t count;
  Kind kind;
  constexpr std::size_t bytes() const {
    return kind == kDouble ? count * sizeof(double) : kind == kUint32 ? count * sizeof(std::uint32_t) : count;
  }
};

/// Every field of ContactHistory in declaration order: the checkpoint writes and reads these (io/checkpoint.cpp).
inline constexpr HistoryField kHistoryFields[] = {
    {"shear", offsetof(ContactHistory, shear), 3, HistoryField::kDouble},
    {"shear_displacement", offsetof(ContactHistory, shear_displacement), 3, HistoryField::kDouble},
    {"normal_shift", offsetof(ContactHistory, normal_shift), 1, HistoryField::kDouble},
    {"state", offsetof(ContactHistory, state), 1, HistoryField::kUint32},
    {"padding", offsetof(ContactHistory, padding), sizeof(ContactHistory::padding), HistoryField::kPadding},
    {"plastic_shear", offsetof(ContactHistory, plastic_shear), 1, HistoryField::kDouble},
    {"dilation", offsetof(ContactHistory, dilation), 1, HistoryField::kDouble},
    {"friction_state", offsetof(ContactHistory, friction_state), 1, HistoryField::kDouble},
    {"reversal_factor", offsetof(ContactHistory, reversal_factor), 1, HistoryField::kDouble},
    {"last_direction", offsetof(ContactHistory, last_direction), 3, HistoryField::kDouble},
    {"reserved", offsetof(ContactHistory, reserved), sizeof(ContactHistory::reserved), HistoryField::kPadding},
};

/// True if kHistoryFields tiles ContactHistory: each field starts where the one before ends, the first at 0, the
/// last ends at sizeof(ContactHistory). So a field added to the record (or padding the compiler would insert)
/// cannot go unlisted.
constexpr bool history_fields_tile_the_record() {
  std::size_t end = 0;
  for (const HistoryField& f : kHistoryFields) {
    if (f.offset != end) return false;
    end += f.bytes();
  }
  return end == sizeof(ContactHistory);
}
static_assert(history_fields_tile_the_record(),
              "ContactHistory has a field (or padding) that kHistoryFields does not list: list every field in "
              "declaration order, and pad the record to a whole cache line with an explicit kPadding field");

}  // namespace talus::joints
