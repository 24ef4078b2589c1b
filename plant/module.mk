# plant/: the simulated robot's hardware around the dynamics: the joint nodes, IMU and
# velocity sensor on the bus (speaking wire/), and the head's range sensor.  Uses kernel/
# and wire/.
PLANT_CPPFLAGS = -Iplant/include $(KERNEL_CPPFLAGS) $(WIRE_CPPFLAGS)
PLANT_LIB  := $(LIB)/libsnakeplant.a
PLANT_LIBS = $(PLANT_LIB) $(KERNEL_LIBS) $(WIRE_LIBS)
PLANT_SRCS := plant/src/range_sensor.c plant/src/nodes.c

$(call objs,$(PLANT_SRCS)): CPPFLAGS += $(PLANT_CPPFLAGS)
$(PLANT_LIB): $(call objs,$(PLANT_SRCS))
	$(archive)
LIBS += $(PLANT_LIB)
$(eval $(call installed_lib,snakeplant,$(PLANT_SRCS),PLANT_CPPFLAGS,PLANT_OWN_CFLAGS,snakekernel snakewire,-lm))
INSTALL_HEADERS += $(sort $(wildcard plant/include/snakeplant/*.h))
PC_snakeplant_DESC := Snake robot plant hardware: joint nodes and sensors on the CAN bus, range sensor
PC_snakeplant_LIBS := -lsnakekernel -lsnakewire -lm

# range sensor tests (ray-circle, scans from the plant's head, clearance)
$(TESTBIN)/test_nav_range_sensor: $(OBJDIR)/tests/test_nav_range_sensor.o $$(PLANT_LIBS)
	$(link)
$(TESTBIN)/test_nav_range_sensor: LDLIBS += $(CMOCKA_LIBS) $(LDLIBS_M)
$(OBJDIR)/tests/test_nav_range_sensor.o: CPPFLAGS += $(PLANT_CPPFLAGS) $(CMOCKA_CFLAGS)
TESTS += $(TESTBIN)/test_nav_range_sensor

# the plant's bus nodes against the controller's port (cmocka).
TESTS += $(TESTBIN)/test_wire_nodes
$(call objs,tests/test_wire_nodes.c): CPPFLAGS += $(PLANT_CPPFLAGS) $(SC_CPPFLAGS) $(CMOCKA_CFLAGS)
$(TESTBIN)/test_wire_nodes: $(call objs,tests/test_wire_nodes.c) $$(PLANT_LIBS) $$(SC_LIBS)
	$(link)
$(TESTBIN)/test_wire_nodes: LDLIBS += $(CMOCKA_LIBS) $(LDLIBS_M)
