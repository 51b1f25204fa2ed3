"""gouge-sweep: studies of the gouge pipeline (docs/sweeps.md).

spec.py     the sweep spec (TOML): validation, run points
dag.py      stage instances named by the hash of the sections they read, shared by points
runner.py   one instance's job: the stage program, its log and its status file
local.py    the local engine: a generated Makefile run with make -j, one core set per job
slurm.py    the Slurm engine: one job array per stage level, aftercorr dependencies
collect.py  results.csv, summary.csv and the figure
cli.py      the subcommands plan, run, status, collect (and the internal exec)
"""
