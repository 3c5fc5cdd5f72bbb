talus_add_layer(joints
  SOURCES detail/check.cpp linear_coulomb.cpp barton_bandis.cpp continuously_yielding.cpp bonded_bridge.cpp
          bandis_coulomb.cpp sphere_laws.cpp joint_law.cpp law_traits.cpp
  PUBLIC_DEPS talus_core)
