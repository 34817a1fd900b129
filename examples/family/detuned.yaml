# A badly detuned absorber: the ball's frequency 1.3 times the carrier's, little damping.
omega0: 2.0
nu: 0.05
n_x: 0.02
f0_g: 0.03
rbar: 1.0
n_eta: 0.05
