"""sphcut bench: speed against size, accuracy against cost, stability, a peer side by side."""
