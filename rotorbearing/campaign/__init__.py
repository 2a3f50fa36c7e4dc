"""Campaigns of multibody runs: the zero-load vs 0.2 MPa load comparison."""
