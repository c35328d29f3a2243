# The trial's state at a step.
std_msgs/Header header
uint32 step
uint32 sequence_index
uint32 trial_index
string environment
# 1, 2 or 3; 0 = idle (no trial running).
uint8 phase
bool green_light
bool red_light
