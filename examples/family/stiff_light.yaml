# A stiff structure with a very light ball, a lightly damped carrier and a weak force.
omega0: 6.0
nu: 0.005
n_x: 0.012
f0_g: 0.001
