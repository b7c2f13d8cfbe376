# The study file: its schema, its validation, and the typed study it becomes.
slamtune_add_layer(studyfile DEPENDS slamtune_target slamtune_optim slamtune_dataset slamtune_core
                   yaml-cpp fmt::fmt)
