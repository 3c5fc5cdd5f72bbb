#pragma once
/// Section readers, one per owning layer, called by load_case() (io/case.cpp) in this order.
/// Each reads only its own keys from `root` (and from each [[joint_set]] table it is handed);
/// load_case() then calls finish() on every table, so a key nobody read is reported as unknown.
#include "io/case.hpp"

namespace talus::io {

/// [domain], [[fracture]], [dfn], ... and the geometry keys of [[joint_set]] (io/read_blocks.cpp).
void read_model_sections(CaseTable& root, std::vector<CaseTable>& joint_sets, Case& c);
/// [joint], [rock], [mechanics], [[block]] (io/read_mechanics.cpp).
void read_mechanics_sections(CaseTable& root, std::vector<CaseTable>& joint_sets, Case& c);
/// [keyblock] (io/read_keyblock.cpp).
void read_keyblock_sections(CaseTable& root, std::vector<CaseTable>& joint_sets, Case& c);
/// [flow] with its sub-tables (io/read_flow.cpp).
void read_flow_sections(CaseTable& root, Case& c);

}  // namespace talus::io
