# The result of one trial.
# The request_id of the StartTrial call that began it (empty if none).
string request_id
uint64 run_seed
# Random stream of the seed tuple (0 evolution, 1 post-evaluation, 2 demo).
uint32 stream
uint32 generation
uint32 group_index
uint32 sequence_index
uint32 trial_index
# "A" or "B"
string environment
float64 m_ev
float64 u
float64 p
uint32 collisions
uint32 steps_run
bool early_end
# Length of Phase 2 in this trial (steps).
uint32 phase2_steps
bool faulted
string fault_reason
# Per robot (index = robot id):
uint32[] steps_in_nest_phase1
uint32[] steps_in_nest_phase3
# Task done in Phase 2: "F", "P", or "" for none.
string[] task
bool[] frozen
uint32[] stalled_steps
uint32[] rejected_commands
# Wheel commands outside [-1, 1], clamped and used.
uint32[] clamped_commands
