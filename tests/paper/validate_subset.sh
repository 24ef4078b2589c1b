#!/bin/sh
# A handful of points of the auto preset's validation grid (make validate runs it all):
# the feasible ones must meet every criterion, the infeasible ones must be refused with
# their physical reason (tools/app/validate.py, docs/tuning.md).
here=$(dirname "$0")
exec "$here/../../tools/app/validate.py" --subset
