# One robot's sensor readings at one control step (simulator -> controller).
# header.stamp = simulation time; header.frame_id = the robot's namespace (e.g. "robot_0").
std_msgs/Header header
uint32 robot_id
uint32 step
# Infrared proximity IR0..IR7, at 17, 50, 90, 150, 210, 270, 310, 343 degrees CCW from the front.
float64[8] ir
# Floor sensor: 0 = white, 0.5 = light grey, 1 = dark grey.
float64 floor
# Camera, 3 sectors x (blue, green, red), each 0 or 1:
# [s1 blue, s1 green, s1 red, s2 blue, s2 green, s2 red, s3 blue, s3 green, s3 red]
uint8[9] camera
# True when the robot is frozen (it does not move; its commands are ignored).
bool frozen
