# SocketCAN (vcan) tests.  This host's kernel may have no CAN at all: each test then runs inside
# a small VM (Debian's stock kernel in qemu-system-x86_64 under TCG, scripts/vm/); on a host with
# vcan the same script runs directly.  See docs/vcan-vm.md.
#   make test-vm     only these tests (the kernel package is fetched by `make deps`)
VM_TESTS := tests/vm/test_vcan_smoke.sh tests/vm/test_direct_mode.sh tests/vm/test_vcan_lockstep.sh \
            tests/vm/test_vcan_navcmd.sh tests/vm/test_vcan_realtime.sh tests/vm/test_vcan_errors.sh \
            tests/vm/test_vcan_faults.sh tests/vm/test_vcan_fd.sh
SCRIPT_TESTS += $(VM_TESTS)

.PHONY: test-vm
test-vm: deps
	@$(MAKE) --no-print-directory all
	@scripts/run-tests.sh $(VM_TESTS)

# make bench: lockstep cycles per second over vcan (in the VM under TCG, or on a host with vcan).
BENCHES += tests/vm/bench_vcan_vm.sh
