# One generation's summary of an evolutionary run.
string condition
uint64 run_seed
uint32 generation
float64 best_m_bar
float64 best_l_bar
float64 mean_m_bar
float64 mean_l_bar
uint32 pareto_front_size
