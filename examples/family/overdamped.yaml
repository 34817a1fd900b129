# A light ball given far too much damping (n_eta = 3.1 1/s, a damping ratio of 0.67 at
# its own frequency): at that n_eta no ball radius gives equal heights at the fixed
# frequencies, so the paper's first tuning step has no solution, and chapter 03 says so.
omega0: 1.86
nu: 0.006
n_x: 0.06
f0_g: 0.01
rbar: 0.81
n_eta: 3.1
