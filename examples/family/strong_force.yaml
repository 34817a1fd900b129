# The paper's structure with a damped carrier (5 %) and a strong force.
omega0: 1.3
nu: 0.05
n_x: 0.065
f0_g: 0.08
