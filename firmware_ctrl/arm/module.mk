# firmware_ctrl/arm: the controller library and the wire codec for microcontrollers
# (`make firmware TARGET=...`), a small linked test image per target, the processor-in-
# the-loop image (pil_main.c) and the checks (sizes, forbidden symbols, stack).
# docs/firmware.md has the targets table, docs/porting.md how to add one.
#
# One target per build folder, build/mcu/<target>/ (objects in build/obj/mcu/<target>/).
#   make firmware                    TARGET=cortex-m4f (the default)
#   make firmware TARGET=cortex-m0plus|cortex-m3|cortex-m4f|cortex-m7|rv32imac|all
MCU_TARGETS := cortex-m0plus cortex-m3 cortex-m4f cortex-m7 rv32imac
TARGET      ?= cortex-m4f
MCU_MAX_LINKS ?= 6
MCU_DIR     := $(BUILD)/mcu

# Per target: compiler prefix, architecture flags, libc spec (only for a memcpy/memset the
# compiler may emit), board support file, linker script, qemu machine.
MCU_cortex-m0plus_TOOL  := arm-none-eabi-
MCU_cortex-m0plus_ARCH  := -mcpu=cortex-m0plus -mthumb -mfloat-abi=soft
MCU_cortex-m0plus_BOARD := microbit
MCU_cortex-m3_TOOL      := arm-none-eabi-
MCU_cortex-m3_ARCH      := -mcpu=cortex-m3 -mthumb -mfloat-abi=soft
MCU_cortex-m3_BOARD     := mps2
MCU_cortex-m4f_TOOL     := arm-none-eabi-
MCU_cortex-m4f_ARCH     := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
MCU_cortex-m4f_BOARD    := mps2
# The M7's FPU has double precision; the library still computes in single (checked: no
# .f64 instruction in the library).
MCU_cortex-m7_TOOL      := arm-none-eabi-
MCU_cortex-m7_ARCH      := -mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard
MCU_cortex-m7_BOARD     := mps2
MCU_rv32imac_TOOL       := riscv64-unknown-elf-
MCU_rv32imac_ARCH       := -march=rv32imac -mabi=ilp32 -mcmodel=medany
MCU_rv32imac_BOARD      := virt
MCU_SPECS_arm  := --specs=nano.specs
MCU_SPECS_virt := --specs=picolibc.specs
MCU_LD_microbit := firmware_ctrl/arm/microbit.ld
MCU_LD_mps2     := firmware_ctrl/arm/cortex_m4f.ld
MCU_LD_virt     := firmware_ctrl/arm/rv32_virt.ld
MCU_START_microbit := firmware_ctrl/arm/startup.c
MCU_START_mps2     := firmware_ctrl/arm/startup.c
MCU_START_virt     := firmware_ctrl/arm/startup_rv32.c

# -fcallgraph-info=su writes a .ci call graph with each function's frame beside the
# .su files: firmware_ctrl/arm/stack.py sums the frames along sc_step's call tree (and
# takes the frames of compiler helpers from the image's disassembly).
MCU_CFLAGS  := -Os -g -std=c99 -ffreestanding $(WARN) -Wdouble-promotion \
               -Wfloat-conversion -fno-strict-aliasing -ffunction-sections -fdata-sections \
               -fstack-usage -fcallgraph-info=su
MCU_CPPFLAGS = -DSC_MAX_LINKS=$(MCU_MAX_LINKS) $(SC_CPPFLAGS) -MMD -MP

