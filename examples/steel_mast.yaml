# A steel lattice mast with a heavier ball (an example for `make book PARAMS=...`).
# Frequencies in rad/s, lengths in m, damping in 1/s; the force as a multiple of g.
omega0: 2.0
nu: 0.04
n_x: 0.02
f0_g: 0.02
rbar: 1.88
n_eta: 0.26
