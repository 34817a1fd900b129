# A tall, lightly damped tower described by its structure and load only: the book tunes
# its absorber (by the minimax method, the default; set `tuning:` to choose another).
# Frequencies in rad/s, damping in 1/s; the force as a multiple of g.
omega0: 0.85
nu: 0.03
n_x: 0.012
f0_g: 0.012
