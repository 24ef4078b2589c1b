#!/usr/bin/env bash
# test_misra.sh: MISRA C:2012 findings over the MCU code stay within the deviations of
# docs/misra.md (firmware_ctrl/misra/misra.sh prints the count per rule).
cd "$(dirname "$0")/../.."
exec firmware_ctrl/misra/misra.sh
