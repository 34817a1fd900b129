# A slow structure with a heavy ball, a well damped carrier and a strong force.
omega0: 0.3
nu: 0.15
n_x: 0.015
f0_g: 0.08
