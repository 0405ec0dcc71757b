# sim_world
