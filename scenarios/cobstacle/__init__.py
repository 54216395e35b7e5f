"""C-space obstacles: surfaces for drawing, figures, viewer scenes and the vectorized-grid benchmark."""
