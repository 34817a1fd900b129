"""The studies of the book, built on the system's definition and the generic solvers.

Linear response and tuning, steady states in time, harmonic balance and the frequency
response, sliding, the backbone, nonlinear tuning, physical design and design maps.
"""
