// replaced by the simulation core
