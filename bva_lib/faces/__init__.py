"""What readers and users touch: the figure style, tables, the explorer, the command line
and the paper's printed numbers."""
