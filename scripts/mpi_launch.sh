# Sourced by the study scripts: sets the array `launch` to the mpirun prefix that shares a
# command among $1 ranks on this machine (empty for one rank).
launch=()
if [[ $1 -gt 1 ]]; then
  # Shared memory and loopback only; root is allowed because containers run as root.
  launch=(env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
          mpirun --mca btl self,vader,tcp --mca btl_tcp_if_include lo --mca oob_tcp_if_include lo -np "$1")
fi
