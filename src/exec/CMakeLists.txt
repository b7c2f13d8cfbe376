# Running a study's queued runs: the local parallel executor, the worker, the worker-pool and
# Slurm executors, the path map, and the study setup (target, sequences, space) they run with.
slamtune_add_layer(exec DEPENDS slamtune_storage slamtune_studyfile slamtune_target slamtune_dataset
                   slamtune_traj slamtune_core Threads::Threads fmt::fmt)
