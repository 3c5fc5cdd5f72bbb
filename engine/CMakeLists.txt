talus_add_layer(engine SOURCES world.cpp contacts.cpp contact_laws.cpp contact_detection.cpp sub_contact_store.cpp
                detection_schedule.cpp law_pass.cpp contact_gather.cpp contact_kernel.cpp contact_kernel_avx2.cpp contact_kernel_avx512.cpp
                free_body_kernel.cpp free_body_kernel_avx2.cpp free_body_kernel_avx512.cpp
                scene.cpp run.cpp boundary_conditions.cpp PUBLIC_DEPS talus_contact talus_joints OpenMP::OpenMP_CXX)
# Each vector kernel is compiled for its instruction set (called only where the CPU has it) and without FMA
# contraction, so that every width stays bitwise the scalar path (engine/contact_kernel_lanes.hpp,
# engine/free_body_kernel_lanes.hpp).
set_source_files_properties(contact_kernel_avx2.cpp free_body_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-ffp-contract=off")
set_source_files_properties(contact_kernel_avx512.cpp free_body_kernel_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512dq;-ffp-contract=off")
