talus_add_test(test_joints
  SOURCES test_linear_coulomb.cpp test_barton_bandis.cpp test_continuously_yielding.cpp test_bonded_bridge.cpp
          test_sphere_laws.cpp test_joint_law.cpp test_bandis_coulomb.cpp
  LIBS talus_joints)
