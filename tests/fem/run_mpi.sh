#!/bin/sh
# run_mpi.sh N PROGRAM [ARGS...]: run PROGRAM on N MPI ranks; exit 77 (CTest: skipped) without mpirun.
n="$1"; shift
command -v mpirun >/dev/null 2>&1 || { echo "mpirun not found: test skipped"; exit 77; }
flags=""
# Open MPI refuses root and more ranks than cores unless told otherwise (containers, small CI machines).
if mpirun --version 2>/dev/null | grep -q "Open MPI"; then
  flags="--oversubscribe"
  [ "$(id -u)" = "0" ] && flags="$flags --allow-run-as-root"
fi
exec mpirun $flags -np "$n" "$@"
