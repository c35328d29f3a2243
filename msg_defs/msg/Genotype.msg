# A controller's genotype (the network's parameters).
uint32 robot_id
float64[] genes
