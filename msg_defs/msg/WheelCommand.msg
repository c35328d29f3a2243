# Wheel speeds for one control step (controller -> simulator).
std_msgs/Header header
uint32 robot_id
# The sensor step this command answers.
uint32 step
# Fractions of the maximum wheel speed, each in [-1, 1].
float64 left
float64 right
