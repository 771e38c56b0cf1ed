georeg_add_test(test_registration_units SOURCES test_registration_units.cpp LIBS georeg::registration)
georeg_add_test(test_registration_real SOURCES test_registration_real.cpp LIBS georeg::registration georeg::io)
georeg_add_test(test_coarse_registration SOURCES test_coarse_registration.cpp LIBS georeg::registration georeg::io)
