"""What only the book needs: the figure style, tables, glue, the paper's printed numbers,
the explorer's widgets, the diagram, progress bars and the design basis's page."""
