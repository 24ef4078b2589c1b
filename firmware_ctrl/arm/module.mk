# firmware_ctrl/arm: the controller library and the wire codec for a Cortex-M4F
# (`make firmware`), a small linked test image, and the checks on both (sizes, forbidden
# symbols, stack).
ARM_CC      ?= arm-none-eabi-gcc
ARM_AR      ?= arm-none-eabi-ar
ARM_DIR     := $(BUILD)/arm
ARM_OBJDIR  := $(OBJDIR)/arm
ARM_ARCH    := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
ARM_MAX_LINKS := 6
# -fcallgraph-info=su writes a .ci call graph with each function's frame beside the
# .su files: firmware_ctrl/arm/stack.py sums the frames along sc_step's call tree.
ARM_CFLAGS  := $(ARM_ARCH) -Os -g -std=c99 -ffreestanding $(WARN) -Wdouble-promotion \
               -Wfloat-conversion -fno-strict-aliasing -ffunction-sections -fdata-sections \
               -fstack-usage -fcallgraph-info=su
ARM_CPPFLAGS = -DSC_MAX_LINKS=$(ARM_MAX_LINKS) $(SC_CPPFLAGS) -MMD -MP

ARM_LIB_SRCS := $(sort $(wildcard firmware_ctrl/src/*.c))
ARM_LIB_OBJS := $(patsubst %.c,$(ARM_OBJDIR)/%.o,$(ARM_LIB_SRCS))
ARM_WIRE_SRCS := $(sort $(wildcard wire/src/*.c))
ARM_WIRE_OBJS := $(patsubst %.c,$(ARM_OBJDIR)/%.o,$(ARM_WIRE_SRCS))
ARM_IMG_SRCS := firmware_ctrl/arm/startup.c firmware_ctrl/arm/main.c firmware_ctrl/arm/sequence.c
ARM_IMG_OBJS := $(patsubst %.c,$(ARM_OBJDIR)/%.o,$(ARM_IMG_SRCS))
ARM_LIB     := $(ARM_DIR)/libsnakectl.a
ARM_WIRE_LIB := $(ARM_DIR)/libsnakewire.a
ARM_ELF     := $(ARM_DIR)/snakectl-test.elf
ARM_LDSCRIPT := firmware_ctrl/arm/cortex_m4f.ld

$(ARM_LIB_OBJS) $(ARM_WIRE_OBJS) $(ARM_IMG_OBJS): $(ARM_OBJDIR)/%.o: %.c
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_CPPFLAGS) $(ARM_CFLAGS) -c $< -o $@

$(ARM_LIB): $(ARM_LIB_OBJS)
	@mkdir -p $(@D)
	rm -f $@
	$(ARM_AR) rcs $@ $^
$(ARM_WIRE_LIB): $(ARM_WIRE_OBJS)
	@mkdir -p $(@D)
	rm -f $@
	$(ARM_AR) rcs $@ $^

# No crt0: our own startup.  nano.specs only so that a compiler-emitted memcpy/memset
# would resolve from newlib-nano; nothing else of libc may be pulled in (checked).
$(ARM_ELF): $(ARM_IMG_OBJS) $(ARM_LIB) $(ARM_WIRE_LIB) $(ARM_LDSCRIPT)
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_ARCH) -nostartfiles --specs=nano.specs -T $(ARM_LDSCRIPT) \
	  -Wl,--gc-sections -Wl,-Map=$(ARM_DIR)/snakectl-test.map -o $@ \
	  $(ARM_IMG_OBJS) $(ARM_LIB) $(ARM_WIRE_LIB) -lgcc

# The same sequence built for the host, against the host library (firmware_ctrl/arm/
# test_firmware.sh compares its output with the image's under qemu when qemu is there).
ARM_HOST_SEQ := $(ARM_DIR)/seq-host
ARM_HOST_SEQ_SRCS := firmware_ctrl/arm/host_main.c firmware_ctrl/arm/sequence.c
ARM_HOST_SEQ_OBJS := $(patsubst %.c,$(OBJDIR)/host/%.o,$(ARM_HOST_SEQ_SRCS))
$(ARM_HOST_SEQ_OBJS): $(OBJDIR)/host/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(SC_CPPFLAGS) -DSC_MAX_LINKS=$(ARM_MAX_LINKS) $(CFLAGS) -c $< -o $@
# Its own copy of the library at SC_MAX_LINKS=6, so that the structs match the image's.
ARM_HOST6_OBJS := $(patsubst %.c,$(OBJDIR)/host6/%.o,$(ARM_LIB_SRCS) $(ARM_WIRE_SRCS))
$(ARM_HOST6_OBJS): $(OBJDIR)/host6/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(SC_CPPFLAGS) -DSC_MAX_LINKS=$(ARM_MAX_LINKS) $(CFLAGS) $(SC_CFLAGS) -c $< -o $@
$(ARM_HOST_SEQ): $(ARM_HOST_SEQ_OBJS) $(ARM_HOST6_OBJS)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $^

firmware: $(ARM_LIB) $(ARM_WIRE_LIB) $(ARM_ELF) $(ARM_HOST_SEQ)
	@firmware_ctrl/arm/check.sh $(ARM_LIB) $(ARM_WIRE_LIB) $(ARM_ELF) $(ARM_OBJDIR)

SCRIPT_TESTS += firmware_ctrl/arm/test_firmware.sh
