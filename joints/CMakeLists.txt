talus_add_layer(joints
  SOURCES detail/check.cpp linear_coulomb.cpp barton_bandis.cpp continuously_yielding.cpp bonded_bridge.cpp
          sphere_laws.cpp joint_law.cpp normal_state.cpp
  PUBLIC_DEPS talus_core)