MCU_LIB_SRCS  := $(sort $(wildcard firmware_ctrl/src/*.c))
MCU_WIRE_SRCS := $(sort $(wildcard wire/src/*.c))
MCU_IMG_SRCS  := firmware_ctrl/arm/main.c firmware_ctrl/arm/sequence.c
MCU_PIL_SRCS  := firmware_ctrl/arm/pil_main.c firmware_ctrl/arm/pil_slcan.c

# $(call mcu_target,TARGET): the rules of one target.
define mcu_target
MCU_$(1)_CC   := $$(MCU_$(1)_TOOL)gcc
MCU_$(1)_OUT  := $$(MCU_DIR)/$(1)
MCU_$(1)_OBJ  := $$(OBJDIR)/mcu/$(1)
MCU_$(1)_SPECS := $$(if $$(filter virt,$$(MCU_$(1)_BOARD)),$$(MCU_SPECS_virt),$$(MCU_SPECS_arm))
MCU_$(1)_BOARD_SRCS := $$(MCU_START_$$(MCU_$(1)_BOARD)) firmware_ctrl/arm/board_$$(MCU_$(1)_BOARD).c
MCU_$(1)_LIB_OBJS  := $$(patsubst %.c,$$(MCU_$(1)_OBJ)/%.o,$$(MCU_LIB_SRCS))
MCU_$(1)_WIRE_OBJS := $$(patsubst %.c,$$(MCU_$(1)_OBJ)/%.o,$$(MCU_WIRE_SRCS))
MCU_$(1)_IMG_OBJS  := $$(patsubst %.c,$$(MCU_$(1)_OBJ)/%.o,$$(MCU_IMG_SRCS) $$(MCU_$(1)_BOARD_SRCS))
MCU_$(1)_PIL_OBJS  := $$(patsubst %.c,$$(MCU_$(1)_OBJ)/%.o,$$(MCU_PIL_SRCS) $$(MCU_$(1)_BOARD_SRCS))
MCU_$(1)_LD   := $$(MCU_LD_$$(MCU_$(1)_BOARD))

$$(MCU_$(1)_OBJ)/%.o: %.c
	@mkdir -p $$(@D)
	$$(MCU_$(1)_CC) $$(MCU_CPPFLAGS) -DMCU_BOARD_$$(MCU_$(1)_BOARD) $$(MCU_$(1)_ARCH) $$(MCU_$(1)_SPECS) $$(MCU_CFLAGS) -c $$< -o $$@
$$(MCU_$(1)_OUT)/libsnakectl.a: $$(MCU_$(1)_LIB_OBJS)
	@mkdir -p $$(@D)
	rm -f $$@
	$$(MCU_$(1)_TOOL)ar rcs $$@ $$^
$$(MCU_$(1)_OUT)/libsnakewire.a: $$(MCU_$(1)_WIRE_OBJS)
	@mkdir -p $$(@D)
	rm -f $$@
	$$(MCU_$(1)_TOOL)ar rcs $$@ $$^
# No crt0: our own startup.  The libc spec only so that a compiler-emitted memcpy/memset
# resolves; nothing else of libc may be pulled in (checked).
$$(MCU_$(1)_OUT)/snakectl-test.elf: $$(MCU_$(1)_IMG_OBJS) $$(MCU_$(1)_OUT)/libsnakectl.a $$(MCU_$(1)_OUT)/libsnakewire.a $$(MCU_$(1)_LD)
	$$(MCU_$(1)_CC) $$(MCU_$(1)_ARCH) -nostartfiles $$(MCU_$(1)_SPECS) -Lfirmware_ctrl/arm -T $$(MCU_$(1)_LD) \
	  -Wl,--gc-sections -Wl,-Map=$$(@:.elf=.map) -o $$@ \
	  $$(MCU_$(1)_IMG_OBJS) $$(MCU_$(1)_OUT)/libsnakectl.a $$(MCU_$(1)_OUT)/libsnakewire.a -lgcc
# The processor-in-the-loop image for one scenario: its settings compiled in from
# build/mcu/pil-config/<scenario>.c (written by snake-fwconfig from the scenario file).
$$(MCU_$(1)_OBJ)/pil-config/%.o: $$(MCU_DIR)/pil-config/%.c
	@mkdir -p $$(@D)
	$$(MCU_$(1)_CC) $$(MCU_CPPFLAGS) -Ifirmware_ctrl/arm $$(MCU_$(1)_ARCH) $$(MCU_$(1)_SPECS) $$(MCU_CFLAGS) -c $$< -o $$@
$$(MCU_$(1)_OUT)/pil-%.elf: $$(MCU_$(1)_PIL_OBJS) $$(MCU_$(1)_OBJ)/pil-config/%.o $$(MCU_$(1)_OUT)/libsnakectl.a $$(MCU_$(1)_OUT)/libsnakewire.a $$(MCU_$(1)_LD)
	$$(MCU_$(1)_CC) $$(MCU_$(1)_ARCH) -nostartfiles $$(MCU_$(1)_SPECS) -Lfirmware_ctrl/arm -T $$(MCU_$(1)_LD) \
	  -Wl,--gc-sections -Wl,-Map=$$(@:.elf=.map) -o $$@ \
	  $$(MCU_$(1)_PIL_OBJS) $$(MCU_$(1)_OBJ)/pil-config/$$*.o $$(MCU_$(1)_OUT)/libsnakectl.a $$(MCU_$(1)_OUT)/libsnakewire.a -lgcc

.PHONY: firmware-$(1)
firmware-$(1): $$(MCU_$(1)_OUT)/libsnakectl.a $$(MCU_$(1)_OUT)/libsnakewire.a $$(MCU_$(1)_OUT)/snakectl-test.elf $$(MCU_HOST_SEQ)
	@MCU_TOOL=$$(MCU_$(1)_TOOL) MCU_TARGET=$(1) MCU_MAX_LINKS=$$(MCU_MAX_LINKS) \
	  firmware_ctrl/arm/check.sh $$(MCU_$(1)_OUT)/libsnakectl.a $$(MCU_$(1)_OUT)/libsnakewire.a \
	  $$(MCU_$(1)_OUT)/snakectl-test.elf $$(MCU_$(1)_OBJ)
endef
$(foreach t,$(MCU_TARGETS),$(eval $(call mcu_target,$(t))))

# The same sequence built for the host, against the host library (test_firmware.sh
# compares its output with every image's under qemu).
MCU_HOST_SEQ := $(MCU_DIR)/seq-host
MCU_HOST_SEQ_SRCS := firmware_ctrl/arm/host_main.c firmware_ctrl/arm/sequence.c
MCU_HOST_SEQ_OBJS := $(patsubst %.c,$(OBJDIR)/host/%.o,$(MCU_HOST_SEQ_SRCS))
$(MCU_HOST_SEQ_OBJS): $(OBJDIR)/host/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(SC_CPPFLAGS) -DSC_MAX_LINKS=$(MCU_MAX_LINKS) $(CFLAGS) -c $< -o $@
# Its own copy of the library at SC_MAX_LINKS=6, so that the structs match the image's.
MCU_HOST6_OBJS := $(patsubst %.c,$(OBJDIR)/host6/%.o,$(MCU_LIB_SRCS) $(MCU_WIRE_SRCS))
$(MCU_HOST6_OBJS): $(OBJDIR)/host6/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(SC_CPPFLAGS) -DSC_MAX_LINKS=$(MCU_MAX_LINKS) $(CFLAGS) $(SC_CFLAGS) -c $< -o $@
$(MCU_HOST_SEQ): $(MCU_HOST_SEQ_OBJS) $(MCU_HOST6_OBJS)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $^

# make firmware [TARGET=...]: build and check one target, or all of them.
MCU_SELECTED := $(if $(filter all,$(TARGET)),$(MCU_TARGETS),$(TARGET))
ifneq ($(filter-out $(MCU_TARGETS),$(MCU_SELECTED)),)
$(error TARGET=$(TARGET): expected one of $(MCU_TARGETS) or all)
endif
firmware: $(addprefix firmware-,$(MCU_SELECTED))

SCRIPT_TESTS += firmware_ctrl/arm/test_firmware.sh firmware_ctrl/arm/test_pil.sh
# make bench: the PIL table (instructions per sc_step, load at the named clocks).
BENCHES += firmware_ctrl/arm/test_pil.sh
# make pil: whole missions with the controller in the emulators: tuned_heading_45 on every
# target, paper_nav_obstacle on the Cortex-M4F with snake-nav as a host process (long:
# every period crosses qemu's serial line).
.PHONY: pil
pil: all
	PIL_DURATION=full firmware_ctrl/arm/test_pil.sh
	PIL_DURATION=full firmware_ctrl/arm/pil_nav.sh

# A scenario's settings for the PIL image, from snake-fwconfig (one file for every target).
$(MCU_DIR)/pil-config/%.c: scenarios/%.json $(BIN)/snake-fwconfig
	@mkdir -p $(@D)
	$(BIN)/snake-fwconfig $< $@
.PRECIOUS: $(MCU_DIR)/pil-config/%.c

# The firmware's slcan end on the host (cmocka).
$(call objs,tests/test_pil_slcan.c firmware_ctrl/arm/pil_slcan.c): CPPFLAGS += -Ifirmware_ctrl/arm $(WIRE_CPPFLAGS) $(CMOCKA_CFLAGS)
$(TESTBIN)/test_pil_slcan: $(call objs,tests/test_pil_slcan.c firmware_ctrl/arm/pil_slcan.c) $$(WIRE_LIBS)
	$(link)
$(TESTBIN)/test_pil_slcan: LDLIBS += $(CMOCKA_LIBS)
TESTS += $(TESTBIN)/test_pil_slcan
