# The tall tower with the ball radius a user first thinks of (the absorber given).
omega0: 0.85
nu: 0.03
n_x: 0.012
f0_g: 0.012
rbar: 9.9
n_eta: 0.09
